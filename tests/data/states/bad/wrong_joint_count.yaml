# Defect: The second arm's list (joints.positions[1]) has 6 angles, not 7.
format: srw-state/1
joints:
  unit: deg
  positions:
    - [0, 0, 0, 0, 0, 0, 0]
    - [0, 0, 0, 0, 0, 0]
    - [0, 0, 0, 0, 0, 0, 0]
