#pragma once
/// @file
/// The gain tuner: NLopt searches the law's gains (gain_parameters.hpp) for
/// the shortest settling time of the executor's closed loop
/// (tuning_objective.hpp), then verifies the result over the scenario's full
/// duration.
///
/// Search. `threads` independent chains run in parallel (std::thread), each
/// on its own copy of the problem (the Model is shared read-only; every
/// simulate() call has its own workspace). Chain c gets 1/threads of the
/// evaluation budget: a global stage (GN_DIRECT_L, GN_CRS2_LM or GN_ISRES on
/// the log-scale box, `global_fraction` of the chain's evaluations, seeded
/// with seed + c through nlopt::srand, whose state is thread-local in
/// NLopt) then a local stage (LN_BOBYQA, LN_SBPLX or LN_COBYLA) from the best
/// point the chain has seen. Chain 0 evaluates the scenario's own gains
/// first. GN_DIRECT_L is deterministic, so with it only chain 0 runs the
/// global stage; without a global stage of their own, the other chains start
/// their local stage from a seeded random spread of the scenario's gains (a
/// factor e^+-0.5 per parameter): a multi-start. The chains do not talk to each other, so a run repeats exactly
/// for a given seed and evaluation budget, whatever the threads' timing
/// (the wall-time budget, when it is what stops a run, is the one thing that
/// does not repeat).
///
/// Local stage: restarted from the chain's best point, with half the
/// initial step, while a run improves the best objective by more than 1 ms
/// and budget is left. With an automatic horizon, it shrinks after the
/// global stage to 1.25 x the chain's best feasible settling time + 1 s.
///
/// Selection. Among all evaluations of all chains, the feasible one
/// (settled, overshoot and chatter within their limits) with the smallest
/// true settling time, ties broken by the objective then by chain and order;
/// if none is feasible, the smallest objective.
///
/// Budgets. max_evaluations (split over the chains) and max_wall_time (the
/// search; checked before every evaluation): when either stops a local stage
/// before it converged (or stops a global stage when there is no local one),
/// the run ends cleanly with the best gains so far and is flagged
/// budget_limited.
///
/// Horizon of the evaluations: see tuning_settings.hpp (auto: from the
/// initial gains' full run). The tuned gains are then run once over the full
/// duration on every case: that run's figures (settling time, final
/// precision, limits) are what the report gives.
#include <functional>
#include <string>
#include <vector>

#include "control/simulation.hpp"
#include "control/tuning/gain_parameters.hpp"
#include "control/tuning/tuning_objective.hpp"
#include "control/tuning/tuning_settings.hpp"
#include "core/model.hpp"

namespace srw {

/// One evaluation, as the convergence plot shows it.
struct EvaluationRecord {
  int chain = 0;
  int index = 0;       ///< within the chain, from 1
  bool global = false; ///< global or local stage
  double objective = 0.0;
  double settling_time = kNotANumber;  ///< true, within the horizon
  bool feasible = false;
};

/// How one chain ended.
struct ChainSummary {
  int evaluations = 0;
  int global_evaluations = 0;
  std::string global_result;  ///< NLopt's result code name, or "skipped"
  std::string local_result;   ///< of the last local run
  int local_runs = 0;         ///< local runs (restarts from the best point while they improve it)
  double local_horizon = 0.0; ///< [s] simulated per evaluation in the local stage
  bool budget_limited = false;
  std::string first_failure;  ///< message of the first evaluation whose run failed ("" if none)
  double best_objective = 0.0;
  double best_settling_time = kNotANumber;
};

/// What the progress callback sees (called from the chains' threads, one at
/// a time, after every evaluation).
struct TuningProgress {
  int evaluations = 0;
  int max_evaluations = 0;
  double elapsed = 0.0;   ///< [s] of search
  double max_wall_time = 0.0;
  double best_settling_time = kNotANumber;  ///< best feasible so far
};

struct TuningOptions {
  std::function<void(const TuningProgress&)> progress;
  bool record_tuned_history = false;  ///< keep the tuned full run's history (for plots)
};

struct TuningResult {
  enum class Status {
    Tuned,       ///< the tuned gains settle and converge over the full duration on every case
    NotSettled,  ///< they do not (no gains file should be written)
  };
  Status status = Status::NotSettled;
  std::string message;

  std::vector<GainParameter> parameters;
  std::vector<double> initial_point, tuned_point;  ///< log gains
  TrackingGains initial_gains, tuned_gains;
  CommandShaping initial_shaping, tuned_shaping;  ///< the scenario's; the tuned run's (its fraction when tuned)

  double horizon = 0.0;  ///< [s] simulated per evaluation
  std::vector<TuningCase> cases;
  GainEvaluation initial_evaluation, tuned_evaluation;  ///< over the horizon (what the search saw)
  /// Full-duration runs, nominal case first... one per case, in case order.
  std::vector<SimulationResult> initial_runs, tuned_runs;
  double initial_settling_time = kNotANumber, tuned_settling_time = kNotANumber;  ///< worst over cases, full runs
  bool tuned_converged = false;      ///< every case below the precision at the end
  bool tuned_limits_respected = false;

  std::vector<EvaluationRecord> evaluations;  ///< chain by chain, in order
  std::vector<ChainSummary> chains;
  int total_evaluations = 0;
  bool budget_limited = false;
  double search_wall_time = 0.0;  ///< [s]
  double wall_time = 0.0;         ///< [s] everything (initial runs, search, verification)
  unsigned seed = 0;
};

const char* tuningStatusName(TuningResult::Status status);

/// Checks what the settings alone cannot: with `shaping: tuned`, that every
/// case of the scenario can be shaped (a set-point, a controlled attitude,
/// torque limits on every actuator, no rate limits: simulation.hpp). Throws
/// TuningSettingsError naming `parameters.shaping`, so that a search is not
/// spent on runs that all fail.
void checkTuningProblem(const Model& model, const Scenario& scenario, const TuningSettings& settings);

/// Tunes the gains of `scenario` (its gains are the start point). Misuse (an
/// invalid scenario or settings, checkTuningProblem) throws
/// std::invalid_argument; what happens in the search is the result's status.
TuningResult tuneGains(const Model& model, const Scenario& scenario, const TuningSettings& settings,
                       const TuningOptions& options = {});

/// What a tuning run will cost before it starts, in integration steps of
/// the executor (projectedCost, control/simulation.hpp). A run simulates
/// every case over the scenario's whole duration twice (the initial gains,
/// then the tuned gains' verification) and, in the search, every case over
/// the evaluation horizon once per evaluation. The horizon `auto` is known
/// only after the initial runs: it is counted as the whole duration (an
/// upper bound; the search usually runs 1.25 x the initial settling time +
/// 1 s). search.max_wall_time may stop the search earlier; nothing stops
/// the full runs.
struct ProjectedTuningCost {
  int cases = 0;                      ///< initial conditions per evaluation
  double evaluations = 0.0;           ///< search.max_evaluations
  double full_run_steps = 0.0;        ///< one case over the whole duration
  double evaluation_steps = 0.0;      ///< one case over the evaluation horizon (upper bound)
  double total_steps = 0.0;           ///< cases x (2 full runs + evaluations x evaluation_steps)
};
ProjectedTuningCost projectedTuningCost(const Scenario& scenario, const TuningSettings& settings);

/// The horizon `auto` gives (tuning_settings.hpp) for an initial settling
/// time (NaN: never) and the scenario duration.
double automaticHorizon(double initial_settling_time, double duration);

}  // namespace srw
