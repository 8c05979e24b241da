# Tuning of the paper's own law (Lambda = I fixed): K per base axis and per
# joint index shared by the three identical arms (10 parameters).
format: srw-tuning/1
parameters: {K: grouped, Lambda: fixed}
bounds: {K: [0.5, 10]}
objective: {overshoot_limit: 0.25, chatter_limit: 8}
search:
  global: GN_CRS2_LM
  local: LN_BOBYQA
  global_fraction: 0.3
  max_evaluations: 600
  max_wall_time: 50
  threads: 2
  seed: 1
bound: {time_optimal: false}
