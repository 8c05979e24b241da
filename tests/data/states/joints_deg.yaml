# Joint angles and rates of the three arms of he2013 in degrees, each arm
# different (the ordering is arm-major); joints_rad.yaml: the same in radians.
format: srw-state/1
joints:
  unit: deg
  positions:
    - [-7.02, 155.24, -142.08, -13.15, -3.37, 0, 0]
    - [10, 20, 30, 40, 50, 60, 70]
    - [-1, -2, -3, -4, -5, -6, -7]
  rates:
    - [1, 2, 3, 4, 5, 6, 7]
    - [0, 0, 0, 0, 0, 0, 0]
    - [-0.5, 0.5, -0.5, 0.5, -0.5, 0.5, -0.5]
