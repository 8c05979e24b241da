# Defect: The base angular velocity given in rad/s and in deg/s.
format: srw-state/1
base:
  angular_velocity: [0, 0, 0]
  angular_velocity_deg: [0, 0, 0]
