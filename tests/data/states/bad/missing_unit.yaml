# Defect: Joint angles without a unit.
format: srw-state/1
joints:
  all_arms_positions: [0, 0, 0, 0, 0, 0, 0]
