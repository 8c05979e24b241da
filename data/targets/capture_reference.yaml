# The reference capture: the paper's 1 m cube (Table 3: 800 kg) in front of
# the base's +x face, on the base's axis, as in reference.yaml (centre at
# x = 3.4 m: the cube spans x = 2.9 .. 3.9 m), with one handle per arm.
# Reachable by all three arms from the paper's stowed posture
# (data/states/paper_initial.yaml).
#
# Handles. The arms embrace the cube from three sides, 120 deg apart like
# their mounts: each handle lies on the ray from the cube's axis toward its
# arm's mount direction (arm 1: +z; arms 2 and 3: 120 deg on about x),
# 0.1 m proud of the cube's surface (a grip bar), 0.4 m toward the robot from
# the cube's centre. Each tool approaches along that ray inward, which is
# the direction an arm's tool points in its straight (all-zero) posture, and
# keeps the tool frame's x axis along +x (the arm's own direction). At the
# grasp the tool capsule (radius 0.05 m) stays 0.037 m or more off the cube,
# clear of the default margin (0.02 m).
#
# Units: SI (m, kg, kg m^2); angles in degrees where a key ends in _deg.
# Frames: point, approach and tool_x are in the target frame T.
format: srw-target/1
name: target
pose:
  position: [3.4, 0.0, 0.0]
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
