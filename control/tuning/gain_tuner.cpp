#include "control/tuning/gain_tuner.hpp"

#include "core/parallel.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <random>
#include <thread>

namespace srw {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

nlopt::algorithm algorithmFromName(const std::string& name) {
  if (name == "GN_DIRECT_L") return nlopt::GN_DIRECT_L;
  if (name == "GN_CRS2_LM") return nlopt::GN_CRS2_LM;
  if (name == "GN_ISRES") return nlopt::GN_ISRES;
  if (name == "LN_BOBYQA") return nlopt::LN_BOBYQA;
  if (name == "LN_SBPLX") return nlopt::LN_SBPLX;
  if (name == "LN_COBYLA") return nlopt::LN_COBYLA;
  throw std::invalid_argument("unknown NLopt algorithm '" + name + "'");
}

bool takesConstraints(const std::string& name) { return name == "LN_COBYLA" || name == "GN_ISRES"; }

const char* resultName(nlopt::result result) {
  switch (result) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval_reached";
    case nlopt::FTOL_REACHED: return "ftol_reached";
    case nlopt::XTOL_REACHED: return "xtol_reached";
    case nlopt::MAXEVAL_REACHED: return "maxeval_reached";
    case nlopt::MAXTIME_REACHED: return "maxtime_reached";
    case nlopt::FAILURE: return "failure";
    case nlopt::INVALID_ARGS: return "invalid_args";
    case nlopt::OUT_OF_MEMORY: return "out_of_memory";
    case nlopt::ROUNDOFF_LIMITED: return "roundoff_limited";
    case nlopt::FORCED_STOP: return "forced_stop";
    default: return "unknown";
  }
}

// The search state every chain shares: the clock, the progress counters.
struct SharedSearch {
  Clock::time_point start;
  double max_wall_time = 0.0;
  int max_evaluations = 0;
  std::mutex mutex;
  int evaluations = 0;
  double best_settling_time = kNotANumber;
  const std::function<void(const TuningProgress&)>* progress = nullptr;

  bool outOfTime() const { return secondsSince(start) > max_wall_time; }
  void report(const GainEvaluation& e) {
    std::lock_guard<std::mutex> lock(mutex);
    ++evaluations;
    if (e.feasible && !(e.settling_time >= best_settling_time)) best_settling_time = e.settling_time;
    if (progress && *progress)
      (*progress)(TuningProgress{evaluations, max_evaluations, secondsSince(start), max_wall_time, best_settling_time});
  }
};

// Why a chain stopped evaluating (thrown through NLopt as forced_stop).
enum class StopReason { None, Evaluations, WallTime };

struct ChainEvaluation {
  EvaluationRecord record;
  std::vector<double> point;
  GainEvaluation evaluation;
};

// The selection rule of the header: feasible first, then true settling
// time, then the penalised objective (order breaks the remaining ties).
bool better(const ChainEvaluation& a, const ChainEvaluation& b) {
  if (a.evaluation.feasible != b.evaluation.feasible) return a.evaluation.feasible;
  if (a.evaluation.feasible && a.evaluation.settling_time != b.evaluation.settling_time)
    return a.evaluation.settling_time < b.evaluation.settling_time;
  return penalizedObjective(a.evaluation) < penalizedObjective(b.evaluation);
}

class Chain {
 public:
  Chain(const Model& model, const TuningProblem& problem, const GainParameterization& parameters,
        const TuningSettings& settings, SharedSearch& shared, int index, int budget)
      : model_(model), problem_(problem), parameters_(parameters), settings_(settings), shared_(shared),
        index_(index), budget_(budget), automatic_horizon_(!settings.evaluation_duration) {
    summary_.local_horizon = problem.scenario.simulation.duration;
  }

  void run(const std::vector<double>& start) {
    nlopt::srand(settings_.seed + static_cast<unsigned>(index_));
    global_stage_ = false;
    try {
      evaluate(start);
    } catch (const nlopt::forced_stop&) {
      summary_.global_result = summary_.local_result = "skipped";
      summary_.budget_limited = true;
      finish();
      return;
    }
    const bool has_global = settings_.global_algorithm != "none";
    const bool has_local = settings_.local_algorithm != "none";
    // DIRECT-L is deterministic: a second chain would repeat it exactly.
    const bool run_global = has_global && (index_ == 0 || settings_.global_algorithm != "GN_DIRECT_L");
    const int global_budget = !run_global  ? 0
                              : has_local ? std::max(1, static_cast<int>(settings_.global_fraction * budget_))
                                          : budget_;
    summary_.global_result = "skipped";
    summary_.local_result = "skipped";
    if (run_global && global_budget > 1 && stop_ == StopReason::None) {
      global_stage_ = true;
      summary_.global_result = optimize(settings_.global_algorithm, bestPoint(), std::min(global_budget, budget_ - used()));
      global_stage_ = false;
      summary_.global_evaluations = used() - 1;
      if (!has_local) summary_.budget_limited = stop_ != StopReason::None;
    }
    if (has_local && run_global && automatic_horizon_) shortenHorizon();
    // Local stage, restarted from the best point with a fresh trust region
    // as long as a restart still improves it by more than 1 ms and budget is left.
    double step = 0.3;
    while (has_local && stop_ == StopReason::None && used() < budget_) {
      if (budget_ - used() < minimumLocalEvaluations()) {  // cannot even build its first model
        summary_.budget_limited = true;
        break;
      }
      const double before = penalizedObjective(bestEvaluation().evaluation);
      const std::string result = optimize(settings_.local_algorithm, bestPoint(), budget_ - used(), step);
      ++summary_.local_runs;
      summary_.local_result = result;
      if (stop_ != StopReason::None || result == "maxeval_reached" || result == "maxtime_reached") {
        summary_.budget_limited = true;
        break;
      }
      if (!(penalizedObjective(bestEvaluation().evaluation) < before - 1e-3)) break;
      step = std::max(0.05, 0.5 * step);
    }
    if (has_local && summary_.local_runs == 0) summary_.budget_limited = true;
    finish();
  }

  const std::vector<ChainEvaluation>& evaluations() const { return evaluations_; }
  const ChainSummary& summary() const { return summary_; }

 private:
  int used() const { return static_cast<int>(evaluations_.size()); }

  // What a local algorithm needs before its first step: BOBYQA a quadratic
  // model through 2n + 1 points, COBYLA a simplex of n + 1, Sbplx a few.
  int minimumLocalEvaluations() const {
    const int n = parameters_.size();
    if (settings_.local_algorithm == "LN_BOBYQA") return 2 * n + 2;
    if (settings_.local_algorithm == "LN_COBYLA") return n + 2;
    return 2;
  }

  // The chain's point of least penalised objective (where a local stage starts).
  const ChainEvaluation& bestEvaluation() const {
    std::size_t best = 0;
    for (std::size_t i = 1; i < evaluations_.size(); ++i)
      if (penalizedObjective(evaluations_[i].evaluation) < penalizedObjective(evaluations_[best].evaluation)) best = i;
    return evaluations_[best];
  }
  const std::vector<double>& bestPoint() const { return bestEvaluation().point; }

  // After the global stage, an automatic horizon shrinks to 1.25 x the best
  // feasible settling time so far + 1 s (the local stage then costs less per
  // evaluation; the settling times it sees are unchanged, see the header).
  void shortenHorizon() {
    double best = kNotANumber;
    for (const ChainEvaluation& e : evaluations_)
      if (e.evaluation.feasible && !(e.evaluation.settling_time >= best)) best = e.evaluation.settling_time;
    if (std::isnan(best)) return;
    const double horizon = problem_.scenario.simulation.duration;
    const double shorter = automaticHorizon(best, horizon);
    if (shorter < horizon - 1e-9) {
      const double interval = controlInterval();  // the duration stays a whole number of control periods
      problem_.scenario.simulation.duration = std::max(1.0, std::ceil(shorter / interval - 1e-9)) * interval;
    }
    summary_.local_horizon = problem_.scenario.simulation.duration;
  }

  double controlInterval() const {
    const Scenario& s = problem_.scenario;
    if (s.controller.period > 0.0) return s.controller.period;
    return s.simulation.integrator == IntegratorKind::RungeKutta4 ? s.simulation.step : s.simulation.output_interval;
  }

  const GainEvaluation& evaluate(const std::vector<double>& x) {
    // The constraint callbacks ask about the point the objective just saw.
    if (!evaluations_.empty() && evaluations_.back().point == x) return evaluations_.back().evaluation;
    if (used() >= budget_) {
      stop_ = StopReason::Evaluations;
      throw nlopt::forced_stop();
    }
    if (shared_.outOfTime()) {
      stop_ = StopReason::WallTime;
      throw nlopt::forced_stop();
    }
    ChainEvaluation entry;
    entry.point = x;
    entry.evaluation = evaluateGains(model_, problem_, parameters_.gains(x), parameters_.shaping(x));
    if (!std::isfinite(penalizedObjective(entry.evaluation))) {  // the optimisers' models cannot take it
      entry.evaluation.objective = 4.0 * problem_.scenario.simulation.duration;
      entry.evaluation.penalty = 0.0;
      entry.evaluation.completed = entry.evaluation.settled = entry.evaluation.feasible = false;
      entry.evaluation.message = "non-finite objective";
    }
    if (!entry.evaluation.completed && summary_.first_failure.empty()) summary_.first_failure = entry.evaluation.message;
    entry.record.chain = index_;
    entry.record.index = used() + 1;
    entry.record.global = global_stage_;
    entry.record.objective = penalizedObjective(entry.evaluation);
    entry.record.settling_time = entry.evaluation.settling_time;
    entry.record.feasible = entry.evaluation.feasible;
    evaluations_.push_back(std::move(entry));
    shared_.report(evaluations_.back().evaluation);
    return evaluations_.back().evaluation;
  }

  std::string optimize(const std::string& algorithm_name, std::vector<double> x, int max_evaluations,
                       double initial_step = 0.3) {
    const int n = parameters_.size();
    nlopt::opt opt(algorithmFromName(algorithm_name), static_cast<unsigned>(n));
    const std::vector<double> lower = parameters_.lowerBounds(), upper = parameters_.upperBounds();
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_maxeval(max_evaluations);
    const bool constrained = takesConstraints(algorithm_name);
    using Callback = double (*)(const std::vector<double>&, std::vector<double>&, void*);
    const Callback constrained_objective = [](const std::vector<double>& x, std::vector<double>&, void* self) {
      return static_cast<Chain*>(self)->evaluate(x).objective;
    };
    const Callback penalized_objective = [](const std::vector<double>& x, std::vector<double>&, void* self) {
      return penalizedObjective(static_cast<Chain*>(self)->evaluate(x));
    };
    const Callback objective = constrained ? constrained_objective : penalized_objective;
    opt.set_min_objective(objective, this);
    if (constrained) {
      opt.add_inequality_constraint(
          [](const std::vector<double>& x, std::vector<double>&, void* self) {
            return static_cast<Chain*>(self)->evaluate(x).overshoot_violation;
          },
          this, 1e-6);
      opt.add_inequality_constraint(
          [](const std::vector<double>& x, std::vector<double>&, void* self) {
            return static_cast<Chain*>(self)->evaluate(x).chatter_violation;
          },
          this, 1e-6);
    }
    std::vector<double> step(n);
    for (int i = 0; i < n; ++i) step[i] = std::min(initial_step, 0.25 * (upper[i] - lower[i]));
    if (algorithm_name.rfind("LN_", 0) == 0) {
      opt.set_initial_step(step);
      opt.set_ftol_abs(1e-5);  // [s] of the smooth surrogate
      opt.set_xtol_abs(1e-3);  // in ln(gain): 0.1 %
    }
    if (algorithm_name == "GN_CRS2_LM")
      opt.set_population(static_cast<unsigned>(std::clamp(max_evaluations / 3, n + 2, 10 * (n + 1))));
    if (algorithm_name == "GN_ISRES")
      opt.set_population(static_cast<unsigned>(std::clamp(max_evaluations / 5, n + 2, 20 * (n + 1))));
    for (int i = 0; i < n; ++i) x[i] = std::clamp(x[i], lower[i], upper[i]);
    double value = 0.0;
    try {
      return resultName(opt.optimize(x, value));
    } catch (const nlopt::forced_stop&) {
      return "forced_stop";
    } catch (const nlopt::roundoff_limited&) {
      return "roundoff_limited";
    } catch (const std::exception& error) {
      return std::string("failure: ") + error.what();
    }
  }

  void finish() {
    summary_.evaluations = used();
    if (evaluations_.empty()) return;
    const ChainEvaluation* best = &evaluations_.front();
    for (const ChainEvaluation& e : evaluations_)
      if (better(e, *best)) best = &e;
    summary_.best_objective = penalizedObjective(best->evaluation);
    summary_.best_settling_time = best->evaluation.settling_time;
  }

  const Model& model_;
  TuningProblem problem_;  // its own copy: the horizon may shrink
  const GainParameterization& parameters_;
  const TuningSettings& settings_;
  SharedSearch& shared_;
  const int index_, budget_;
  const bool automatic_horizon_;
  bool global_stage_ = false;
  StopReason stop_ = StopReason::None;
  std::vector<ChainEvaluation> evaluations_;
  ChainSummary summary_;
};

// Full-duration runs of given gains on every case.
std::vector<SimulationResult> fullRuns(const Model& model, const Scenario& scenario, const std::vector<TuningCase>& cases,
                                       const TrackingGains& gains, const CommandShaping& shaping, int threads,
                                       bool history_of_first) {
  std::vector<SimulationResult> results(cases.size());
  parallelFor(static_cast<int>(cases.size()), threads, [&](int c) {
    Scenario s = scenario;
    s.initial_state = cases[c].initial_state;
    s.controller.gains = gains;
    s.controller.shaping = shaping;
    RunOptions options;
    options.record_history = history_of_first && c == 0;
    results[c] = simulate(model, s, options);
  });
  return results;
}

double worstSettling(const std::vector<SimulationResult>& runs) {
  double worst = 0.0;
  for (const SimulationResult& r : runs) {
    if (std::isnan(r.tracking.settling_time)) return kNotANumber;
    worst = std::max(worst, r.tracking.settling_time);
  }
  return worst;
}

}  // namespace

const char* tuningStatusName(TuningResult::Status status) {
  switch (status) {
    case TuningResult::Status::Tuned: return "tuned";
    case TuningResult::Status::NotSettled: return "not_settled";
  }
  return "unknown";
}

ProjectedTuningCost projectedTuningCost(const Scenario& scenario, const TuningSettings& settings) {
  ProjectedTuningCost cost;
  cost.cases = (settings.include_nominal ? 1 : 0) + static_cast<int>(settings.initial_states.size()) +
               std::max(0, settings.dispersion.count);
  cost.evaluations = std::max(0, settings.max_evaluations);
  cost.full_run_steps = projectedCost(scenario).integrator_steps;
  const double horizon = settings.evaluation_duration
                             ? std::min(*settings.evaluation_duration, scenario.simulation.duration)
                             : scenario.simulation.duration;
  cost.evaluation_steps = scenario.simulation.duration > 0.0 ? cost.full_run_steps * horizon / scenario.simulation.duration
                                                             : 0.0;
  cost.total_steps = cost.cases * (2.0 * cost.full_run_steps + cost.evaluations * cost.evaluation_steps);
  return cost;
}

double automaticHorizon(double initial_settling_time, double duration) {
  if (std::isnan(initial_settling_time)) return duration;
  return std::min(duration, 1.25 * initial_settling_time + 1.0);
}

void checkTuningProblem(const Model& model, const Scenario& scenario, const TuningSettings& settings) {
  if (!settings.tune_shaping) return;
  const GainParameterization parameters(model, settings, scenario.controller.gains, scenario.controller.shaping);
  Scenario shaped = scenario;
  shaped.controller.shaping = parameters.shaping(parameters.initialPoint());
  for (const TuningCase& c : tuningCases(model, scenario, settings)) {
    shaped.initial_state = c.initial_state;
    try {
      validateScenario(model, shaped);
    } catch (const ScenarioError& error) {
      throw TuningSettingsError("parameters.shaping",
                                "the scenario cannot be shaped (" + c.name + ": " + error.what() + ")");
    }
  }
}

TuningResult tuneGains(const Model& model, const Scenario& input, const TuningSettings& settings,
                       const TuningOptions& options) {
  const Clock::time_point start = Clock::now();
  validateScenario(model, input);
  validateTuningSettings(model, settings);
  checkTuningProblem(model, input, settings);
  Scenario scenario = input;  // the full-duration scenario, with the tuning's band and precision
  if (settings.settling_band) scenario.analysis.settling_band = *settings.settling_band;
  if (settings.precision) scenario.analysis.precision = *settings.precision;

  TuningResult result;
  result.seed = settings.seed;
  result.cases = tuningCases(model, scenario, settings);
  const GainParameterization parameters(model, settings, scenario.controller.gains, scenario.controller.shaping);
  result.parameters = parameters.parameters();
  result.initial_point = parameters.initialPoint();
  result.initial_gains = scenario.controller.gains;
  result.initial_shaping = scenario.controller.shaping;

  result.initial_runs = fullRuns(model, scenario, result.cases, result.initial_gains, result.initial_shaping,
                                 settings.threads, false);
  result.initial_settling_time = worstSettling(result.initial_runs);
  result.horizon = settings.evaluation_duration ? std::min(*settings.evaluation_duration, scenario.simulation.duration)
                                                : automaticHorizon(result.initial_settling_time, scenario.simulation.duration);
  const TuningProblem problem = makeTuningProblem(model, scenario, settings, result.horizon);
  result.horizon = problem.scenario.simulation.duration;
  result.initial_evaluation = evaluateGains(model, problem, result.initial_gains);

  // The search.
  SharedSearch shared;
  shared.start = Clock::now();
  shared.max_wall_time = settings.max_wall_time;
  shared.max_evaluations = settings.max_evaluations;
  shared.progress = &options.progress;
  const int threads = settings.threads;
  std::vector<std::unique_ptr<Chain>> chains;
  for (int c = 0; c < threads; ++c) {
    const int budget = settings.max_evaluations / threads + (c < settings.max_evaluations % threads ? 1 : 0);
    chains.push_back(std::make_unique<Chain>(model, problem, parameters, settings, shared, c, budget));
  }
  // Chain 0 starts from the scenario's gains. A chain without a global stage
  // of its own (none, or DIRECT-L on chains > 0) would repeat chain 0's local
  // search exactly: it starts instead from a seeded random spread of the
  // scenario's gains (a factor e^+-0.5 per parameter), a multi-start.
  const std::vector<double> start_point = parameters.pointOf(scenario.controller.gains);
  const bool stochastic_global = settings.global_algorithm == "GN_CRS2_LM" || settings.global_algorithm == "GN_ISRES";
  std::vector<std::vector<double>> starts(threads, start_point);
  {
    std::mt19937 rng(settings.seed);
    std::uniform_real_distribution<double> spread(-0.5, 0.5);
    const std::vector<double> lower = parameters.lowerBounds(), upper = parameters.upperBounds();
    for (int c = 1; c < threads; ++c)
      if (!stochastic_global)
        for (std::size_t i = 0; i < start_point.size(); ++i)
          starts[c][i] = std::clamp(start_point[i] + spread(rng), lower[i], upper[i]);
  }
  std::vector<std::thread> pool;
  for (int c = 1; c < threads; ++c) pool.emplace_back([&, c] { chains[c]->run(starts[c]); });
  chains[0]->run(starts[0]);
  for (std::thread& thread : pool) thread.join();
  result.search_wall_time = secondsSince(shared.start);

  const ChainEvaluation* best = nullptr;
  for (const auto& chain : chains) {
    result.chains.push_back(chain->summary());
    result.budget_limited = result.budget_limited || chain->summary().budget_limited;
    for (const ChainEvaluation& e : chain->evaluations()) {
      result.evaluations.push_back(e.record);
      if (!best || better(e, *best)) best = &e;
    }
  }
  result.total_evaluations = static_cast<int>(result.evaluations.size());
  if (!best) {
    result.message = "no evaluation completed within the budget";
    result.wall_time = secondsSince(start);
    return result;
  }
  result.tuned_point = best->point;
  result.tuned_gains = parameters.gains(best->point);
  result.tuned_shaping = parameters.shaping(best->point);
  result.tuned_evaluation = best->evaluation;

  // Verification over the full duration.
  result.tuned_runs = fullRuns(model, scenario, result.cases, result.tuned_gains, result.tuned_shaping,
                               settings.threads, options.record_tuned_history);
  result.tuned_settling_time = worstSettling(result.tuned_runs);
  result.tuned_converged = true;
  result.tuned_limits_respected = true;
  for (const SimulationResult& r : result.tuned_runs) {
    result.tuned_converged = result.tuned_converged && r.tracking.converged;
    result.tuned_limits_respected = result.tuned_limits_respected && r.torques.limits_respected;
  }
  if (std::isnan(result.tuned_settling_time)) {
    result.message = "the best gains found do not settle within the scenario's duration";
  } else if (!result.tuned_converged) {
    result.message = "the best gains found settle but do not reach the precision by the end of the scenario";
  } else {
    result.status = TuningResult::Status::Tuned;
  }
  result.wall_time = secondsSince(start);
  return result;
}

}  // namespace srw
