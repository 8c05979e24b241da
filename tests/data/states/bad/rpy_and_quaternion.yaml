# Defect: The base attitude given twice: as rpy_deg and as a quaternion.
format: srw-state/1
base:
  attitude_rpy_deg: [2, 3, 2]
  attitude_quaternion: [1, 0, 0, 0]
