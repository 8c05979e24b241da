# attitude_rpy_deg.yaml in radians (Python math.radians).
format: srw-state/1
base:
  position: [1.0, -2.0, 0.5]
  velocity: [0.1, -0.2, 0.05]
  attitude_rpy: [0.17453292519943295, -0.3490658503988659, 0.5235987755982988]
  angular_velocity: [0.017453292519943295, 0.03490658503988659, -0.05235987755982989]
