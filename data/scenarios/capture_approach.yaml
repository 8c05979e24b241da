# Approach, capture and detumble (issue 15): the arms fly along srplan's
# trajectory for the reference capture (capture_approach/execute.yaml,
# tracked by the Lyapunov law with the inverse-dynamics feed-forward on the
# full nonlinear plant, free-floating base with its attitude controlled)
# while the reference cube floats in front of the robot; the grasps close
# one by one (arm 1, then arm 2, then arm 3, 0.5 s apart) from the first
# control instant after the trajectory's end at which every tool is within
# the tolerances of its handle; each closing's impulse absorbs what is left
# of the tool-handle velocity (the tracking error), and the cooperative
# detumble law brings the captured system to rest with the base attitude at
# zero. srexec writes history.csv (phase 1: approach, 2: capture and
# detumble), summary.json and plots (control/capture_scenario.hpp).
format: srw-capture-scenario/1
name: capture_approach
robot: ../robots/he2013.yaml
target: ../targets/capture_reference.yaml
phases:
  approach:
    scenario: capture_approach/execute.yaml
  capture:
    closing_interval: 0.5
    position_tolerance: 0.01
    rotation_tolerance_deg: 1.0
    velocity_tolerance: 0.05
  detumble:
    duration: 40
    period: 0.005
    output_interval: 0.05
    base_attitude_rpy_deg: [0, 0, 0]
    gains: {k_linear: 0.5, k_angular: 0.5, K: 0.5, Lambda: 1.0, self_motion_damping: 5, squeeze_force: 5}
    torque_limits: {base: [100, 100, 100], joints: 50}
    tolerances: {rate: 1e-4, attitude: 1e-6}
