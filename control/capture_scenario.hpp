#pragma once
/// @file
/// Capture scenario files (format `srw-capture-scenario/1`, YAML): a run of
/// srexec in phases. Paths are relative to the scenario file's directory.
///
///     format: srw-capture-scenario/1
///     name: capture_detumble
///     robot: ../robots/he2013.yaml
///     target: ../targets/capture_tumbling.yaml   # capture target file, with its twist (t = 0)
///     initial_state: {...}                      # robot state map (core/state_file.hpp), at rest
///     phases:
///       drift:      {duration: 2.0}             # [s] the target moves freely, robot at rest
///       capture:                                # the grasps close at the end of the drift
///         position_tolerance: 0.01              # [m]  tool to handle, every arm
///         rotation_tolerance_deg: 1.0           # [deg]
///         velocity_tolerance: 0.2               # [m/s and rad/s] relative tool-handle twist
///       detumble:
///         duration: 60                          # [s]
///         period: 0.005                         # [s] control period = RK4 step
///         output_interval: 0.05                 # [s]
///         base_attitude_rpy_deg: [0, 0, 0]      # set-point
///         gains: {k_linear: 0.5, k_angular: 0.5, K: 0.5, Lambda: 1.0,
///                 self_motion_damping: 5, squeeze_force: 5}
///         torque_limits: {base: [100, 100, 100], joints: 50}   # [N m]
///         tolerances: {rate: 1e-4, attitude: 1e-6}            # [rad/s], [rad]
///
/// The arms are placed at the grasp frames the handles will have at the end
/// of the drift (by srexec, with inverse kinematics from the initial state,
/// base held), in place of a simulated approach; their residual velocity at
/// the grasp is then the handles' own. Unknown keys and non-physical values
/// are InputErrors naming the file and the field.
#include <nlohmann/json.hpp>
#include <string>

#include "control/capture_detumble.hpp"
#include "core/model.hpp"
#include "core/state_file.hpp"

namespace srw {

struct CaptureScenario {
  std::string name;
  std::string source;
  std::string robot_file;
  std::string target_file;
  RobotState initial_state;
  double drift_duration = 0.0;  ///< [s]
  CaptureDetumbleSettings settings;
};

struct LoadedCaptureScenario {
  Model model;
  CaptureScenario scenario;
};

/// Loads and validates a capture scenario and its robot file. Throws
/// InputError naming the file and the field.
LoadedCaptureScenario loadCaptureScenarioFile(const std::string& file_name);

/// The format line of a YAML file ("" when it has none); lets srexec pick
/// the loader.
std::string scenarioFormat(const std::string& file_name);

/// history.csv of a capture run: one row per recorded instant of the
/// drift (`phase` 0) and of the detumble (`phase` 2), time from the start.
std::string captureHistoryCsv(const std::vector<DetumbleSample>& drift, const CaptureDetumbleResult& result,
                              double drift_duration, int welds);

/// summary.json of a capture run (written by writeJsonAtomically: a
/// non-finite figure is an error, exit 3).
nlohmann::json captureSummaryJson(const CaptureScenario& scenario, const CaptureDetumbleResult& result, int welds);

/// A gnuplot script writing the capture run's plots (PNG) into the output
/// directory from its history.csv.
std::string capturePlotScript(const std::string& directory, const std::string& history, int welds);

}  // namespace srw
