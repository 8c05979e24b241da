# Capture and detumble (issue 15): the reference cube tumbling at 3.5 deg/s
# (data/targets/capture_tumbling.yaml) drifts for 2 s while the three arms
# wait, at rest, at the grasp frames its handles reach at t = 2 s (placed by
# inverse kinematics from the posture below, base held); the grasps close
# with the handles' own velocity as the residual (a few cm/s), the capture
# impulse absorbs it, and the cooperative detumble law brings the target to
# rest and the base attitude back to zero within the paper's torque limits.
# srexec writes history.csv, summary.json and plots (control/capture_scenario.hpp).
format: srw-capture-scenario/1
name: capture_detumble
robot: ../robots/he2013.yaml
target: ../targets/capture_tumbling.yaml
initial_state:
  base: {attitude_rpy_deg: [0, 0, 0]}
  joints: {unit: deg, all_arms_positions: [0, 30, -60, 30, 0, 0, 0]}
phases:
  drift: {duration: 2.0}
  capture:
    position_tolerance: 0.01
    rotation_tolerance_deg: 1.0
    velocity_tolerance: 0.2
  detumble:
    duration: 60
    period: 0.005
    output_interval: 0.05
    base_attitude_rpy_deg: [0, 0, 0]
    gains: {k_linear: 0.5, k_angular: 0.5, K: 0.5, Lambda: 1.0, self_motion_damping: 5, squeeze_force: 5}
    torque_limits: {base: [100, 100, 100], joints: 50}
    tolerances: {rate: 1e-4, attitude: 1e-6}
