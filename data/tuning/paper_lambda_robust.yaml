# Robust tuning: the worst case over the paper's initial condition, a mirrored
# attitude error and two seeded draws around the nominal one (attitude +- 1
# deg, joints +- 3 deg). Every evaluation runs all four cases.
format: srw-tuning/1
parameters: {K: grouped, Lambda: grouped}
bounds: {K: [0.5, 10], Lambda: [0.5, 20]}
objective: {overshoot_limit: 0.25, chatter_limit: 8}
search:
  global: none
  local: LN_BOBYQA
  max_evaluations: 400
  max_wall_time: 50
  threads: 2
  seed: 1
robust:
  nominal: true
  initial_states:
    - base: {attitude_rpy_deg: [-2, -3, -2]}
      joints: {unit: deg, all_arms_positions: [-7.02, 155.24, -142.08, -13.15, -3.37, 0, 0]}
  dispersion: {count: 2, attitude_deg: 1.0, joints_deg: 3.0, seed: 1}
bound: {time_optimal: false}
