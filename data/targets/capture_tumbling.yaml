# The reference capture target (capture_reference.yaml: the paper's 1 m,
# 800 kg cube in front of the base's +x face, one handle per arm), tumbling:
# at t = 0 it turns at 3.5 deg/s about a skew axis and drifts at 5 mm/s.
# data/scenarios/capture_detumble.yaml lets it drift, closes the grasps on
# it and detumbles it. Same handles and mass properties as the reference.
#
# Units: SI (m, kg, kg m^2); angles in degrees where a key ends in _deg.
# Frames: point, approach and tool_x are in the target frame T; the twist is
# in the inertial frame I (velocity of the centre of mass, angular velocity).
format: srw-target/1
name: target_tumbling
pose:
  position: [3.4, 0.0, 0.0]
  attitude_rpy_deg: [0, 0, 0]
box:
  size: [1.0, 1.0, 1.0]
mass: 800.0
twist:
  linear: [0.005, 0.0, 0.0]
  angular_deg: [2.0, -1.5, 2.5]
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
