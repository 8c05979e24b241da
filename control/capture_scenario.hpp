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
///         closing_interval: 0                   # [s] > 0: one by one, in the handles' order, this far apart
///         closing_time: 0.1                     # [s] gripper closing time: the impulse spread over it
///                                               #     is the holding figure of summary.json (capture_detumble.hpp)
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
/// Without an approach the arms are placed at the grasp frames the handles
/// will have at the end of the drift (by srexec, with inverse kinematics
/// from the initial state, base held); their residual velocity at the grasp
/// is then the handles' own.
///
/// With an approach phase (in place of drift and initial_state) the arms
/// fly to the handles on the full plant:
///
///     phases:
///       approach:
///         scenario: approach_execute.yaml   # srw-scenario/1 tracking a trajectory (srplan's execute.yaml)
///       capture:
///         time: 32.0          # [s from the start] scheduled closing; optional
///         position_tolerance: 0.01
///         ...
///
/// The approach scenario (same robot file) gives the initial state, the
/// trajectory, the tracking law's gains and limits and the integrator; the
/// target moves freely from t = 0 alongside. Closing: at `capture.time`
/// when given (it must not be before the trajectory ends: InputError), else
/// at the first control instant from the trajectory's end on at which every
/// tool is within the capture tolerances of its handle, at the latest at
/// the approach scenario's `simulation.duration`. A closing with a tool
/// outside the tolerances is the run's status grasp_too_far (nothing
/// detumbled). Unknown keys and non-physical values are InputErrors naming
/// the file and the field.
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "control/capture_detumble.hpp"
#include "control/simulation.hpp"
#include "core/model.hpp"
#include "core/state_file.hpp"

namespace srw {

/// The approach phase: a tracking run of the executor (simulation.hpp).
struct CaptureApproach {
  std::string scenario_file;    ///< srw-scenario/1, resolved path
  Scenario scenario;            ///< its run; the reference is a trajectory
  double trajectory_end = 0.0;  ///< [s] the trajectory's last knot
};

struct CaptureScenario {
  std::string name;
  std::string source;
  std::string robot_file;
  std::string target_file;
  RobotState initial_state;     ///< the approach scenario's when there is one
  double drift_duration = 0.0;  ///< [s] (no approach)
  std::optional<CaptureApproach> approach;
  double capture_time = -1.0;   ///< [s from the start] scheduled closing (approach); < 0: on the tolerances
  CaptureDetumbleSettings settings;
};

/// What the approach phase did.
struct ApproachResult {
  SimulationResult run;            ///< the tracking run up to the closing
  double capture_time = 0.0;       ///< [s from the start]
  bool within_tolerances = false;  ///< every tool within the capture tolerances at the closing
  std::string trigger;             ///< "scheduled", "tolerances" or "deadline" (tolerances never met)
  VecX q, u;                       ///< closed-chain state at the closing (target: its free motion)
  std::vector<DetumbleSample> history;  ///< every output interval of the capture settings
};

/// Runs the approach of `scenario` (which must have one) on the full plant
/// while the target (`model.target`, state `target_start` at t = 0) moves
/// freely, and stops at the closing (file comment). `model`'s welds are the
/// grasps that will close; they are measured, not enforced, here.
ApproachResult runApproach(const ClosedChainModel& model, const FreeBodyState& target_start,
                           const CaptureScenario& scenario, const std::function<void(double)>& progress = nullptr);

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

/// history.csv of a capture run: one row per recorded instant before the
/// capture (`phase` 0 for a drift, 1 for an approach) and of the detumble
/// (`phase` 2), time from the start (the detumble's shifted by capture_time).
std::string captureHistoryCsv(const std::vector<DetumbleSample>& before, const CaptureDetumbleResult& result,
                              double capture_time, int welds, int before_phase = 0);

/// summary.json of a capture run (`approach` when the scenario has one),
/// written by writeJsonAtomically: a non-finite figure is an error, exit 3.
nlohmann::json captureSummaryJson(const CaptureScenario& scenario, const CaptureDetumbleResult& result, int welds,
                                  const ApproachResult* approach = nullptr);

/// A gnuplot script writing the capture run's plots (PNG) into the output
/// directory from its history.csv.
std::string capturePlotScript(const std::string& directory, const std::string& history, int welds);

}  // namespace srw
