# A bad scenario (bad_shaping_rate_limits.yaml); otherwise the paper scenario cut to 1 s.
format: srw-scenario/1
name: bad_shaping_rate_limits
robot: ../../../data/robots/he2013.yaml
initial_state:
  base: {attitude_rpy_deg: [2, 3, 2]}
  joints: {unit: deg, all_arms_positions: [-7.02, 155.24, -142.08, -13.15, -3.37, 0, 0]}
reference:
  setpoint:
    base: {attitude_rpy_deg: [0, 0, 0]}
    joints: {unit: deg, all_arms_positions: [0, 0, 0, 0, 0, 0, 0]}
controller:
  gains: {K: 1.5}
  shaping: {torque_fraction: 0.8}
  period: 0.005
  torque_limits: {base: [100, 100, 100], joints: 50}
  torque_rate_limits: {base: [500, 500, 500], joints: 200}
simulation:
  duration: 1
  output_interval: 0.05
