# The reference capture (data/targets/capture_reference.yaml from the
# paper's stowed posture, free base) over realistic dispersions: where the
# cube really is (5 cm, 2 deg per axis, 1 sigma), what it weighs (10 %), the
# handles' placement on it (2 mm), the start attitude (0.2 deg, measured and
# planned from) and attitude rate (0.005 deg/s, unknown to the planner), the
# joint encoders' start offsets (0.01 deg), white noise on the measured
# angles (1e-4 rad) and rates (1e-4 rad/s), actuator torque scale errors
# (2 %) and a control delay of 0..2 periods. Format: campaign/campaign_file.hpp.
#
#   srcampaign data/campaigns/reference_capture.yaml --output out/campaign
#
# Units: SI; angles in degrees where a key ends in _deg.
format: srw-campaign/1
name: reference_capture
mode: plan_and_execute
samples: 200
seed: 1
sample_time_budget: 300
base:
  robot: ../robots/he2013.yaml
  start: ../states/paper_initial.yaml
  target: ../targets/capture_reference.yaml
  planner: {base_mode: free, margin: 0.02, time_budget: 20, seed: 1, planner: rrtconnect}
  execution: {period: 0.005, settle_time: 3, position_tolerance: 1.0e-3, angle_tolerance_deg: 0.1}
criteria:
  max_base_drift_deg: 0.5
  max_peak_joint_torque: 50
dispersions:
  target_position_m: {distribution: normal, sigma: 0.05}
  target_attitude_deg: {distribution: normal, sigma: 2}
  handle_offset_m: {distribution: normal, sigma: 0.002}
  target_mass_relative: {distribution: normal, sigma: 0.1}
  target_inertia_relative: {distribution: normal, sigma: 0.1}
  start_attitude_deg: {distribution: normal, sigma: 0.2}
  start_attitude_rate_deg_s: {distribution: normal, sigma: 0.005}
  joint_angle_offset_deg: {distribution: normal, sigma: 0.01}
  angle_noise_rad: 1.0e-4
  rate_noise_rad_s: 1.0e-4
  torque_scale_error: {distribution: normal, sigma: 0.02}
  control_delay_s: {distribution: uniform, lower: 0, upper: 0.01}
