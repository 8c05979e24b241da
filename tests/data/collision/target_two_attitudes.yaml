# Defect: two attitudes given.
format: srw-target/1
pose: {position: [3.4, 0, 0], attitude_rpy_deg: [0, 0, 10], attitude_quaternion: [1, 0, 0, 0]}
box: {size: [1, 1, 1]}
