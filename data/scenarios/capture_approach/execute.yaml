# The approach of data/scenarios/capture_approach.yaml: srplan's plan for the
# reference capture (data/targets/capture_reference.yaml) from the paper's
# stowed posture, produced from the repository root by
#   srplan data/targets/capture_reference.yaml --robot data/robots/he2013.yaml \
#     --start data/states/paper_initial.yaml --output DIR
# (DIR/execute.yaml and DIR/trajectory.csv copied here, the robot path made
# relative; srplan 2d3908d, 23.96 s trajectory, executed tool error 2e-6 m).
# Written by srplan: tracks the plan (trajectory.csv) on the full nonlinear plant with
# the controller the plan was verified with. Run: srexec execute.yaml --output DIR
format: srw-scenario/1
name: capture
robot: ../../robots/he2013.yaml
initial_state:
  base:
    position: [0, 0, 0]
    attitude_quaternion: [0.99936081600410409, 0.016986987597731623, 0.026473457279326391, 0.016986987597731623]
    velocity: [0, 0, 0]
    angular_velocity: [0, 0, 0]
  joints:
    unit: rad
    positions: [[-0.12252211349000193, 2.7094491307959974, -2.4797638012335437, -0.22951079663725435, -0.05881759579220891, 0, 0], [-0.12252211349000193, 2.7094491307959974, -2.4797638012335437, -0.22951079663725435, -0.05881759579220891, 0, 0], [-0.12252211349000193, 2.7094491307959974, -2.4797638012335437, -0.22951079663725435, -0.05881759579220891, 0, 0]]
    rates: [[0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0]]
reference:
  trajectory: trajectory.csv
controller:
  gains:
    K: {diagonal: [1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5]}
    Lambda: {diagonal: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]}
  control_model: zero_linear_momentum
  base_attitude: controlled
  feedforward: inverse_dynamics
  period: 0.0050000000000000001
  model_update_interval: 0.0050000000000000001
  torque_limits: {base: [100, 100, 100], joints: [[50, 50, 50, 50, 50, 50, 50], [50, 50, 50, 50, 50, 50, 50], [50, 50, 50, 50, 50, 50, 50]]}
  torque_rate_limits: none
simulation:
  duration: 26.960000000000001
  plant: full
  integrator: rk4
  step: 0.0050000000000000001
  output_interval: 0.01
analysis:
  settling_band: 0.001
  precision: 1.0000000000000001e-09
  sign_change_deadband: 9.9999999999999995e-07
