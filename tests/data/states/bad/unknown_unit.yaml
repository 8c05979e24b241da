# Defect: The joint unit is 'degrees' (expected deg or rad).
format: srw-state/1
joints:
  unit: degrees
  all_arms_positions: [0, 0, 0, 0, 0, 0, 0]
