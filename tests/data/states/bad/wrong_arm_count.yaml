# Defect: Two joint lists for a robot of three arms.
format: srw-state/1
joints:
  unit: deg
  positions:
    - [0, 0, 0, 0, 0, 0, 0]
    - [0, 0, 0, 0, 0, 0, 0]
