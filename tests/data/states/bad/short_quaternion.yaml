# Defect: The attitude quaternion has 3 numbers.
format: srw-state/1
base:
  attitude_quaternion: [1, 0, 0]
