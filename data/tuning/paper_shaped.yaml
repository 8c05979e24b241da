# Tuning of the generalised law with command shaping: the controller turns
# the set-point into the time-optimal straight-line command for a share f of
# the torque limits (control/command_shaping.hpp) and the law tracks it.
# Tuned: K and Lambda grouped (20) and f (1): 21 parameters. The evaluation
# budget is what ends the run (about 40 s on two idle cores); the wall-time
# limit is only a safety net, so a seed repeats the run exactly.
format: srw-tuning/1
parameters: {K: grouped, Lambda: grouped, shaping: tuned}
bounds: {K: [0.5, 20], Lambda: [0.5, 20], torque_fraction: [0.5, 1]}
objective: {overshoot_limit: 0.25, chatter_limit: 8}
search:
  global: GN_CRS2_LM
  local: LN_BOBYQA
  global_fraction: 0.3
  max_evaluations: 1600
  max_wall_time: 600
  threads: 2
  seed: 1
bound: {time_optimal: false}
