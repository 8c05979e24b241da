# A 0.4 m box above arm 1's shoulder (the stowed arm folds back over the
# base below it), grasped from above by arm 1 alone; arms 2 and 3 stay
# stowed. The straight joint-space line from the stowed posture to the grasp
# sweeps arm 1's wrist through the box.
format: srw-target/1
name: target
pose: {position: [1.5, 0.0, 1.9], attitude_rpy_deg: [0, 0, 0]}
box: {size: [0.4, 0.4, 0.4]}
mass: 50.0
inertia: {about: com, diagonal: [1.3333, 1.3333, 1.3333]}
handles:
  - {arm: arm1, point: [0, 0, 0.3], approach: [0, 0, -1], tool_x: [1, 0, 0], standoff: 0.15}
