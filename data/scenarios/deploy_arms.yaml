# Tracking a time-varying reference: all three arms deploy from the paper's
# stowed posture along a smooth joint trajectory (deploy_arms.csv, 12 s,
# rest to rest) while the base attitude is held at zero, on the full
# nonlinear plant under the paper's torque limits.
format: srw-scenario/1
name: deploy_arms
robot: ../robots/he2013.yaml
initial_state:
  base: {attitude_rpy_deg: [0, 0, 0]}
  joints:
    unit: deg
    all_arms_positions: [-7.02, 155.24, -142.08, -13.15, -3.37, 0, 0]
reference:
  trajectory: deploy_arms.csv
controller:
  gains:
    K: 1.5
    Lambda: 1
  control_model: paper
  period: 0.005
  torque_limits:
    base: [100, 100, 100]
    joints: robot          # the robot file's joint torque limits (50 N m)
simulation:
  duration: 30
  plant: full
  integrator: rk4
  step: 0.005
  output_interval: 0.01
analysis:
  settling_band: 1.0e-3
  precision: 1.0e-9
