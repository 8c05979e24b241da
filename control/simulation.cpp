#include "control/simulation.hpp"

#include <chrono>
#include <cmath>

#include "control/closed_loop_stepper.hpp"
#include "control/control_coordinates.hpp"
#include "control/run_monitor.hpp"
#include "core/kinematics.hpp"

namespace srw {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

bool isMultiple(double value, double unit) {
  const double ratio = value / unit;
  return std::abs(ratio - std::round(ratio)) <= 1e-9 * std::max(1.0, ratio);
}

}  // namespace

double controlInterval(const Scenario& scenario) {
  if (scenario.controller.period > 0.0) return scenario.controller.period;
  return scenario.simulation.integrator == IntegratorKind::RungeKutta4 ? scenario.simulation.step
                                                                        : scenario.simulation.output_interval;
}

const char* feedForwardName(FeedForward feedforward) {
  return feedforward == FeedForward::InverseDynamics ? "inverse_dynamics" : "control_model";
}

const char* statusName(RunStatus status) {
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
  ClosedLoopStepper loop(model, scenario);  // validates the scenario
  const auto wall_start = std::chrono::steady_clock::now();
  RunMonitor monitor(model, scenario, loop, options);
  const long steps = loop.steps();
  SimulationResult result;
  long k = 0;
  try {
    loop.start();
    result.command.duration = loop.commandDuration();
    result.command.peak_torque_fraction = loop.commandPeakTorqueFraction();
    for (k = 0; k <= steps; ++k) {
      loop.control(k);
      monitor.observe(k, loop);
      result.end_time = loop.time();
      if (options.progress) options.progress(loop.time());
      if (loop.fullPlant() && options.on_control_instant &&
          options.on_control_instant(loop.time(), loop.q(), loop.u(), loop.appliedTorque(), loop.angularImpulse())) {
        result.stopped_on_request = true;
        break;
      }
      if (k == steps) break;
      const AdvanceOutcome advanced = loop.advance();
      if (advanced.status != RunStatus::Completed) {
        result.status = advanced.status;
        result.message = advanced.message;
        break;
      }
    }
  } catch (const AttitudeSingularity& error) {
    result.status = RunStatus::AttitudeSingular;
    result.message = std::string(error.what()) + " (t = " + std::to_string(static_cast<double>(k) * loop.interval()) +
                     " s)";
  }
  if (loop.fullPlant()) result.final_state = RobotState{loop.q(), loop.u()};
  monitor.finish(result.status, k, result);
  result.cost.rhs_evaluations = loop.rhsEvaluations();
  result.cost.integrator_steps = loop.integratorSteps();
  result.cost.rejected_steps = loop.rejectedSteps();
  result.cost.control_updates = loop.controlUpdates();
  result.cost.model_updates = loop.modelUpdates();
  result.cost.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.cost.real_time_factor = result.cost.wall_time > 0.0 ? result.end_time / result.cost.wall_time : kInfinity;
  return result;
}

}  // namespace srw
