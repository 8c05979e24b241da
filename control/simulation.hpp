#pragma once
/// @file
/// The closed-loop executor's engine: the tracking law (tracking_law.hpp) on
/// a plant, with the time history kept in memory and the summary figures
/// computed on the fly. No files: srexec writes them, the gain tuner calls
/// this hundreds of times.
///
/// The loop itself is ClosedLoopStepper (closed_loop_stepper.hpp), the
/// figures RunMonitor (run_monitor.hpp); simulate() composes the two.
///
/// Loop. The controller runs at control instants t_k = k * period: it reads
/// Theta, Theta_dot from the plant's state, recomputes the control mass
/// matrix Mc when the model update interval has elapsed (frozen in between),
/// evaluates the law, maps Tc to actuator torques (T_B = E^-T Tc_att, joint
/// torques), saturates and rate-limits them, and holds the result over
/// [t_k, t_k+1) (zero-order hold) while the integrator advances the plant.
/// With period 0 the law is evaluated continuously, inside every right-hand-
/// side evaluation (for checks against the continuous-time theory). With
/// command shaping (command_shaping.hpp) the command is built once, from the
/// measured Theta(0) taken at rest, and the law tracks it; errors, settling
/// and precision are still measured from the set-point, while the Lyapunov
/// function is the law's (its tracking error, so V(0) = 0 from rest).
///
/// Plants.
/// - FullNonlinear: the Kane model (core/dynamics.hpp, forwardDynamics), base
///   free in translation and rotation, Q = [F_I = 0, T_B, tau]. The state is
///   augmented by J = integral of R_IB T_B dt (the external angular impulse)
///   so that the angular momentum balance L(t) - L(0) - J(t) = 0 can be
///   checked; linear momentum must stay constant (no force on the base).
/// - ControlModel: Mc Theta_dd = Tc in the control coordinates, with the very
///   Mc the controller froze: the plant on which the Lyapunov proof holds
///   exactly (V non-increasing, closed-form error dynamics).
///
/// Integrators: classical RK4 with a fixed step (the control period must be
/// a multiple of it), or Dormand-Prince 5(4) with error control, restarted at
/// every control instant (the held torque jumps there).
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/command_shaping.hpp"
#include "control/control_model.hpp"
#include "control/reference.hpp"
#include "control/tracking_law.hpp"
#include "core/input_error.hpp"
#include "core/integrators.hpp"
#include "core/model.hpp"
#include "core/state_file.hpp"

namespace srw {

inline constexpr double kNotANumber = std::numeric_limits<double>::quiet_NaN();

enum class PlantKind { FullNonlinear, ControlModel };

/// What the law adds for the reference's own motion.
/// - ControlModel: Mc Theta_d_dd, the paper's (its nonlinear terms and, with
///   ControlModelKind::Paper, the base's translation neglected).
/// - InverseDynamics: the torques the reference motion needs on the full
///   plant, [E^T T_B; tau] from core's zero-base-force inverse dynamics at the
///   reference state (zero linear momentum), so that the feedback
///   Mc (K e_dot + Lambda s) only corrects errors: the choice for tracking a
///   planned trajectory exactly.
enum class FeedForward { ControlModel, InverseDynamics };
const char* feedForwardName(FeedForward feedforward);  ///< "control_model", "inverse_dynamics"
enum class IntegratorKind { RungeKutta4, DormandPrince };

/// What stands between the controller and the plant on a real spacecraft,
/// applied inside the loop at the control rate (all off by default; needs a
/// positive control period). Measurement: at every control instant the law
/// reads Theta + n_Theta, Theta_dot + n_rate, with n_i independent zero-mean
/// Gaussian white noise of standard deviation `angle_noise` [rad] and
/// `rate_noise` [rad/s] drawn from std::mt19937_64 seeded by `noise_seed`
/// (a run is reproducible bit for bit). The control mass matrix is still
/// computed at the true configuration (a 1e-4 rad error in it changes the
/// feedback by a relative 1e-4, far below the noise's own effect on it).
/// Actuation: the torque [T_B; tau] the law computes at t_k (after the
/// limits) reaches the plant at t_(k + delay_periods) (zero before: a
/// transport delay of whole periods), multiplied per actuator by
/// `torque_scale` (1 + the scale error). The history and the actuator
/// summaries keep the controller's torques; the errors are the true ones.
struct SensorActuatorModel {
  double angle_noise = 0.0;     ///< [rad] standard deviation on each measured Theta_i
  double rate_noise = 0.0;      ///< [rad/s] standard deviation on each measured Theta_dot_i
  std::uint64_t noise_seed = 1;
  VecX torque_scale;            ///< size 3 + nj, > 0; empty: exact actuators
  int delay_periods = 0;        ///< whole control periods, >= 0
  bool enabled() const { return angle_noise > 0.0 || rate_noise > 0.0 || torque_scale.size() > 0 || delay_periods > 0; }
};

struct ControllerSettings {
  TrackingGains gains;
  ControlModelKind model_kind = ControlModelKind::Paper;
  double period = 0.005;                 ///< [s]; 0: law evaluated continuously
  double model_update_interval = 0.005;  ///< [s]; Mc frozen over it; a multiple of the period
  ActuatorLimits limits;                 ///< on [T_B; tau]
  /// false: the base attitude is not controlled (a free-floating base, no
  /// base torque). The law then acts on the joints only, with the joints'
  /// effective inertia under a torque-free base, the Schur complement
  /// Mc_jj - Mc_ja Mc_aa^-1 Mc_aj (exact for the control model: with T_B = 0
  /// the attitude rows give Theta_dd_att = -Mc_aa^-1 Mc_aj Theta_dd_j); with
  /// ControlModelKind::ZeroLinearMomentum this is the generalised inertia
  /// matrix of a free-floating robot. Attitude errors are still reported.
  bool attitude_control = true;
  /// Shape a set-point into a rest-to-rest command the torque limits can
  /// follow (command_shaping.hpp); the law then tracks the command, and the
  /// errors, settling and precision are still measured from the set-point.
  /// Needs a set-point reference and a controlled attitude.
  CommandShaping shaping;
  FeedForward feedforward = FeedForward::ControlModel;
  SensorActuatorModel sensor_actuator;  ///< noise, scale errors, delay (off by default)
};

struct SimulationSettings {
  double duration = 40.0;  ///< [s]; a multiple of the control period
  PlantKind plant = PlantKind::FullNonlinear;
  IntegratorKind integrator = IntegratorKind::RungeKutta4;
  double step = 0.005;  ///< RK4 step [s]; divides the control period; with period 0 the bookkeeping interval
  AdaptiveOptions adaptive;        ///< Dormand-Prince (tolerances, step bounds)
  double output_interval = 0.01;   ///< history sampling [s]; rounded to a multiple of the control period
};

struct AnalysisSettings {
  double settling_band = 1e-3;  ///< [rad]: settled once |e_i| stays within it
  double precision = 1e-9;      ///< [rad]: converged when every final |e_i| is below it
  /// [N m]: a sign change of an applied torque is counted when it goes from
  /// above +deadband to below -deadband or back (round-off around zero at
  /// convergence is not chatter). The summary also gives the raw count.
  double sign_change_deadband = 1e-6;
};

/// One closed-loop run, fully specified (scenario.hpp loads it from a file).
struct Scenario {
  std::string name;
  std::string source;      ///< scenario file, for messages ("" when built in code)
  std::string robot_file;  ///< resolved path
  RobotState initial_state;
  Reference reference;
  ControllerSettings controller;
  SimulationSettings simulation;
  AnalysisSettings analysis;
};

/// A scenario setting that is invalid; `field()` is its key path in the
/// scenario file (e.g. `controller.period`), so the loader can name it.
/// (The workbench's one error type, core/input_error.hpp, thrown without
/// the file: loadScenarioFile adds it.)
using ScenarioError = InputError;

/// Checks a scenario against its model (sizes, positive period/duration,
/// multiples, gains, limits); throws ScenarioError naming the setting.
void validateScenario(const Model& model, const Scenario& scenario);

/// Hard limit on the control intervals (and RK4 steps) of one run: the
/// counts stay exact in a double and far inside `long`. Runs far shorter than
/// this are still refused by the apps' projected-cost check (see
/// projectedCost) unless the user allows them.
constexpr double kMaxControlIntervals = 1e12;

/// What a run will cost before it starts: control instants, and integrator
/// steps (RK4: exact; Dormand-Prince: at least one per control interval).
struct ProjectedCost {
  double control_intervals = 0.0;
  double integrator_steps = 0.0;
};
ProjectedCost projectedCost(const Scenario& scenario);

/// The interval between control instants [s]: the control period, or with a
/// continuous law (period 0) the bookkeeping interval (the RK4 step, or the
/// output interval for Dormand-Prince).
double controlInterval(const Scenario& scenario);

/// How a run ended. Expected outcomes of a closed loop, not errors.
enum class RunStatus {
  Completed,         ///< reached the duration (or an on_control_instant stop)
  AttitudeSingular,  ///< the base attitude reached the Euler-angle singularity (pitch +-90 deg)
  IntegratorFailed,  ///< Dormand-Prince could not meet its tolerances
  Diverged,          ///< the state became non-finite
};

/// Options of one call that do not change the physics.
struct RunOptions {
  bool record_history = true;
  /// false: skip the momentum bookkeeping of the full plant (the drift
  /// figures and the history's momenta stay NaN). The tuner, which never
  /// reads them, saves a momentum evaluation per control instant.
  bool conservation_checks = true;
  /// Called at every control instant with the simulated time; keep it
  /// cheap. It may throw to abandon the run (a deadline): the exception
  /// leaves simulate() as it is.
  std::function<void(double time)> progress;
  /// Full plant only: called at every control instant, after the record,
  /// with the plant's state (q, u of the robot), the torques [T_B; tau]
  /// applied from this instant on and the external angular impulse so far
  /// (integral of R_IB T_B dt, in I). Returning true ends the run there (status
  /// Completed, end_time = t): how a phase that follows waits for an event
  /// (the capture scenario's grasp closing when the tools reach their handles).
  std::function<bool(double time, const ConstVectorRef& q, const ConstVectorRef& u, const VecX& applied,
                     const Vec3& angular_impulse)>
      on_control_instant;
};

/// One recorded instant (a control instant, every output interval).
struct HistorySample {
  double time = 0.0;
  VecX theta, theta_dot;     ///< control coordinates and rates
  VecX reference;            ///< Theta_d, what the law tracks (the shaped command when shaping is on)
  VecX error;                ///< the scenario's reference (set-point or trajectory) minus Theta, attitude wrapped to (-pi, pi]
  VecX commanded, applied;   ///< actuator torques [T_B; tau] before and after the limits
  double V = 0.0;            ///< 1/2 s^T K s
  Vec3 linear_momentum = Vec3::Constant(kNotANumber);   ///< [kg m/s], I (full plant only)
  Vec3 angular_momentum = Vec3::Constant(kNotANumber);  ///< about the system centre of mass, I
  Vec3 angular_impulse = Vec3::Constant(kNotANumber);   ///< integral of R_IB T_B dt, I
  Vec3 base_position = Vec3::Constant(kNotANumber);     ///< p_IB [m] (full plant)
  double kinetic_energy = 0.0;                  ///< [J]
};

struct CoordinateSummary {
  std::string name;
  double initial_error = 0.0;  ///< [rad]
  double final_error = 0.0;    ///< |e| at the end [rad]
  double peak_error = 0.0;     ///< max |e| [rad]
  double settling_time = kNotANumber;  ///< first instant after which |e| stays within the band [s]; NaN: never
};

struct ActuatorSummary {
  std::string name;
  double limit = 0.0;             ///< [N m] (infinity: none)
  double peak_commanded = 0.0;    ///< [N m]
  double peak_applied = 0.0;      ///< [N m]
  double saturated_fraction = 0.0;  ///< of the control intervals
  int sign_changes = 0;           ///< with the dead band
  int sign_changes_raw = 0;       ///< every strict sign change
};

/// How well Theta followed the scenario's objective (run_monitor.hpp gives
/// the definitions). "Controlled": every coordinate, or the joints only when
/// the base attitude is free (its errors are then reported, not judged).
struct TrackingSummary {
  std::vector<CoordinateSummary> coordinates;  ///< Theta order
  bool converged = false;        ///< completed and every controlled final |e| < precision
  double max_final_error = 0.0;  ///< [rad], controlled coordinates
  double max_final_attitude_error = 0.0;  ///< [rad], all three attitude angles
  double max_final_joint_error = 0.0;     ///< [rad]
  double settling_time = kNotANumber;   ///< max over controlled coordinates [s]; NaN if one never settles
  double precision_time = kNotANumber;  ///< from when on every controlled |e_i| <= precision [s]; NaN: not by the end
  /// Integral of sum_i |e_i| dt [rad s] and of t sum_i |e_i| dt [rad s^2]
  /// over the controlled coordinates (trapezoidal at the control instants;
  /// smooth tuning surrogates).
  double error_integral = 0.0, time_weighted_error_integral = 0.0;
};

/// The actuators' side: [T_B x, y, z; joints].
struct TorqueSummary {
  std::vector<ActuatorSummary> actuators;
  bool limits_respected = true;     ///< every applied |T| <= its limit
  int sign_changes = 0;             ///< total over actuators, dead band applied
  double saturated_fraction = 0.0;  ///< of the control intervals with any actuator saturated
};

/// The law's Lyapunov function V = 1/2 s^T K s on this plant, between
/// consecutive control instants.
struct LyapunovSummary {
  double initial_value = 0.0, final_value = 0.0;
  double max_increase = 0.0;           ///< largest V_k+1 - V_k
  double max_relative_increase = 0.0;  ///< largest (V_k+1 - V_k) / V_k
  int increasing_steps = 0;            ///< intervals where V grew
  int increasing_unsaturated_steps = 0;///< ... with no actuator saturated at their start
  int steps = 0;                       ///< intervals compared
};

/// Conservation on the full plant (NaN for the control model or without
/// RunOptions::conservation_checks): no force acts on the base, so P is
/// constant, and L (about the system centre of mass) changes only by the
/// external angular impulse J of the base torque. Frame I.
struct MomentumSummary {
  double linear_drift = kNotANumber;           ///< max |P(t) - P(0)| [kg m/s]
  double angular_balance_drift = kNotANumber;  ///< max |L(t) - L(0) - J(t)| [kg m^2/s]
  Vec3 linear_initial = Vec3::Constant(kNotANumber);   ///< P(0) [kg m/s]
  Vec3 angular_initial = Vec3::Constant(kNotANumber);  ///< L(0) [kg m^2/s]
  Vec3 angular_final = Vec3::Constant(kNotANumber);    ///< L at end_time [kg m^2/s]
};

/// The shaped command (command_shaping.hpp); NaN when shaping is off.
struct ShapedCommandSummary {
  double duration = kNotANumber;             ///< [s]
  double peak_torque_fraction = kNotANumber; ///< its feed-forward's peak share of the limits
};

/// What the run cost.
struct RunCost {
  double wall_time = 0.0;         ///< [s]
  double real_time_factor = 0.0;  ///< simulated / wall
  long rhs_evaluations = 0;
  long integrator_steps = 0;
  long rejected_steps = 0;        ///< Dormand-Prince only
  long control_updates = 0;
  long model_updates = 0;
};

/// One closed-loop run: how it ended, where the plant was, and what the
/// RunMonitor measured, by theme.
struct SimulationResult {
  using Status = RunStatus;
  Status status = Status::Completed;
  std::string message;              ///< why it ended early ("" when completed)
  double end_time = 0.0;            ///< [s], the last control instant reached
  bool stopped_on_request = false;  ///< RunOptions::on_control_instant ended the run at end_time
  /// Full plant: the robot's state (q, u) at end_time, for a phase that
  /// continues from it (empty for the control-model plant).
  RobotState final_state;

  TrackingSummary tracking;
  TorqueSummary torques;
  LyapunovSummary lyapunov;
  MomentumSummary momentum;
  ShapedCommandSummary command;
  RunCost cost;
  std::vector<HistorySample> history;  ///< every output interval, and the last instant
};

const char* statusName(RunStatus status);

/// Runs the closed loop: a ClosedLoopStepper (closed_loop_stepper.hpp)
/// advanced period by period from t = 0 to the duration, watched by a
/// RunMonitor (run_monitor.hpp). Misuse (an invalid scenario) throws
/// ScenarioError; what happens in the run is the result's status.
SimulationResult simulate(const Model& model, const Scenario& scenario, const RunOptions& options = {});

/// Names of the actuators: base_torque_x/y/z, then each joint's body name.
std::vector<std::string> actuatorNames(const Model& model);

}  // namespace srw
