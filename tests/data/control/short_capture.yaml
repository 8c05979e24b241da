# A short capture scenario for the command-line tests: the tumbling cube,
# 0.5 s of drift, 5 s of detumble with tolerances it reaches in that time.
format: srw-capture-scenario/1
name: short_capture
robot: ../../../data/robots/he2013.yaml
target: ../../../data/targets/capture_tumbling.yaml
initial_state:
  joints: {unit: deg, all_arms_positions: [0, 30, -60, 30, 0, 0, 0]}
phases:
  drift: {duration: 0.5}
  capture: {position_tolerance: 0.01, rotation_tolerance_deg: 1.0, velocity_tolerance: 0.2}
  detumble:
    duration: 5
    output_interval: 0.1
    tolerances: {rate: 0.05, attitude: 0.01}
