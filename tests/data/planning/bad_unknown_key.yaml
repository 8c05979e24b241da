# twist as a bare list: it must be a map {linear, angular | angular_deg}
format: srw-target/1
name: target
pose: {position: [3.4, 0.0, 0.0], attitude_rpy_deg: [0, 0, 0]}
box: {size: [1.0, 1.0, 1.0]}
mass: 800
inertia: {about: com, diagonal: [133.3, 133.3, 133.3]}
twist: [0, 0, 0, 0, 0, 0.1]
handles:
  - {arm: arm1, point: [-0.4, 0, 0.6], approach: [0, 0, -1], tool_x: [1, 0, 0], standoff: 0.15}
