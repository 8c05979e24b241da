# The reference capture target: the paper's 1 m cube (Table 3: 800 kg) in
# front of the base's +x face, on the base's axis. Centre at x = 3.4 m: the
# cube spans x = 2.9 .. 3.9 m, clear of the stowed posture (arms folded back
# over the base) and of the all-zero posture (straight arms end at
# x = 3.27 m, 1.03 m off the axis, with their tools 0.73 m off it; the cube's
# corners are 0.71 m off it).
#
# Units: SI (m); angles in degrees where a key ends in _deg.
# The planner (issue #5) adds mass properties and per-arm handles here.
format: srw-target/1
name: target
pose:                           # the target frame T in the inertial frame
  position: [3.4, 0.0, 0.0]     # m: the cube's centre
  attitude_rpy_deg: [0, 0, 0]
box:
  size: [1.0, 1.0, 1.0]         # m, edge lengths along T's axes
