# A gains file with command shaping (tests: a scenario that reads it must not shape on its own).
format: srw-gains/1
K: 2
Lambda: 3
shaping: {torque_fraction: 0.7, intervals: 50}
