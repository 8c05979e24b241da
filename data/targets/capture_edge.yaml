# A capture at the edge of the workspace: the reference cube and handles
# (capture_reference.yaml) 0.1 m further out, centre at x = 3.5 m. Every arm
# grasps almost stretched out: with all three reaching at once the base
# recoils ~6 cm (the system centre of mass stays put), and the grasp frames
# go out of reach between 3.55 and 3.6 m (srplan then reports
# "unreachable" with the distance); at 3.55 m the straight 0.15 m approach
# no longer fits inside the reach.
#
# Units: SI (m, kg, kg m^2); angles in degrees where a key ends in _deg.
# Frames: point, approach and tool_x are in the target frame T.
format: srw-target/1
name: target
pose:
  position: [3.5, 0.0, 0.0]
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
