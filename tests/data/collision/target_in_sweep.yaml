# An obstacle-sized "target" in arm 1's sweep (trajectory_sweep.csv): a 0.3 m
# cube at x = 2, z = 0.95 on the base's plane y = 0.
format: srw-target/1
name: obstacle
pose: {position: [2.0, 0.0, 0.95]}
box: {size: [0.3, 0.3, 0.3]}
