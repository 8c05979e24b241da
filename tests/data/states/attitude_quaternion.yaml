# attitude_rpy_deg.yaml as a quaternion [w, x, y, z] = q_z(30) q_y(-20) q_x(10),
# each factor [cos(a/2), sin(a/2) along its axis] (computed with Python's math).
format: srw-state/1
base:
  position: [1.0, -2.0, 0.5]
  velocity: [0.1, -0.2, 0.05]
  attitude_quaternion: [0.943714364147489, 0.12767944069578063, -0.14487812541736914, 0.2685358227515692]
  angular_velocity: [0.017453292519943295, 0.03490658503988659, -0.05235987755982989]
