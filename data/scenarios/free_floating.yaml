# The free-floating check: the same arm deployment (deploy_arms.csv) with the
# base attitude not controlled (no base torque). The joints are controlled
# with their free-floating inertia (control_model zero_linear_momentum, base
# rotation eliminated too). No external torque or force acts, so linear and
# angular momentum stay zero and the base turns as momentum conservation
# dictates; summary.json reports the momentum drift.
format: srw-scenario/1
name: free_floating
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
  control_model: zero_linear_momentum
  base_attitude: free
  period: 0.005
  torque_limits:
    base: [0, 0, 0]        # no base actuator (with base_attitude: free, T_B = 0 anyway)
    joints: robot
simulation:
  duration: 30
  plant: full
  integrator: rk4
  step: 0.005
  output_interval: 0.01
analysis:
  settling_band: 1.0e-3
  precision: 1.0e-9
