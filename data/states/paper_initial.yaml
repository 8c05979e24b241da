# The paper's initial state (section 3): base attitude [2, 3, 2] deg
# (roll, pitch, yaw; R_IB = Rz(yaw) Ry(pitch) Rx(roll)), every arm at the
# stowed posture of arm 1, everything at rest.
format: srw-state/1
base:
  position: [0, 0, 0]            # m, inertial
  attitude_rpy_deg: [2, 3, 2]
  velocity: [0, 0, 0]            # m/s, base centre of mass, inertial
  angular_velocity: [0, 0, 0]    # rad/s, base frame
joints:
  unit: deg
  all_arms_positions: [-7.02, 155.24, -142.08, -13.15, -3.37, 0, 0]
