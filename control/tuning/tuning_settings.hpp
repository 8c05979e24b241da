#pragma once
/// @file
/// What the gain tuner does, and its file format `srw-tuning/1` (YAML): a
/// file of its own, or the same map as the `tuning:` section of a scenario
/// file. Every key is optional; the defaults are the values shown.
///
///     format: srw-tuning/1
///     parameters:
///       K: grouped            # grouped | independent | uniform
///       Lambda: fixed         # fixed (the scenario's; identity = the paper's law) | grouped | independent | uniform
///       shaping: fixed        # fixed (the scenario's controller.shaping) | tuned: shape the set-point
///                             # (control/command_shaping.hpp) and tune its torque fraction with the gains
///     bounds:                 # [lower, upper], > 0, lower < upper (searched on a log scale)
///       K: [0.5, 10]
///       Lambda: [0.5, 20]
///       torque_fraction: [0.3, 1]   # the command's share of the torque limits, at most 1
///     objective:
///       settling_band: 1e-3   # [rad]; default: the scenario's analysis.settling_band
///       precision: 1e-9       # [rad]; default: the scenario's analysis.precision (checked once, at the end)
///       evaluation_duration: auto   # [s] simulated per evaluation; auto: from the initial run (see below)
///       overshoot_limit: 0.25 # past the target, as a fraction of the largest initial error of its kind (attitude, joints)
///       chatter_limit: 8      # applied-torque sign changes per actuator (the scenario's dead band)
///     search:
///       global: GN_CRS2_LM    # GN_DIRECT_L | GN_CRS2_LM | GN_ISRES | none
///       local: LN_BOBYQA      # LN_BOBYQA | LN_SBPLX | LN_COBYLA | none
///       global_fraction: 0.3  # share of each chain's evaluations spent in the global stage
///       max_evaluations: 1200 # over all chains
///       max_wall_time: 50     # [s] of search; then the best gains so far (budget_limited)
///       threads: 2            # independent search chains run in parallel
///       seed: 1               # NLopt's random seed (srtune --seed overrides)
///     robust:                 # tune the worst case over several initial conditions
///       nominal: true         # include the scenario's own initial state
///       initial_states:       # state maps (core/state_file.hpp), e.g.
///         - {base: {attitude_rpy_deg: [-2, 3, 1]}, joints: {unit: deg, all_arms_positions: [...]}}
///       dispersion: {count: 0, attitude_deg: 1.0, joints_deg: 2.0, seed: 1}
///     bound:
///       time_optimal: false   # also solve the minimum-time manoeuvre of the plant (Ipopt; minutes on the paper scenario)
///       nodes: 64             # its time grid (the limits hold between the nodes only on a fine grid)
///       max_wall_time: 120    # [s]
///
/// Groups. `grouped`: one gain per base axis (roll, pitch, yaw) and one per
/// joint index shared by every arm that has that joint (identical arms get
/// identical gains: 3 + 7 = 10 values for the reference robot);
/// `independent`: one per control coordinate (3 + nj); `uniform`: a single
/// scalar for the whole diagonal. Tuned matrices are diagonal.
///
/// Evaluation duration `auto`: the scenario's duration, shortened to
/// 1.25 x the initial gains' settling time + 1 s when that is shorter. A run's
/// trajectory does not depend on where it stops (fixed-step integration), so
/// the settling time seen in the short run is the full run's unless the error
/// leaves the band again later; the tuned gains are verified once over the
/// full duration (that run also checks the final precision).
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/input_error.hpp"
#include "core/model.hpp"
#include "core/state_file.hpp"
#include "core/yaml_field.hpp"

namespace srw {

/// Which entries of a gain matrix the tuner varies.
enum class GainFreedom { Fixed, Uniform, Grouped, Independent };

const char* gainFreedomName(GainFreedom freedom);

/// A seeded random spread of initial conditions around the scenario's.
struct InitialDispersion {
  int count = 0;               ///< number of dispersed cases
  double attitude_deg = 1.0;   ///< uniform in +- this, per attitude angle [deg]
  double joints_deg = 2.0;     ///< uniform in +- this, per joint [deg]
  unsigned seed = 1;
};

struct TuningSettings {
  GainFreedom K = GainFreedom::Grouped;
  GainFreedom Lambda = GainFreedom::Fixed;
  double K_lower = 0.5, K_upper = 10.0;            ///< [1/s]
  double Lambda_lower = 0.5, Lambda_upper = 20.0;  ///< [1/s]
  /// Tune the command shaping's torque fraction (and switch shaping on).
  bool tune_shaping = false;
  double torque_fraction_lower = 0.3, torque_fraction_upper = 1.0;

  std::optional<double> settling_band;        ///< [rad]; nullopt: the scenario's
  std::optional<double> precision;            ///< [rad]; nullopt: the scenario's
  std::optional<double> evaluation_duration;  ///< [s]; nullopt: auto
  double overshoot_limit = 0.25;  ///< fraction of the largest initial error of the kind (tuning_objective.hpp)
  int chatter_limit = 8;          ///< sign changes per actuator

  std::string global_algorithm = "GN_CRS2_LM";  ///< or "none"
  std::string local_algorithm = "LN_BOBYQA";    ///< or "none"
  double global_fraction = 0.3;
  int max_evaluations = 1200;
  double max_wall_time = 50.0;  ///< [s]
  int threads = 2;
  unsigned seed = 1;

  bool include_nominal = true;
  std::vector<RobotState> initial_states;
  InitialDispersion dispersion;

  bool time_optimal_bound = false;
  int bound_nodes = 64;
  double bound_max_wall_time = 120.0;  ///< [s]
};

/// Names accepted for `search.global` / `search.local`.
const std::vector<std::string>& globalAlgorithmNames();
const std::vector<std::string>& localAlgorithmNames();

/// A setting that is invalid; `field()` is its key path in the tuning file.
/// (The workbench's one error type, core/input_error.hpp, thrown without
/// the file: the loaders add it.)
using TuningSettingsError = InputError;

/// Checks ranges and names (bounds positive and ordered, known algorithms,
/// budgets positive, at least one case, state sizes); throws
/// TuningSettingsError naming the setting.
void validateTuningSettings(const Model& model, const TuningSettings& settings);

/// Reads a tuning map (the root of a tuning file); throws InputError.
TuningSettings readTuningSettings(const Model& model, const YamlField& root);

/// Loads and validates a tuning file; throws InputError naming file and field.
TuningSettings loadTuningFile(const Model& model, const std::string& file_name);

/// The `tuning:` section of a scenario file (the same map as a tuning file;
/// the executor ignores it), or nullopt when the scenario has none. Errors
/// name the scenario file and `tuning.<field>`.
std::optional<TuningSettings> loadScenarioTuningSection(const Model& model, const std::string& scenario_file);

}  // namespace srw
