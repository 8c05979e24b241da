#pragma once
/// @file
/// Every figure the READMEs quote about the reference manoeuvre, as the tests
/// assert it: the documented value and its tolerance live here, once, and
/// the READMEs cite this file (README.md, control/README.md,
/// control/tuning/README.md, planning/README.md). Change a figure in both
/// places or the suite
/// fails. Speed figures (wall times, evaluations per second, real-time
/// factors) are not here: they are measured by the benchmarks, never
/// asserted.
///
/// Tolerances come from how far the figure itself can move, never from a
/// measurement plus a margin:
/// - a time measured on the closed loop (settling, "1e-9 rad from") is an
///   index on the control grid, so one control period (5 ms) of slack, and
///   the other times (bounds, command durations) are quoted to that grid too;
/// - a ratio or a physical magnitude (torque, momentum distance, an error
///   not yet at round-off): 1e-3 relative, so the READMEs print such figures
///   to at least 3-4 significant digits;
/// - a fraction of control intervals (saturation): one interval of the run;
/// - counts (sign changes, V increases): exact;
/// - an error at round-off (< 1e-12 rad): a decade, since its last bits
///   follow the summation order, not the physics;
/// - a figure the README states as a bound ("within 1 %") is asserted as
///   that bound.
namespace srw::documented {

/// data/scenarios/paper.yaml controller.period [s]: the grid of every
/// settling time.
inline constexpr double kControlPeriod = 0.005;
inline constexpr double kTimeTolerance = kControlPeriod;
inline constexpr double kRelativeTolerance = 1e-3;
/// Below this an error is at round-off and is pinned to a decade.
inline constexpr double kRoundOff = 1e-12;
/// 40 s at 5 ms: one control interval as a fraction of the paper run.
inline constexpr double kFractionTolerance = kControlPeriod / 40.0;

// ---------------------------------------------------------------------------
// The paper's law on the paper manoeuvre (control/README.md, "Default gains"):
// K = k I, Lambda = I, full plant, paper limits, 40 s, RK4 5 ms.
struct GainSweepRow {
  double K;
  double settling_s;        ///< to 1e-3 rad
  double final_error_rad;   ///< max over the coordinates at 40 s
  bool converged;           ///< final error below the 1e-9 rad precision
  double saturated_fraction;
  int sign_changes;         ///< total over the 24 actuators
  int V_increases;          ///< control intervals where V grew
};
inline constexpr GainSweepRow kGainSweep[] = {
    {0.5, 18.450, 2.117e-8, false, 0.010125, 32, 0},
    {1.0, 12.375, 1.4e-14, true, 0.024000, 36, 0},
    {1.5, 10.270, 1.6e-16, true, 0.030625, 30, 0},
    {2.0, 8.960, 3.5e-17, true, 0.034250, 31, 44},
    {3.0, 8.415, 2.3e-17, true, 0.038875, 44, 48},
    {5.0, 8.295, 1.8e-17, true, 0.062625, 48, 41},
};
/// The paper's gains (K = 1.5): README.md, control/README.md and
/// control/tuning/README.md quote this settling time.
inline constexpr double kPaperSettling_s = 10.270;
/// ... and 1e-9 rad on every coordinate from this time on.
inline constexpr double kPaperPrecisionFrom_s = 24.220;
/// The step's unsaturated command at t = 0 (largest base axis, largest joint).
inline constexpr double kPaperInitialBaseTorque_Nm = 492.0;
inline constexpr double kPaperInitialJointTorque_Nm = 114.3;

// ---------------------------------------------------------------------------
// Command shaping (control/README.md, "Command shaping"): the tuned gains of
// data/tuning/paper_shaped_gains.yaml with the torque fraction f varied.
struct ShapingSweepRow {
  double torque_fraction;   ///< 0: the shipped gains file's own f (0.888)
  double command_s;
  double settling_s;
  double final_error_rad;   ///< at round-off
  double saturated_fraction;
  int max_sign_changes_per_actuator;
  double precision_from_s;  ///< 1e-9 rad from
};
inline constexpr ShapingSweepRow kShapingSweep[] = {
    {0.6, 5.292, 5.205, 1e-31, 0.00925, 5, 9.965},
    {0.7, 4.899, 4.815, 1e-31, 0.015625, 5, 9.980},
    {0.8, 4.583, 4.550, 1e-31, 0.021375, 5, 10.160},
    {0.0, 4.350, 4.350, 2e-31, 0.040625, 4, 10.340},
    {0.95, 4.205, 5.825, 8e-30, 0.0695, 6, 12.575},
    {1.0, 4.099, 6.135, 2e-29, 0.1055, 6, 13.165},
};
/// The same gains with a step instead of the shaped command.
inline constexpr double kUnshapedSettling_s = 9.975;
inline constexpr double kUnshapedSaturatedFraction = 0.207;
/// The shipped tuned run (data/scenarios/paper_tuned.yaml): README.md,
/// control/README.md, control/tuning/README.md.
inline constexpr double kTunedSettling_s = 4.350;
inline constexpr double kTunedTorqueFraction = 0.888;

// ---------------------------------------------------------------------------
// The physical limit (control/tuning/README.md, "The physical limit").
/// Largest per-axis figure: joint 2 of arm 2 (a joint's estimate).
inline constexpr double kPerAxisFigure_s = 3.493;
inline constexpr double kPerAxisMomentumDistance = 171.0;  ///< N m s^2, joint 2 of arm 2
/// The base axes' angular-momentum bound (pitch).
inline constexpr double kBaseAxesBound_s = 3.135;
inline constexpr double kPitchMomentumDistance = 344.5;  ///< N m s^2
/// Rest to rest onto the exact target: 2 sqrt(D / F) for pitch.
inline constexpr double kPitchRestToRest_s = 3.650;
/// A pure 3 deg pitch step, arms straight and held, on the locked inertia.
inline constexpr double kPurePitchStep_s = 3.81;
/// tuned / per-axis figure and tuned / base axes' bound (README.md too).
inline constexpr double kTunedOverPerAxis = 1.245;
inline constexpr double kTunedOverBaseAxes = 1.387;
/// The straight-line command at f = 1 and the tuned run's distance to it.
inline constexpr double kTunedOverStraightLineCommand = 1.061;
/// The tuner's first horizon for the paper defaults: 1.25 x 10.27 s + 1 s.
inline constexpr double kPaperTuningHorizon_s = 13.84;
/// Momentum balance on full-plant runs, as bounds: integral (T - t) Tc_i dt
/// against the path's D_i, relative, roll and yaw / pitch (8.9 % on the
/// shaped run: the README said 8 % before the suite checked it); the actual
/// path's D against the straight path's.
inline constexpr double kMomentumBalanceRollYaw = 0.01;
inline constexpr double kMomentumBalancePitch = 0.09;
inline constexpr double kPathMomentumDistance = 0.03;

/// srtune's end-to-end test (test_srtune): paper_shaped.yaml with a budget of
/// 1000 evaluations, seed 3 (control/tuning/README.md, Figures). With this
/// stop's merged executor the search stops on its own after 989 evaluations
/// (the budget bound before; the change was not traced to one commit).
inline constexpr int kSrtuneTestBudget = 1000;
inline constexpr int kSrtuneTestEvaluations = 989;
inline constexpr double kSrtuneTestSettling_s = 4.380;
inline constexpr double kSrtuneTestOverPerAxis = 1.254;
inline constexpr double kSrtuneTestOverBaseAxes = 1.397;

/// The paper law's best single scalar K (test_gain_tuner's sweep).
inline constexpr double kBestScalarK = 5.0;
inline constexpr double kBestScalarSettling_s = 8.295;

/// The 4-joint test robot's time-optimal manoeuvre (N = 128) and the limits
/// between its nodes; the shoulder's straight-path figure it beats.
inline constexpr double kSmallRobotTimeOptimal_s = 1.99;
inline constexpr double kSmallRobotTorqueRatioBetweenNodes = 1.043;
inline constexpr double kSmallRobotShoulderFigure_s = 2.29;

// ---------------------------------------------------------------------------
// Capture planning (planning/README.md, "Base modes"): the reference capture
// (data/targets/capture_reference.yaml, free base, seed 1). The README gives
// orders of magnitude ("~1e-5 rad"), so they are asserted to a factor
// sqrt(10) either way (half a decade), the claim such a figure makes.
inline constexpr double kReferenceCaptureDrift_rad = 1e-5;
inline constexpr double kStraightInterpolationDrift_rad = 6e-3;
inline constexpr double kOrderOfMagnitude = 3.1622776601683795;  // sqrt(10)

}  // namespace srw::documented
