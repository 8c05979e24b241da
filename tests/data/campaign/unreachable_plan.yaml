# A plan-only campaign whose target is out of reach (../planning/
# target_unreachable.yaml): every sample must be recorded as a planning
# failure with the planner's status.
format: srw-campaign/1
name: unreachable_plan
mode: plan_only
samples: 2
seed: 3
base:
  robot: ../../../data/robots/he2013.yaml
  start: ../../../data/states/paper_initial.yaml
  target: ../planning/target_unreachable.yaml
  planner: {time_budget: 2}
dispersions:
  target_position_m: {distribution: normal, sigma: 0.01}
