# A state of he2013 with every speed non-zero (for srmodel's JSON checks).
format: srw-state/1
base:
  position: [0.2, -0.1, 0.3]
  attitude_rpy_deg: [5, -10, 15]
  velocity: [0.05, -0.02, 0.01]
  angular_velocity_deg: [0.5, -1.0, 2.0]
joints:
  unit: deg
  positions:
    - [-7.02, 155.24, -142.08, -13.15, -3.37, 0, 0]
    - [10, 20, 30, 40, 50, 60, 70]
    - [-1, -2, -3, -4, -5, -6, -7]
  rates:
    - [1, -2, 3, -4, 5, -6, 7]
    - [2, 2, -2, 2, -2, 2, -2]
    - [-3, 1, 4, -1, 5, -9, 2]
