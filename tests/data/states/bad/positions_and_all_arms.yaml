# Defect: Joint angles given both per arm and for all arms.
format: srw-state/1
joints:
  unit: deg
  positions: [[0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0]]
  all_arms_positions: [0, 0, 0, 0, 0, 0, 0]
