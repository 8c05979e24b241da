# Defect: A typo: 'attitude_rpy_degs'.
format: srw-state/1
base:
  attitude_rpy_degs: [2, 3, 2]
