# A quick tuning (about 10 s on two cores): K and Lambda grouped, a local
# search from the scenario's gains only, a small budget. For demos and tests;
# data/tuning/paper_lambda.yaml is the full run.
format: srw-tuning/1
parameters: {K: grouped, Lambda: grouped}
bounds: {K: [0.5, 10], Lambda: [0.5, 20]}
objective: {overshoot_limit: 0.25, chatter_limit: 8}
search:
  global: none
  local: LN_BOBYQA
  max_evaluations: 120
  max_wall_time: 30
  threads: 2
  seed: 1
bound: {time_optimal: false}
