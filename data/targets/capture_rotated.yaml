# The reference capture with the target turned: the same 1 m cube and
# handles (in the target frame) as capture_reference.yaml, the cube turned by
# roll 15, pitch 8, yaw 10 deg (R_IT = Rz(yaw) Ry(pitch) Rx(roll)) and moved
# 0.1 m off the base's axis. Every approach direction and tool frame turns
# with it, so the arms grasp with twisted wrists.
#
# Units: SI (m, kg, kg m^2); angles in degrees where a key ends in _deg.
# Frames: point, approach and tool_x are in the target frame T.
format: srw-target/1
name: target
pose:
  position: [3.3, 0.05, 0.0]
  attitude_rpy_deg: [15, 8, 10]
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
