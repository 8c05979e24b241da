# Free-drift demonstration: the paper's initial posture with arm 1 already
# unfolding (joints 1-3 moving) and the base left uncontrolled. With no
# external force the momenta stay constant while the base turns.
format: srw-state/1
base:
  attitude_rpy_deg: [2, 3, 2]
joints:
  unit: deg
  all_arms_positions: [-7.02, 155.24, -142.08, -13.15, -3.37, 0, 0]
  rates: [[3, -6, 6, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0]]
