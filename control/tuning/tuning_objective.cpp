#include "control/tuning/tuning_objective.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/kinematics.hpp"
#include "core/rotation.hpp"

namespace srw {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;
constexpr double kLogWidth = 0.5;    // w: width of the band edge in ln|e|
constexpr double kSoftMaxRate = 10.0;  // beta [1/s]
constexpr double kOvershootPenalty = 10.0;  // [s] per unit of relative excess
constexpr double kChatterPenalty = 0.5;     // [s] per excess sign change

double logistic(double z) { return z >= 0.0 ? 1.0 / (1.0 + std::exp(-z)) : std::exp(z) / (1.0 + std::exp(z)); }

// The figures of one run (one case).
GainEvaluation measureRun(const Model& model, const TuningProblem& problem, const SimulationResult& result) {
  const Scenario& scenario = problem.scenario;
  const double horizon = scenario.simulation.duration;
  const double band = scenario.analysis.settling_band;
  GainEvaluation e;
  if (result.status != SimulationResult::Status::Completed) {
    e.completed = false;
    e.message = std::string(statusName(result.status)) + ": " + result.message;
    e.objective = e.soft_settling_time = 4.0 * horizon;
    return e;
  }
  const int n = 3 + model.nj;
  const int first = scenario.controller.attitude_control ? 0 : 3;  // a free base's attitude is not an objective
  const std::vector<HistorySample>& history = result.history;

  // tau_i by the trapezoidal rule over the samples.
  std::vector<double> tau(n, 0.0);
  std::vector<double> previous(n, 0.0);
  for (std::size_t k = 0; k < history.size(); ++k) {
    const double dt = k == 0 ? 0.0 : history[k].time - history[k - 1].time;
    for (int i = first; i < n; ++i) {
      const double outside = logistic((std::log(std::abs(history[k].error[i]) + 1e-300) - std::log(band)) / kLogWidth);
      if (k > 0) tau[i] += 0.5 * (outside + previous[i]) * dt;
      previous[i] = outside;
    }
  }
  const double tau_max = *std::max_element(tau.begin() + first, tau.end());
  double sum = 0.0;
  for (int i = first; i < n; ++i) sum += std::exp(kSoftMaxRate * (tau[i] - tau_max));
  e.soft_settling_time = tau_max + std::log(sum) / kSoftMaxRate;

  // Overshoot: the excursion past the target (the side opposite the initial
  // error; either side for a coordinate that starts on target), relative to
  // the largest initial error of its kind (attitude angles, joints).
  if (!history.empty()) {
    const VecX& e0 = history.front().error;
    double largest[2] = {0.0, 0.0};
    for (int i = first; i < n; ++i) largest[i < 3 ? 0 : 1] = std::max(largest[i < 3 ? 0 : 1], std::abs(e0[i]));
    for (int i = first; i < n; ++i) {
      const double scale = largest[i < 3 ? 0 : 1];
      if (!(scale > band)) continue;
      double worst = 0.0;
      if (std::abs(e0[i]) > band) {
        const double direction = e0[i] > 0.0 ? 1.0 : -1.0;
        for (const HistorySample& sample : history) worst = std::max(worst, -direction * sample.error[i]);
      } else {
        for (const HistorySample& sample : history) worst = std::max(worst, std::abs(sample.error[i]));
      }
      e.overshoot = std::max(e.overshoot, worst / scale);
    }
  }
  for (const ActuatorSummary& a : result.torques.actuators)
    e.max_sign_changes = std::max(e.max_sign_changes, a.sign_changes);
  e.max_final_error = result.tracking.max_final_error;
  e.saturated_fraction = result.torques.saturated_fraction;
  e.settling_time = result.tracking.settling_time;
  e.settled = !std::isnan(result.tracking.settling_time);

  const double overshoot_scale = std::max(problem.overshoot_limit, 0.05);
  const double chatter_scale = std::max(problem.chatter_limit, 1);
  e.overshoot_violation = (e.overshoot - problem.overshoot_limit) / overshoot_scale;
  e.chatter_violation = static_cast<double>(e.max_sign_changes - problem.chatter_limit) / chatter_scale;
  e.feasible = e.settled && e.overshoot_violation <= 0.0 && e.chatter_violation <= 0.0;

  e.objective = e.soft_settling_time;
  if (!e.settled) e.objective += horizon + std::log(std::max(1.0, result.tracking.max_final_error / band));
  e.penalty = kOvershootPenalty * std::max(0.0, e.overshoot - problem.overshoot_limit) / overshoot_scale +
              kChatterPenalty * std::max(0, e.max_sign_changes - problem.chatter_limit);
  return e;
}

}  // namespace

std::vector<TuningCase> tuningCases(const Model& model, const Scenario& scenario, const TuningSettings& settings) {
  std::vector<TuningCase> cases;
  if (settings.include_nominal) cases.push_back({"nominal", scenario.initial_state});
  for (std::size_t i = 0; i < settings.initial_states.size(); ++i)
    cases.push_back({"initial_states[" + std::to_string(i) + "]", settings.initial_states[i]});
  std::mt19937 rng(settings.dispersion.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int c = 0; c < settings.dispersion.count; ++c) {
    RobotState state = scenario.initial_state;
    Vec3 rpy = rollPitchYawFromRotation(baseRotation(state.q));
    for (int i = 0; i < 3; ++i) rpy[i] += settings.dispersion.attitude_deg * kDegree * unit(rng);
    state.q.segment<4>(3) = quaternionFromRotation(rotationFromRollPitchYaw(rpy));
    for (int j = 0; j < model.nj; ++j) state.q[7 + j] += settings.dispersion.joints_deg * kDegree * unit(rng);
    cases.push_back({"dispersion[" + std::to_string(c) + "]", state});
  }
  for (const TuningCase& c : cases) {
    Scenario check = scenario;
    check.initial_state = c.initial_state;
    validateScenario(model, check);
  }
  return cases;
}

TuningProblem makeTuningProblem(const Model& model, const Scenario& scenario, const TuningSettings& settings,
                                double horizon) {
  TuningProblem problem;
  problem.scenario = scenario;
  Scenario& s = problem.scenario;
  if (settings.settling_band) s.analysis.settling_band = *settings.settling_band;
  if (settings.precision) s.analysis.precision = *settings.precision;
  const double interval = controlInterval(s);
  const double periods = std::ceil(horizon / interval - 1e-9);
  s.simulation.duration = std::min(scenario.simulation.duration, std::max(1.0, periods) * interval);
  s.simulation.output_interval = std::max(problem.sample_interval, interval);
  problem.cases = tuningCases(model, s, settings);
  problem.overshoot_limit = settings.overshoot_limit;
  problem.chatter_limit = settings.chatter_limit;
  validateScenario(model, s);
  return problem;
}

GainEvaluation evaluateGains(const Model& model, const TuningProblem& problem, const TrackingGains& gains) {
  return evaluateGains(model, problem, gains, problem.scenario.controller.shaping);
}

GainEvaluation evaluateGains(const Model& model, const TuningProblem& problem, const TrackingGains& gains,
                             const CommandShaping& shaping) {
  const double horizon = problem.scenario.simulation.duration;
  try {
    validateGains(gains, 3 + model.nj);
  } catch (const std::invalid_argument& error) {
    GainEvaluation invalid;
    invalid.completed = false;
    invalid.message = std::string("invalid gains: ") + error.what();
    invalid.objective = invalid.soft_settling_time = 4.0 * horizon;
    return invalid;
  }
  Scenario scenario = problem.scenario;
  scenario.controller.gains = gains;
  scenario.controller.shaping = shaping;
  RunOptions options;
  options.record_history = true;  // sampled every sample_interval, for the surrogate and the overshoot
  options.conservation_checks = false;
  GainEvaluation worst;
  for (std::size_t c = 0; c < problem.cases.size(); ++c) {
    scenario.initial_state = problem.cases[c].initial_state;
    GainEvaluation e;
    try {
      e = measureRun(model, problem, simulate(model, scenario, options));
    } catch (const std::exception& error) {  // a failure of this run, not of the search
      e.completed = false;
      e.message = std::string("run failed: ") + error.what();
      e.objective = e.soft_settling_time = 4.0 * horizon;
    }
    if (c == 0) {
      worst = e;
      continue;
    }
    if (penalizedObjective(e) > penalizedObjective(worst)) worst.worst_case = static_cast<int>(c);
    worst.objective = std::max(worst.objective, e.objective);
    worst.penalty = std::max(worst.penalty, e.penalty);
    worst.soft_settling_time = std::max(worst.soft_settling_time, e.soft_settling_time);
    worst.settling_time = (worst.settled && e.settled) ? std::max(worst.settling_time, e.settling_time) : kNotANumber;
    worst.overshoot = std::max(worst.overshoot, e.overshoot);
    worst.max_sign_changes = std::max(worst.max_sign_changes, e.max_sign_changes);
    worst.max_final_error = std::max(worst.max_final_error, e.max_final_error);
    worst.saturated_fraction = std::max(worst.saturated_fraction, e.saturated_fraction);
    worst.overshoot_violation = std::max(worst.overshoot_violation, e.overshoot_violation);
    worst.chatter_violation = std::max(worst.chatter_violation, e.chatter_violation);
    worst.completed = worst.completed && e.completed;
    worst.settled = worst.settled && e.settled;
    worst.feasible = worst.feasible && e.feasible;
    if (worst.message.empty()) worst.message = e.message;
  }
  return worst;
}

}  // namespace srw
