# The paper's simulation (HE Liang et al. 2013, section 3): base attitude and
# all 21 joints driven from the stowed posture to zero by the Lyapunov
# tracking law Tc = Mc (K e_dot + s + Theta_d_dd), s = e_dot + K e, on the full
# nonlinear free-floating plant, under the paper's torque limits.
format: srw-scenario/1
name: paper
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
  torque_limits:
    base: [100, 100, 100]
    joints: 50
simulation:
  duration: 40
  plant: full
  integrator: rk4
  step: 0.005
  output_interval: 0.01
analysis:
  settling_band: 1.0e-3
  precision: 1.0e-9
