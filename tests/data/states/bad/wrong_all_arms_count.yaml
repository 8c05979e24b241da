# Defect: all_arms_rates has 8 rates for arms of 7 joints.
format: srw-state/1
joints:
  unit: rad
  all_arms_rates: [0, 0, 0, 0, 0, 0, 0, 0]
