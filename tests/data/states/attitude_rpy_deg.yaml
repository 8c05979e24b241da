# The attitude roll 10, pitch -20, yaw 30 deg (R_IB = Rz(30) Ry(-20) Rx(10)),
# as rpy_deg; attitude_rpy.yaml and attitude_quaternion.yaml give the same one.
format: srw-state/1
base:
  position: [1.0, -2.0, 0.5]
  velocity: [0.1, -0.2, 0.05]
  attitude_rpy_deg: [10, -20, 30]
  angular_velocity_deg: [1, 2, -3]
