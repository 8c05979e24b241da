# The paper's manoeuvre (paper.yaml) with the gains and the command shaping
# srtune found (data/tuning/paper_shaped.yaml -> ../tuning/paper_shaped_gains.yaml):
# the set-point is shaped into the time-optimal straight-line command for
# 89 % of the torque limits and the generalised law tracks it. Settles to
# 1e-3 rad in 4.35 s (paper.yaml: 10.27 s).
format: srw-scenario/1
name: paper_tuned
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
  gains: {file: ../tuning/paper_shaped_gains.yaml}   # K, Lambda and shaping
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
