#pragma once
/// @file
/// Scenario files (format `srw-scenario/1`, YAML): one closed-loop run of
/// the executor. Paths inside are relative to the scenario file's directory.
///
///     format: srw-scenario/1
///     name: paper
///     robot: ../robots/he2013.yaml
///     initial_state:                       # a state map (core/state_file.hpp)
///       base: {attitude_rpy_deg: [2, 3, 2]}
///       joints: {unit: deg, all_arms_positions: [-7.02, 155.24, -142.08, -13.15, -3.37, 0, 0]}
///     reference:                           # exactly one of:
///       setpoint:                          #   a state map without rates
///         base: {attitude_rpy_deg: [0, 0, 0]}
///         joints: {unit: deg, all_arms_positions: [0, 0, 0, 0, 0, 0, 0]}
///       # trajectory: capture.csv          #   a trajectory file (joint_trajectory.hpp)
///     controller:
///       gains:                             # or gains: {file: tuned.yaml} (srw-gains/1)
///         K: {base: [1.5, 1.5, 1.5], joints: {all_arms: [1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5]}}
///         Lambda: 1                        # optional, default identity (the paper's law)
///       control_model: paper               # or zero_linear_momentum (control_model.hpp)
///       base_attitude: controlled          # or free: no base torque, joints only (simulation.hpp)
///       feedforward: control_model         # or inverse_dynamics: the full plant's torques for the
///                                          # reference's motion (simulation.hpp, FeedForward)
///       period: 0.005                      # [s] zero-order hold; 0: continuous law
///       model_update_interval: 0.005       # [s] Mc frozen over it; default: the period
///       torque_limits:                     # or: none
///         base: [100, 100, 100]            # [N m] about the base axes; 0 = no actuator
///         joints: 50                       # [N m] number | robot | {all_arms: [..]} | [[arm 1..], ..]
///       torque_rate_limits: none           # optional, same form as torque_limits [N m/s]
///       shaping: none                      # or {torque_fraction: 0.8, intervals: 200}: track the
///                                          # limits' time-optimal command to the set-point (command_shaping.hpp;
///                                          # needs every actuator limited and no rate limits)
///     simulation:
///       duration: 40                       # [s]
///       plant: full                        # or control_model
///       integrator: rk4                    # or dormand_prince
///       step: 0.005                        # [s] RK4 step; default: the period
///       tolerances: {relative: 1e-10, absolute: 1e-12}   # dormand_prince
///       output_interval: 0.01              # [s] history sampling
///     analysis:
///       settling_band: 1e-3                # [rad]
///       precision: 1e-9                    # [rad]
///       sign_change_deadband: 1e-6         # [N m]
///     tuning: {...}                        # optional: srtune's settings (srw-tuning/1 map); ignored here
///
/// A gains file (`srw-gains/1`) holds `K`, optional `Lambda` and optional
/// `shaping` (the command shaping the gains were tuned with, same form as in
/// a scenario); a scenario that reads a gains file with `shaping` may repeat
/// it but not give a different one.
///
/// A gain matrix (K, Lambda) is one of: a number (times identity);
/// `{diagonal: [3 + nj values]}`; `{base: number | [3], joints: number |
/// [[arm 1 ...], ...] | {all_arms: [per joint]}}` (a diagonal);
/// `{matrix: [[...], ...]}` (full, symmetric positive definite).
#include <optional>
#include <string>

#include "control/simulation.hpp"
#include "core/model.hpp"
#include "core/yaml_field.hpp"

namespace srw {

struct LoadedScenario {
  Model model;
  Scenario scenario;
};

/// Loads and validates a scenario file and the robot file it names. Throws
/// srw::InputError naming the file and the field of the problem.
LoadedScenario loadScenarioFile(const std::string& file_name);

/// Reads a gain matrix (forms in the file comment) for the robot.
MatX readGainMatrix(const Model& model, const YamlField& field);

/// Reads `K` and optional `Lambda` from a map (a scenario's controller.gains
/// or a gains file's root).
TrackingGains readGains(const Model& model, const YamlField& map);

/// Reads a `shaping` entry: `none` or `{torque_fraction: f, intervals: N}`
/// (both optional; f in (0, 1], N >= 2).
CommandShaping readCommandShaping(const YamlField& field);

/// What a gains file holds.
struct GainsFile {
  TrackingGains gains;
  std::optional<CommandShaping> shaping;  ///< when the file has `shaping`
};

/// Loads a gains file (`format: srw-gains/1`, keys K, Lambda, shaping).
GainsFile loadGainsFile(const Model& model, const std::string& file_name);

/// The text of a gains file (diagonal gains written as `diagonal`, others
/// as `matrix`), with the coordinate names in a comment; `shaping` is
/// written when given.
std::string formatGainsYaml(const Model& model, const TrackingGains& gains,
                            const std::optional<CommandShaping>& shaping = std::nullopt);

/// The text of a scenario file that loads back as `scenario` (every setting
/// written out, numbers to 17 digits), with `comment` as its first lines (each
/// prefixed "# "). A trajectory reference is written as `reference.trajectory:
/// trajectory_file` (the caller writes that file); a set-point as its angles.
/// Infinite torque limits are written as `none` (all of them) and a mix of
/// finite and infinite ones is refused (std::invalid_argument), as are
/// scenarios with shaping from a gains file (they are written inline).
std::string formatScenarioYaml(const Model& model, const Scenario& scenario, const std::string& trajectory_file,
                               const std::string& comment = "");

}  // namespace srw
