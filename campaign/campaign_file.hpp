#pragma once
/// @file
/// Monte-Carlo campaign files (format `srw-campaign/1`, YAML): a base case
/// and the dispersions around it. Paths are relative to the campaign file.
///
///     format: srw-campaign/1
///     name: reference_capture
///     mode: plan_and_execute        # or plan_only, execute_only
///     samples: 24
///     seed: 1                       # sample i's numbers come from (seed, i) alone
///     sample_time_budget: 120       # [s] wall time of one sample; over it: recorded as timed out
///     base:
///       robot: ../robots/he2013.yaml            # optional with a scenario (its robot)
///       start: ../states/paper_initial.yaml     # plan modes: srw-state/1 (at rest)
///       target: ../targets/capture_reference.yaml   # plan modes: srw-target/1 with handles
///       scenario: ../scenarios/paper.yaml       # execute_only: an srw-scenario/1 run
///       planner: {base_mode: free, margin: 0.02, time_budget: 20, seed: 1, planner: rrtconnect, duration: 0}
///       execution: {period: 0.005, settle_time: 3, position_tolerance: 1e-3, angle_tolerance_deg: 0.1}
///     criteria:                     # a sample succeeds when every one holds (all optional)
///       max_base_drift_deg: 1       # executed final |Log(R_0^T R_end)|
///       max_settling_time: 60       # [s] every controlled coordinate within the band by then (unset: not judged)
///       max_peak_joint_torque: 50   # [N m] applied (the limits themselves are always checked)
///       margin: 0.02                # [m] execute_only: self-clearance of the executed motion
///     dispersions:                  # each optional; a distribution per component
///       target_position_m: {distribution: normal, sigma: 0.05}     # each axis of I
///       target_attitude_deg: {distribution: normal, sigma: 2}      # rotation vector, T axes
///       handle_offset_m: {distribution: uniform, lower: -0.005, upper: 0.005}  # each handle, T axes
///       target_mass_relative: {distribution: normal, sigma: 0.1}   # mass (1 + x)
///       target_inertia_relative: {distribution: normal, sigma: 0.1}  # inertia (1 + x)
///       start_attitude_deg: {distribution: normal, sigma: 0.5}     # roll, pitch, yaw added
///       start_attitude_rate_deg_s: {distribution: normal, sigma: 0.01}  # base angular velocity, B
///       joint_angle_offset_deg: {distribution: normal, sigma: 0.05}  # each joint, at the start
///       angle_noise_rad: 1e-4       # standard deviation of the white noise on measured angles
///       rate_noise_rad_s: 1e-4      # ... on measured rates
///       torque_scale_error: {distribution: uniform, lower: -0.05, upper: 0.05}  # each actuator: (1 + x)
///       control_delay_s: {distribution: uniform, lower: 0, upper: 0.01}  # rounded to whole periods
///
/// A distribution is `{distribution: normal, sigma: s, mean: m, lower: a,
/// upper: b}` (truncated to [a, b], default m -/+ 3 s, by rejection) or
/// `{distribution: uniform, lower: a, upper: b}`; bounds in the key's unit.
///
/// What the planner knows. The target dispersions are where the target
/// really is and what it weighs, and the planner plans against them (a
/// perfect perception: the campaign measures the planner's and executor's
/// robustness to the geometry). The start attitude is measured and planned
/// from; the start attitude rate and the joint angle offsets are not: the
/// plan starts at rest at the nominal joints and the executor starts the
/// plant where it really is (the feedback absorbs the difference). The
/// noise, torque scale errors and delay act inside the executor
/// (control/simulation.hpp, SensorActuatorModel).
///
/// Errors are srw::InputError naming the file and the field.
#include <cstdint>
#include <optional>
#include <random>
#include <string>

#include "control/simulation.hpp"
#include "core/model.hpp"
#include "core/yaml_field.hpp"
#include "planning/capture_planner.hpp"
#include "planning/capture_target.hpp"

namespace srw {

enum class CampaignMode { PlanAndExecute, PlanOnly, ExecuteOnly };
const char* campaignModeName(CampaignMode mode);  ///< "plan_and_execute", "plan_only", "execute_only"

/// A scalar distribution.
struct Distribution {
  enum class Kind { Normal, Uniform };
  Kind kind = Kind::Normal;
  double mean = 0.0, sigma = 0.0;  ///< normal
  double lower = 0.0, upper = 0.0; ///< the support (normal: the truncation)
  /// One draw (a truncated normal by rejection: its acceptance is at least
  /// that of [mean - sigma, mean + sigma] when the bounds contain it, and
  /// readDistribution requires the bounds to keep >= 1 % of the mass).
  double sample(std::mt19937_64& random) const;
};

/// Reads a distribution map (forms in the file comment); `scale` converts
/// the file's unit to SI (e.g. pi/180 for a _deg key).
Distribution readDistribution(const YamlField& field, double scale = 1.0);

struct Dispersions {
  std::optional<Distribution> target_position;      ///< [m] per axis of I
  std::optional<Distribution> target_attitude;      ///< [rad] per rotation-vector component (T)
  std::optional<Distribution> handle_offset;        ///< [m] per axis of T, per handle
  std::optional<Distribution> target_mass;          ///< relative
  std::optional<Distribution> target_inertia;       ///< relative
  std::optional<Distribution> start_attitude;       ///< [rad] per roll, pitch, yaw
  std::optional<Distribution> start_attitude_rate;  ///< [rad/s] per axis of B
  std::optional<Distribution> joint_angle_offset;   ///< [rad] per joint
  double angle_noise = 0.0;                         ///< [rad] standard deviation
  double rate_noise = 0.0;                          ///< [rad/s] standard deviation
  std::optional<Distribution> torque_scale_error;   ///< relative, per actuator
  std::optional<Distribution> control_delay;        ///< [s]
};

struct CampaignCriteria {
  double max_base_drift = std::numeric_limits<double>::infinity();         ///< [rad]
  double max_settling_time = std::numeric_limits<double>::infinity();      ///< [s]
  double max_peak_joint_torque = std::numeric_limits<double>::infinity();  ///< [N m]
  double margin = 0.02;  ///< [m] execute_only self-clearance (plan modes: the planner's margin)
};

/// A loaded campaign: everything one sample needs, immutable while it runs.
struct Campaign {
  std::string file;   ///< as given
  std::string text;   ///< the file's contents (a resumed campaign must be the same)
  std::string name;
  CampaignMode mode = CampaignMode::PlanAndExecute;
  int samples = 0;
  std::uint64_t seed = 1;
  double sample_time_budget = 600.0;  ///< [s] wall
  std::string robot_file;             ///< resolved
  Model model;
  RobotState start;
  std::optional<CaptureTarget> target;   ///< plan modes
  std::string target_file;
  std::optional<Scenario> scenario;      ///< execute_only
  CapturePlannerOptions planner;
  Dispersions dispersions;
  CampaignCriteria criteria;
};

/// Loads and validates a campaign file and the files it names.
Campaign loadCampaignFile(const std::string& file_name);

}  // namespace srw
