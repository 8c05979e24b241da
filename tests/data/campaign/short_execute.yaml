# An execute-only campaign for the command-line tests: the paper scenario cut
# to 1 s (../control/short_paper.yaml) over start dispersions and the sensor
# and actuator errors. A few seconds in all.
format: srw-campaign/1
name: short_execute
mode: execute_only
samples: 24
seed: 7
base:
  scenario: ../control/short_paper.yaml
criteria:
  max_peak_joint_torque: 50
  margin: 0.0
dispersions:
  start_attitude_deg: {distribution: normal, sigma: 0.5}
  start_attitude_rate_deg_s: {distribution: uniform, lower: -0.05, upper: 0.05}
  joint_angle_offset_deg: {distribution: normal, sigma: 0.1, lower: -0.2, upper: 0.2}
  angle_noise_rad: 1.0e-4
  rate_noise_rad_s: 1.0e-4
  torque_scale_error: {distribution: uniform, lower: -0.05, upper: 0.05}
  control_delay_s: {distribution: uniform, lower: 0, upper: 0.015}
