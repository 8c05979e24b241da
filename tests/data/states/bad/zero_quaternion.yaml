# Defect: The attitude quaternion is [0, 0, 0, 0].
format: srw-state/1
base:
  attitude_quaternion: [0, 0, 0, 0]
