# Tuning of the generalised law Tc = Mc (K e_dot + Lambda s + Theta_d_dd):
# K and Lambda diagonal, each per base axis and per joint index shared by the
# three identical arms (20 parameters). Lambda > 1 removes the paper law's
# rate-1 bound on the convergence.
format: srw-tuning/1
parameters: {K: grouped, Lambda: grouped}
bounds: {K: [0.5, 10], Lambda: [0.5, 20]}
objective: {overshoot_limit: 0.25, chatter_limit: 8}
search:
  global: GN_CRS2_LM
  local: LN_BOBYQA
  global_fraction: 0.3
  max_evaluations: 1000
  max_wall_time: 50
  threads: 2
  seed: 1
bound: {time_optimal: false}
