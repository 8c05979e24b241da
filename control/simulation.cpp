#include "control/simulation.hpp"

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <deque>
#include <optional>
#include <random>

#include "control/control_coordinates.hpp"
#include "core/dynamics.hpp"
#include "core/free_floating.hpp"
#include "core/kinematics.hpp"

namespace srw {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

bool isMultiple(double value, double unit) {
  const double ratio = value / unit;
  return std::abs(ratio - std::round(ratio)) <= 1e-9 * std::max(1.0, ratio);
}

// Counts of steps stay far inside `long` (validateScenario refuses more
// than kMaxControlIntervals): lround of 1e19 would be undefined, and the
// run silently one step long.
long roundedRatio(double value, double unit) {
  const double ratio = value / unit;
  if (!(ratio < 9e15)) throw std::invalid_argument("step count " + std::to_string(ratio) + " overflows");
  return std::max(1L, std::lround(ratio));
}

// The interval between control instants (with period 0, the bookkeeping
// interval: the RK4 step, or the output interval for Dormand-Prince).
double controlInterval(const Scenario& scenario) {
  if (scenario.controller.period > 0.0) return scenario.controller.period;
  return scenario.simulation.integrator == IntegratorKind::RungeKutta4 ? scenario.simulation.step
                                                                        : scenario.simulation.output_interval;
}

// Strict sign changes, and sign changes across a dead band [-d, d].
struct SignCounter {
  int last_strict = 0, last_banded = 0;
  int strict = 0, banded = 0;
  void add(double value, double deadband) {
    const int sign = value > 0.0 ? 1 : (value < 0.0 ? -1 : 0);
    if (sign != 0) {
      if (last_strict != 0 && sign != last_strict) ++strict;
      last_strict = sign;
    }
    const int banded_sign = value > deadband ? 1 : (value < -deadband ? -1 : 0);
    if (banded_sign != 0) {
      if (last_banded != 0 && banded_sign != last_banded) ++banded;
      last_banded = banded_sign;
    }
  }
};

// Everything one run works on; one per simulate() call (thread-safe use).
class ClosedLoop {
 public:
  ClosedLoop(const Model& model, const Scenario& scenario)
      : model_(model),
        scenario_(scenario),
        data_(model),
        feedforward_data_(model),
        n_(3 + model.nj),
        full_(scenario.simulation.plant == PlantKind::FullNonlinear),
        continuous_(scenario.controller.period == 0.0) {
    theta_.resize(n_);
    theta_dot_.resize(n_);
    error_ = VecX::Zero(n_);
    commanded_ = VecX::Zero(n_);
    applied_ = VecX::Zero(n_);
    previous_applied_ = VecX::Zero(n_);
    Tc_applied_ = VecX::Zero(n_);
    Q_ = VecX::Zero(model.nv);
    q_scratch_ = neutralConfiguration(model);
    u_scratch_ = VecX::Zero(model.nv);
    feedforward_ = VecX::Zero(n_);
    const SensorActuatorModel& errors = scenario.controller.sensor_actuator;
    imperfect_ = errors.enabled();
    noise_.seed(errors.noise_seed);
    torque_scale_ = errors.torque_scale.size() == n_ ? errors.torque_scale : VecX::Ones(n_);
    delayed_.assign(static_cast<std::size_t>(std::max(0, errors.delay_periods)), VecX::Zero(n_));
    plant_torque_ = VecX::Zero(n_);
  }

  // Initial plant state: full = [q; u; J = 0], control model = [Theta; Theta_dot].
  VecX initialState() const {
    const RobotState& initial = scenario_.initial_state;
    if (full_) {
      VecX y = VecX::Zero(model_.nq + model_.nv + 3);
      y.head(model_.nq) = initial.q;
      y.segment(model_.nq, model_.nv) = initial.u;
      normalizeConfiguration(model_, y.head(model_.nq));
      return y;
    }
    VecX y(2 * n_);
    VecX theta(n_), theta_dot(n_);
    controlState(model_, initial.q, initial.u, theta, theta_dot);
    y << theta, theta_dot;
    return y;
  }

  void measure(const VecX& y) {
    if (full_) {
      controlState(model_, y.head(model_.nq), y.segment(model_.nq, model_.nv), theta_, theta_dot_);
    } else {
      theta_ = y.head(n_);
      theta_dot_ = y.tail(n_);
      // The control coordinates are the plant's own here: the singularity of
      // E still ends the run, as on the real plant.
      angleRatesFromAngularVelocity(theta_.head<3>());
    }
    sensed_theta_ = theta_;
    sensed_theta_dot_ = theta_dot_;
    const SensorActuatorModel& errors = scenario_.controller.sensor_actuator;
    if (errors.angle_noise > 0.0 || errors.rate_noise > 0.0) {
      // One draw per coordinate and instant, angles then rates, in a fixed
      // order: the sequence depends on the seed alone.
      for (int i = 0; i < n_; ++i) sensed_theta_[i] += errors.angle_noise * gaussian_(noise_);
      for (int i = 0; i < n_; ++i) sensed_theta_dot_[i] += errors.rate_noise * gaussian_(noise_);
    }
  }

  // Mc from the measured state (call after measure()).
  void updateModel(const VecX& y) {
    if (full_) {
      controlMassMatrix(model_, data_, y.head(model_.nq), scenario_.controller.model_kind, Mc_);
    } else {
      plantStateFromControlState(model_, theta_, theta_dot_, Vec3::Zero(), Vec3::Zero(), q_scratch_, u_scratch_);
      controlMassMatrix(model_, data_, q_scratch_, scenario_.controller.model_kind, Mc_);
      Mc_factor_.compute(Mc_);
    }
    if (!scenario_.controller.attitude_control) {
      // The law sees only the joints, with their inertia under a torque-free base.
      const int nj = model_.nj;
      law_matrix_.setZero(n_, n_);
      law_matrix_.bottomRightCorner(nj, nj) = eliminateLeadingCoordinates(Mc_, 3);
    }
    ++model_updates_;
  }

  // The law at the measured state, time t; the applied torque moves from
  // previous_applied_ at most by the rate bound over dt (dt = 0: none).
  void command(double t, double dt) {
    scenario_.reference.evaluate(t, reference_, reference_scratch_);
    if (shaped_) {
      objective_ = reference_.position;
      shaped_->evaluate(t, reference_);
    }
    reference_position_ = reference_.position;
    const bool inverse_dynamics = scenario_.controller.feedforward == FeedForward::InverseDynamics;
    if (inverse_dynamics) inverseDynamicsFeedForward();
    if (scenario_.controller.attitude_control) {
      evaluateTrackingLaw(scenario_.controller.gains, Mc_, sensed_theta_, sensed_theta_dot_, reference_, law_);
      if (inverse_dynamics) law_.Tc += feedforward_ - Mc_ * reference_.acceleration;
      error_ = law_.error;
      if (shaped_) {
        // Reported from the set-point: the manoeuvre is done when Theta is
        // there, not when it follows the command.
        for (int i = 0; i < 3; ++i) error_[i] = wrappedAngleDifference(objective_[i], theta_[i]);
        error_.tail(model_.nj) = objective_.tail(model_.nj) - theta_.tail(model_.nj);
      }
    } else {
      // Attitude errors hidden from the law (it cannot act on them), reported.
      for (int i = 0; i < 3; ++i) error_[i] = wrappedAngleDifference(reference_.position[i], theta_[i]);
      reference_.position.head<3>() = sensed_theta_.head<3>();
      reference_.rate.head<3>() = sensed_theta_dot_.head<3>();
      evaluateTrackingLaw(scenario_.controller.gains, law_matrix_, sensed_theta_, sensed_theta_dot_, reference_, law_);
      if (inverse_dynamics) law_.Tc += feedforward_ - law_matrix_ * reference_.acceleration;
      error_.tail(model_.nj) = law_.error.tail(model_.nj);
      law_.Tc.head<3>().setZero();
    }
    if (imperfect_) {
      // Reported errors are the true ones (the law saw the noisy ones).
      const VecX& goal = shaped_ ? objective_ : reference_position_;
      for (int i = 0; i < 3; ++i) error_[i] = wrappedAngleDifference(goal[i], theta_[i]);
      error_.tail(model_.nj) = goal.tail(model_.nj) - theta_.tail(model_.nj);
    }
    const Vec3 rpy = sensed_theta_.head<3>();  // the controller's own attitude estimate maps Tc to T_B
    actuatorTorquesFromControlTorque(rpy, law_.Tc, commanded_);
    const ActuatorLimits& limits = scenario_.controller.limits;
    if (dt > 0.0) {
      applyActuatorLimits(limits, commanded_, previous_applied_, dt, applied_);
    } else {
      for (int i = 0; i < n_; ++i) applied_[i] = std::clamp(commanded_[i], -limits.torque[i], limits.torque[i]);
    }
    plant_torque_ = applied_;
    if (imperfect_) {
      if (!delayed_.empty()) {
        delayed_.push_back(applied_);
        plant_torque_ = delayed_.front();
        delayed_.pop_front();
      }
      plant_torque_.array() *= torque_scale_.array();
    }
    // The control-model plant is driven in control coordinates at its true attitude.
    controlTorqueFromActuatorTorques(theta_.head<3>(), plant_torque_, Tc_applied_);
    Q_.tail(n_) = plant_torque_;
  }

  // The control torque the reference motion needs on the full plant,
  // Tc_ff = [E^T T_B; tau] at the reference state (zero linear momentum, no
  // force on the base), into feedforward_.
  void inverseDynamicsFeedForward() {
    const int nj = model_.nj;
    const Vec3 rpy = reference_.position.head<3>(), rpy_rate = reference_.rate.head<3>();
    plantStateFromControlState(model_, reference_.position, reference_.rate, Vec3::Zero(), Vec3::Zero(), q_scratch_,
                               u_scratch_);
    const VecX u = zeroLinearMomentumSpeeds(model_, feedforward_data_, q_scratch_, u_scratch_.tail(model_.nv - 3));
    VecX nu_dot(model_.nv - 3);
    nu_dot.head<3>() = angularVelocityFromAngleRates(rpy) * reference_.acceleration.head<3>() +
                       angularVelocityFromAngleRatesDerivative(rpy, rpy_rate) * rpy_rate;
    nu_dot.tail(nj) = reference_.acceleration.tail(nj);
    const VecX torques = zeroBaseForceInverseDynamics(model_, feedforward_data_, q_scratch_, u, nu_dot);
    controlTorqueFromActuatorTorques(rpy, torques, feedforward_);
  }

  OdeRightHandSide rightHandSide() {
    return [this](double t, const VecX& y, VecX& y_dot) {
      ++evaluations_;
      y_dot.resize(y.size());
      if (continuous_) {
        measure(y);
        command(t, 0.0);
      }
      if (full_) {
        const int nx = model_.nq + model_.nv;
        stateDerivative(model_, data_, y.head(nx), Q_, y_dot.head(nx));
        y_dot.tail<3>() = data_.R_IL[0] * plant_torque_.head<3>();  // d/dt J = R_IB T_B
      } else {
        y_dot.head(n_) = y.tail(n_);
        y_dot.tail(n_) = Mc_factor_.solve(Tc_applied_);
      }
    };
  }

  StateProjection projection() {
    if (!full_) return nullptr;
    return [this](VecX& y) { normalizeConfiguration(model_, y.head(model_.nq)); };
  }

  const Model& model_;
  const Scenario& scenario_;
  Data data_;
  Data feedforward_data_;  // the inverse dynamics of the reference
  const int n_;
  const bool full_, continuous_;
  MatX Mc_, law_matrix_;
  Eigen::LLT<MatX> Mc_factor_;
  TrackingReference reference_, reference_scratch_;
  TrackingLawOutput law_;
  std::optional<ShapedCommand> shaped_;  // the command the law tracks, when shaping is on
  VecX objective_;           // the set-point (set only when shaping)
  VecX reference_position_;  // Theta_d
  VecX error_;  // as reported: the law's e = Theta_d - Theta, or from the set-point (shaping), or with a free attitude
  VecX theta_, theta_dot_, commanded_, applied_, previous_applied_, Tc_applied_, Q_;
  VecX q_scratch_, u_scratch_;
  // The sensor and actuator model (SensorActuatorModel).
  bool imperfect_ = false;
  VecX sensed_theta_, sensed_theta_dot_;  // what the law reads
  std::mt19937_64 noise_;
  std::normal_distribution<double> gaussian_;
  VecX torque_scale_;
  std::deque<VecX> delayed_;  // torques computed, not yet at the plant (oldest first)
  VecX plant_torque_;         // what the plant receives over this interval
  VecX feedforward_;  // Tc_ff (FeedForward::InverseDynamics)
  long evaluations_ = 0, model_updates_ = 0;
};

}  // namespace

const char* feedForwardName(FeedForward feedforward) {
  return feedforward == FeedForward::InverseDynamics ? "inverse_dynamics" : "control_model";
}

const char* statusName(SimulationResult::Status status) {
  switch (status) {
    case SimulationResult::Status::Completed: return "completed";
    case SimulationResult::Status::AttitudeSingular: return "attitude_singular";
    case SimulationResult::Status::IntegratorFailed: return "integrator_failed";
    case SimulationResult::Status::Diverged: return "diverged";
  }
  return "unknown";
}

std::vector<std::string> actuatorNames(const Model& model) {
  std::vector<std::string> names = {"base_torque_x", "base_torque_y", "base_torque_z"};
  for (int j = 0; j < model.nj; ++j) names.push_back(model.bodies[model.joint_body[j]].name);
  return names;
}

void validateScenario(const Model& model, const Scenario& scenario) {
  const int n = 3 + model.nj;
  const RobotState& initial = scenario.initial_state;
  if (initial.q.size() != model.nq || initial.u.size() != model.nv || !initial.q.allFinite() || !initial.u.allFinite())
    throw ScenarioError("initial_state", "expected a finite state of the robot's size");
  if (scenario.reference.size() != n)
    throw ScenarioError("reference", "expected " + std::to_string(n) + " control coordinates");
  try {
    validateGains(scenario.controller.gains, n);
  } catch (const std::invalid_argument& error) {
    throw ScenarioError("controller.gains", error.what());
  }
  const ActuatorLimits& limits = scenario.controller.limits;
  if (limits.torque.size() != n || limits.rate.size() != n)
    throw ScenarioError("controller.torque_limits", "expected " + std::to_string(n) + " actuator limits");
  for (int i = 0; i < n; ++i) {
    if (!(limits.torque[i] >= 0.0)) throw ScenarioError("controller.torque_limits", "limits must not be negative");
    if (!(limits.rate[i] > 0.0)) throw ScenarioError("controller.torque_rate_limits", "rate limits must be positive");
  }
  const ControllerSettings& controller = scenario.controller;
  const SimulationSettings& simulation = scenario.simulation;
  if (!(controller.period >= 0.0) || !std::isfinite(controller.period))
    throw ScenarioError("controller.period", "must be positive (or 0 for a continuous law)");
  if (!(simulation.duration > 0.0) || !std::isfinite(simulation.duration))
    throw ScenarioError("simulation.duration", "must be positive");
  if (!(simulation.output_interval > 0.0)) throw ScenarioError("simulation.output_interval", "must be positive");
  if (simulation.integrator == IntegratorKind::RungeKutta4) {
    if (!(simulation.step > 0.0) || !std::isfinite(simulation.step))
      throw ScenarioError("simulation.step", "must be positive");
    if (controller.period > 0.0 && !isMultiple(controller.period, simulation.step))
      throw ScenarioError("simulation.step", "the control period must be a whole number of integration steps");
  } else {
    const AdaptiveOptions& adaptive = simulation.adaptive;
    if (!(adaptive.relative_tolerance > 0.0) || !(adaptive.absolute_tolerance > 0.0))
      throw ScenarioError("simulation.tolerances", "must be positive");
  }
  if (controller.period == 0.0 && limits.hasRateLimits())
    throw ScenarioError("controller.torque_rate_limits", "need a positive control period");
  const double interval = controlInterval(scenario);
  if (!(simulation.duration / interval <= kMaxControlIntervals))
    throw ScenarioError("simulation.duration", "needs " + std::to_string(simulation.duration / interval) +
                                                   " control intervals, more than the limit " +
                                                   std::to_string(kMaxControlIntervals));
  if (simulation.integrator == IntegratorKind::RungeKutta4 &&
      !(simulation.duration / simulation.step <= kMaxControlIntervals))
    throw ScenarioError("simulation.step", "needs " + std::to_string(simulation.duration / simulation.step) +
                                               " integration steps, more than the limit " +
                                               std::to_string(kMaxControlIntervals));
  if (!isMultiple(simulation.duration, interval))
    throw ScenarioError("simulation.duration", "must be a whole number of control periods");
  if (!(controller.model_update_interval > 0.0) || !isMultiple(controller.model_update_interval, interval) ||
      controller.model_update_interval < interval * (1.0 - 1e-9))
    throw ScenarioError("controller.model_update_interval", "must be a positive whole number of control periods");
  const CommandShaping& shaping = controller.shaping;
  if (shaping.enabled) {
    if (scenario.reference.isTrajectory())
      throw ScenarioError("controller.shaping", "shapes a set-point; the reference is a trajectory");
    if (!controller.attitude_control)
      throw ScenarioError("controller.shaping", "needs a controlled base attitude (base_attitude: controlled)");
    if (!(shaping.torque_fraction > 0.0 && shaping.torque_fraction <= 1.0))
      throw ScenarioError("controller.shaping.torque_fraction", "must be in (0, 1]");
    if (shaping.intervals < 2 || shaping.intervals > kMaxShapingIntervals)
      throw ScenarioError("controller.shaping.intervals",
                          "must be in [2, " + std::to_string(kMaxShapingIntervals) + "]");
    if (!limits.hasTorqueLimits())
      throw ScenarioError("controller.shaping", "needs torque limits (it shapes the command to them)");
    // A straight-line command moves every coordinate, and through the
    // coupling of Mc every actuator has to act.
    const std::vector<std::string> names = actuatorNames(model);
    for (int i = 0; i < n; ++i)
      if (limits.torque[i] == 0.0)
        throw ScenarioError("controller.torque_limits",
                            "shaping needs every actuator, and " + names[i] + " has none (limit 0)");
    // The command's feed-forward steps at the start, the switch and the end;
    // a rate limiter would cut those steps and the command would not be followed.
    if (limits.hasRateLimits())
      throw ScenarioError("controller.shaping", "does not model torque_rate_limits; use one or the other");
  }
  const SensorActuatorModel& errors = controller.sensor_actuator;
  if (!(errors.angle_noise >= 0.0) || !std::isfinite(errors.angle_noise))
    throw ScenarioError("controller.sensor_actuator.angle_noise", "must be a finite standard deviation >= 0");
  if (!(errors.rate_noise >= 0.0) || !std::isfinite(errors.rate_noise))
    throw ScenarioError("controller.sensor_actuator.rate_noise", "must be a finite standard deviation >= 0");
  if (errors.torque_scale.size() != 0) {
    if (errors.torque_scale.size() != n)
      throw ScenarioError("controller.sensor_actuator.torque_scale", "expected " + std::to_string(n) + " factors");
    for (int i = 0; i < n; ++i)
      if (!(errors.torque_scale[i] > 0.0) || !std::isfinite(errors.torque_scale[i]))
        throw ScenarioError("controller.sensor_actuator.torque_scale", "factors must be finite and positive");
  }
  if (errors.delay_periods < 0 || errors.delay_periods > 100000)
    throw ScenarioError("controller.sensor_actuator.delay_periods", "must be in [0, 100000]");
  if (errors.enabled() && controller.period == 0.0)
    throw ScenarioError("controller.sensor_actuator", "needs a positive control period (noise and delay act per period)");
  const AnalysisSettings& analysis = scenario.analysis;
  if (!(analysis.settling_band > 0.0)) throw ScenarioError("analysis.settling_band", "must be positive");
  if (!(analysis.precision > 0.0)) throw ScenarioError("analysis.precision", "must be positive");
  if (!(analysis.sign_change_deadband >= 0.0))
    throw ScenarioError("analysis.sign_change_deadband", "must not be negative");
}

ProjectedCost projectedCost(const Scenario& scenario) {
  ProjectedCost cost;
  const double interval = controlInterval(scenario);
  cost.control_intervals = scenario.simulation.duration / interval;
  cost.integrator_steps = scenario.simulation.integrator == IntegratorKind::RungeKutta4
                              ? scenario.simulation.duration / scenario.simulation.step
                              : cost.control_intervals;
  return cost;
}

SimulationResult simulate(const Model& model, const Scenario& scenario, const RunOptions& options) {
  validateScenario(model, scenario);
  const auto wall_start = std::chrono::steady_clock::now();
  const int n = 3 + model.nj;
  const double interval = controlInterval(scenario);
  const long steps = roundedRatio(scenario.simulation.duration, interval);
  const long update_every = roundedRatio(scenario.controller.model_update_interval, interval);
  const long output_every = roundedRatio(scenario.simulation.output_interval, interval);
  const bool rk4 = scenario.simulation.integrator == IntegratorKind::RungeKutta4;
  const long substeps = rk4 ? roundedRatio(interval, scenario.simulation.step) : 0;
  const double h = rk4 ? interval / static_cast<double>(substeps) : 0.0;
  const ActuatorLimits& limits = scenario.controller.limits;
  const AnalysisSettings& analysis = scenario.analysis;

  ClosedLoop loop(model, scenario);
  const bool full = loop.full_;
  VecX y = loop.initialState();
  const OdeRightHandSide f = loop.rightHandSide();
  const StateProjection project = loop.projection();
  RungeKutta4 runge_kutta;
  AdaptiveOptions adaptive = scenario.simulation.adaptive;

  SimulationResult result;
  const std::vector<std::string> coordinate_names = controlCoordinateNames(model);
  const std::vector<std::string> actuator_names = actuatorNames(model);
  result.coordinates.resize(n);
  result.actuators.resize(n);
  for (int i = 0; i < n; ++i) {
    result.coordinates[i].name = coordinate_names[i];
    result.actuators[i].name = actuator_names[i];
    result.actuators[i].limit = limits.torque[i];
  }
  std::vector<long> last_outside(n, -1);
  long last_outside_precision = -1;  // any controlled coordinate above the precision
  std::vector<long> saturated_intervals(n, 0);
  std::vector<SignCounter> signs(n);
  long any_saturated_intervals = 0;
  bool previous_saturated = false;
  double previous_V = 0.0, previous_error_sum = 0.0;
  Data bookkeeping(model);
  Vec3 P0 = Vec3::Zero(), L0 = Vec3::Zero();

  long k = 0;
  double t = 0.0;
  try {
    if (scenario.controller.shaping.enabled) {
      loop.measure(y);
      TrackingReference target, scratch;
      scenario.reference.evaluate(0.0, target, scratch);
      loop.shaped_ = ShapedCommand::build(model, loop.data_, scenario.controller.model_kind, loop.theta_,
                                          target.position, limits, scenario.controller.shaping);
      result.command_duration = loop.shaped_->duration();
      result.command_peak_torque_fraction = loop.shaped_->peakTorqueFraction();
    }
    for (k = 0; k <= steps; ++k) {
      t = static_cast<double>(k) * interval;
      loop.measure(y);
      if (k % update_every == 0) loop.updateModel(y);
      loop.command(t, loop.continuous_ ? 0.0 : interval);
      ++result.control_updates;

      // Bookkeeping at this instant.
      const VecX& e = loop.error_;
      bool saturated = false;
      double error_sum = 0.0;
      for (int i = 0; i < n; ++i) {
        const double magnitude = std::abs(e[i]);
        CoordinateSummary& c = result.coordinates[i];
        if (k == 0) c.initial_error = magnitude;
        c.peak_error = std::max(c.peak_error, magnitude);
        c.final_error = magnitude;
        if (magnitude > analysis.settling_band) last_outside[i] = k;
        const bool controlled = scenario.controller.attitude_control || i >= 3;
        if (controlled) {
          if (magnitude > analysis.precision) last_outside_precision = k;
          error_sum += magnitude;
        }
        ActuatorSummary& a = result.actuators[i];
        a.peak_commanded = std::max(a.peak_commanded, std::abs(loop.commanded_[i]));
        a.peak_applied = std::max(a.peak_applied, std::abs(loop.applied_[i]));
        const bool this_saturated = std::abs(loop.commanded_[i]) > limits.torque[i];
        if (k < steps && this_saturated) ++saturated_intervals[i];
        saturated = saturated || this_saturated;
        signs[i].add(loop.applied_[i], analysis.sign_change_deadband);
      }
      if (k < steps && saturated) ++any_saturated_intervals;
      if (k > 0) {
        result.error_integral += 0.5 * (error_sum + previous_error_sum) * interval;
        result.time_weighted_error_integral +=
            0.5 * (t * error_sum + (t - interval) * previous_error_sum) * interval;
        const double increase = loop.law_.V - previous_V;
        ++result.V_steps;
        if (increase > 0.0) {
          ++result.V_increasing_steps;
          if (!previous_saturated) ++result.V_increasing_unsaturated_steps;
          result.V_max_increase = std::max(result.V_max_increase, increase);
          if (previous_V > 0.0) result.V_max_relative_increase = std::max(result.V_max_relative_increase, increase / previous_V);
        }
      } else {
        result.V_initial = loop.law_.V;
      }
      previous_V = loop.law_.V;
      previous_error_sum = error_sum;
      previous_saturated = saturated;

      HistorySample sample;
      const bool record = options.record_history && (k % output_every == 0 || k == steps);
      if (full && options.conservation_checks) {
        const auto q = y.head(model.nq);
        const auto u = y.segment(model.nq, model.nv);
        const Momentum h_now = momentum(model, bookkeeping, q, u);
        const Vec3 J = y.tail<3>();
        if (k == 0) {
          P0 = h_now.linear;
          L0 = h_now.angular_about_com;
          result.linear_momentum_initial = P0;
          result.angular_momentum_initial = L0;
          result.linear_momentum_drift = 0.0;
          result.angular_momentum_drift = 0.0;
        }
        result.linear_momentum_drift = std::max(result.linear_momentum_drift, (h_now.linear - P0).norm());
        result.angular_momentum_drift =
            std::max(result.angular_momentum_drift, (h_now.angular_about_com - L0 - J).norm());
        result.angular_momentum_final = h_now.angular_about_com;
        if (record) {
          sample.linear_momentum = h_now.linear;
          sample.angular_momentum = h_now.angular_about_com;
          sample.angular_impulse = J;
          sample.base_position = q.head<3>();
          sample.kinetic_energy = kineticEnergy(model, bookkeeping, q, u);
        }
      } else if (record && !full) {
        sample.kinetic_energy = 0.5 * loop.theta_dot_.dot(loop.Mc_ * loop.theta_dot_);
      } else if (record) {
        sample.kinetic_energy = kNotANumber;  // full plant, bookkeeping off
        sample.base_position = y.head<3>();
      }
      if (record) {
        sample.time = t;
        sample.theta = loop.theta_;
        sample.theta_dot = loop.theta_dot_;
        sample.reference = loop.reference_position_;
        sample.error = e;
        sample.commanded = loop.commanded_;
        sample.applied = loop.applied_;
        sample.V = loop.law_.V;
        result.history.push_back(std::move(sample));
      }
      result.end_time = t;
      if (options.progress) options.progress(t);
      if (full && options.monitor &&
          options.monitor(t, y.head(model.nq), y.segment(model.nq, model.nv), loop.applied_, Vec3(y.tail<3>()))) {
        result.stopped_by_monitor = true;
        break;
      }
      if (k == steps) break;

      // Advance the plant to the next instant, the torque held. A state that
      // blows up inside a step reaches core as a NaN quaternion or an
      // indefinite mass matrix, which throw: that is divergence, a status.
      try {
        loop.previous_applied_ = loop.applied_;
        if (rk4) {
          for (long s = 0; s < substeps; ++s) runge_kutta.step(f, t + s * h, y, h, project);
          result.integrator_steps += substeps;
        } else {
          DormandPrince dormand_prince(adaptive);
          const AdaptiveResult r = dormand_prince.integrate(f, t, t + interval, y, project);
          result.integrator_steps += r.accepted_steps;
          result.rejected_steps += r.rejected_steps;
          if (r.status != AdaptiveResult::Status::Success) {
            result.status = SimulationResult::Status::IntegratorFailed;
            result.message = "Dormand-Prince failed at t = " + std::to_string(t) + " s (" +
                             (r.status == AdaptiveResult::Status::StepTooSmall ? "step too small" : "too many steps") + ")";
            break;
          }
          adaptive.initial_step = r.last_step;
        }
      } catch (const AttitudeSingularity&) {
        throw;
      } catch (const std::exception& error) {
        result.status = SimulationResult::Status::Diverged;
        result.message = "the state became non-finite during the step after t = " + std::to_string(t) + " s (" +
                         error.what() + ")";
        break;
      }
      if (!y.allFinite()) {
        result.status = SimulationResult::Status::Diverged;
        result.message = "the state became non-finite after t = " + std::to_string(t) + " s";
        break;
      }
    }
  } catch (const AttitudeSingularity& error) {
    result.status = SimulationResult::Status::AttitudeSingular;
    result.message = std::string(error.what()) + " (t = " + std::to_string(t) + " s)";
  }

  if (full) {
    result.final_q = y.head(model.nq);
    result.final_u = y.segment(model.nq, model.nv);
  }
  const long completed_intervals = std::max(1L, std::min(k, steps));
  result.max_final_error = 0.0;
  result.settling_time = 0.0;
  for (int i = 0; i < n; ++i) {
    CoordinateSummary& c = result.coordinates[i];
    (i < 3 ? result.max_final_attitude_error : result.max_final_joint_error) =
        std::max(i < 3 ? result.max_final_attitude_error : result.max_final_joint_error, c.final_error);
    const bool settled = result.status == SimulationResult::Status::Completed && last_outside[i] < steps;
    c.settling_time = settled ? static_cast<double>(last_outside[i] + 1) * interval : kNotANumber;
    // A free base's attitude is not a control objective: it is reported only.
    const bool controlled = scenario.controller.attitude_control || i >= 3;
    if (controlled) {
      result.max_final_error = std::max(result.max_final_error, c.final_error);
      result.settling_time = settled && !std::isnan(result.settling_time)
                                 ? std::max(result.settling_time, c.settling_time)
                                 : kNotANumber;
    }
    ActuatorSummary& a = result.actuators[i];
    a.saturated_fraction = static_cast<double>(saturated_intervals[i]) / static_cast<double>(completed_intervals);
    a.sign_changes = signs[i].banded;
    a.sign_changes_raw = signs[i].strict;
    result.sign_changes += a.sign_changes;
    if (a.peak_applied > a.limit) result.limits_respected = false;
  }
  result.precision_time = result.status == SimulationResult::Status::Completed && last_outside_precision < steps
                              ? static_cast<double>(last_outside_precision + 1) * interval
                              : kNotANumber;
  result.saturated_fraction = static_cast<double>(any_saturated_intervals) / static_cast<double>(completed_intervals);
  result.V_final = previous_V;
  result.converged = result.status == SimulationResult::Status::Completed && result.max_final_error < analysis.precision;
  result.rhs_evaluations = loop.evaluations_;
  result.model_updates = loop.model_updates_;
  result.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.real_time_factor = result.wall_time > 0.0 ? result.end_time / result.wall_time : kInfinity;
  return result;
}

}  // namespace srw
