# The paper's simulation (paper.yaml) with the torque limits removed: the
# paper's third conclusion is that the law works saturated and unsaturated.
format: srw-scenario/1
name: paper_unlimited
robot: ../robots/he2013.yaml
initial_state:
  base:
    attitude_rpy_deg: [2, 3, 2]
  joints:
    unit: deg
    all_arms_positions: [-7.02, 155.24, -142.08, -13.15, -3.37, 0, 0]
reference:
  setpoint:
    base: {attitude_rpy_deg: [0, 0, 0]}
    joints: {unit: deg, all_arms_positions: [0, 0, 0, 0, 0, 0, 0]}
controller:
  gains:
    K: 1.5
    Lambda: 1
  control_model: paper
  period: 0.005
  model_update_interval: 0.005
  torque_limits: none
simulation:
  duration: 40
  plant: full
  integrator: rk4
  step: 0.005
  output_interval: 0.01
analysis:
  settling_band: 1.0e-3
  precision: 1.0e-9
