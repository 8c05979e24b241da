# A cube sunk 0.2 m into the base's +x face (the base cylinder ends at
# x = 0.65 m): the target overlaps the robot.
format: srw-target/1
name: target
pose: {position: [0.95, 0.0, 0.0], attitude_rpy_deg: [0, 0, 0]}
box: {size: [1.0, 1.0, 1.0]}
mass: 800.0
inertia: {about: com, diagonal: [133.3333, 133.3333, 133.3333]}
handles:
  - {arm: arm1, point: [0.5, 0, 0.6], approach: [0, 0, -1], tool_x: [1, 0, 0], standoff: 0.15}
