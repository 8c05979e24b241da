# The reference cube and handles (data/targets/capture_reference.yaml) moved
# out to x = 5 m: the handles (x = 4.6 m) lie at least 1.33 m beyond the
# farthest any tool point gets along +x (3.27 m, arms straight, base at
# the origin; reaching out only pushes the base back).
format: srw-target/1
name: target
pose:
  position: [5.0, 0.0, 0.0]
  attitude_rpy_deg: [0, 0, 0]
box:
  size: [1.0, 1.0, 1.0]
mass: 800.0
inertia: {about: com, diagonal: [133.3333333333, 133.3333333333, 133.3333333333]}
handles:
  - arm: arm1
    point: [-0.4, 0.0, 0.6]
    approach: [0, 0, -1]
    tool_x: [1, 0, 0]
    standoff: 0.15
  - arm: arm2
    point: [-0.4, 0.586322, -0.338511]
    approach: [0, -0.866025, 0.5]
    tool_x: [1, 0, 0]
    standoff: 0.15
  - arm: arm3
    point: [-0.4, -0.586322, -0.338511]
    approach: [0, 0.866025, 0.5]
    tool_x: [1, 0, 0]
    standoff: 0.15
