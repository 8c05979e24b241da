// The tuner on the paper scenario: it beats the default gains and the best
// single scalar K (a sweep computed here), keeps the final precision and the
// torque limits; a seed repeats a run exactly; a budget ends a run cleanly;
// the robust mode takes the worst case; the surrogate tracks the settling
// time. (The end-to-end run with Lambda and the command shaping free,
// through srtune, is in test_srtune.cpp.)
#include <gtest/gtest.h>

#include <cmath>

#include "control/scenario.hpp"
#include "control/simulation.hpp"
#include "control/tuning/gain_tuner.hpp"
#include "control/tuning/tuning_objective.hpp"
#include "tests/support/expect_documented.hpp"
#include "tests/support/wall_time.hpp"

namespace srw {
namespace {

const LoadedScenario& paper() {
  static const LoadedScenario loaded = loadScenarioFile(SRW_DATA_DIR "/scenarios/paper.yaml");
  return loaded;
}

std::string text(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  return buffer;
}

// A small, deterministic search (the evaluation budget binds, not the clock).
TuningSettings smallSearch(int evaluations) {
  TuningSettings s;
  s.K = GainFreedom::Grouped;
  s.Lambda = GainFreedom::Fixed;
  s.global_algorithm = "GN_CRS2_LM";
  s.local_algorithm = "LN_BOBYQA";
  s.max_evaluations = evaluations;
  s.max_wall_time = testing::wallTimeBudget(600.0);
  s.threads = 2;
  s.seed = 7;
  s.evaluation_duration = 12.0;  // the default gains settle by 10.3 s
  return s;
}

TEST(PaperLaw, TunedGainsSettleFasterThanTheDefaultsAndThanTheBestScalarK) {
  const Model& model = paper().model;
  const int n = 3 + model.nj;
  // The baseline: the paper's law (Lambda = I) with one scalar K for every
  // coordinate, swept; 20 s show every settling (K >= 0.75 settles by 15 s).
  double best_scalar = INFINITY, best_k = 0.0;
  for (double k : {0.75, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0}) {
    Scenario s = paper().scenario;
    s.controller.gains = uniformGains(n, k, 1.0);
    s.simulation.duration = 20.0;
    RunOptions options;
    options.record_history = false;
    const SimulationResult run = simulate(model, s, options);
    if (!std::isnan(run.tracking.settling_time) && run.tracking.settling_time < best_scalar) {
      best_scalar = run.tracking.settling_time;
      best_k = k;
    }
  }
  ASSERT_TRUE(std::isfinite(best_scalar));
  // control/tuning/README.md: 8.30 s at K = 5 (the K sweep's last row).
  EXPECT_EQ(best_k, documented::kBestScalarK);
  EXPECT_TRUE(documented::sameTime(best_scalar, documented::kBestScalarSettling_s));

  TuningSettings settings;  // K grouped (10 values), Lambda fixed at I: the paper's law
  settings.global_algorithm = "none";
  settings.local_algorithm = "LN_BOBYQA";
  settings.max_evaluations = 300;
  settings.max_wall_time = testing::wallTimeBudget(600.0);
  settings.threads = 2;
  settings.evaluation_duration = 12.0;
  const TuningResult result = tuneGains(model, paper().scenario, settings);
  ASSERT_EQ(result.status, TuningResult::Status::Tuned) << result.message;
  RecordProperty("tuned_settling_time_s", text(result.tuned_settling_time));
  EXPECT_TRUE(documented::sameTime(result.initial_settling_time, documented::kPaperSettling_s));
  // The automatic horizon the README quotes for the paper defaults.
  EXPECT_TRUE(documented::sameTime(automaticHorizon(result.initial_settling_time, 40.0),
                                   documented::kPaperTuningHorizon_s));
  EXPECT_LT(result.tuned_settling_time, result.initial_settling_time);
  EXPECT_LT(result.tuned_settling_time, best_scalar);
  // Over the full duration: the paper's precision, limits respected, the law
  // still the paper's (Lambda = I).
  ASSERT_EQ(result.tuned_runs.size(), 1u);
  const SimulationResult& run = result.tuned_runs.front();
  EXPECT_TRUE(run.tracking.converged);
  EXPECT_LT(run.tracking.max_final_error, 1e-9);
  EXPECT_TRUE(run.torques.limits_respected);
  for (const ActuatorSummary& a : run.torques.actuators) EXPECT_LE(a.peak_applied, a.limit);
  EXPECT_EQ((result.tuned_gains.Lambda - MatX::Identity(n, n)).cwiseAbs().maxCoeff(), 0.0);
  // The reported settling time is the executor's own for these gains.
  Scenario check = paper().scenario;
  check.controller.gains = result.tuned_gains;
  RunOptions options;
  options.record_history = false;
  EXPECT_EQ(simulate(model, check, options).tracking.settling_time, result.tuned_settling_time);
}

TEST(Tuner, TheSameSeedGivesTheSameGainsAndAnotherSeedAnotherSearch) {
  const TuningSettings settings = smallSearch(40);
  const TuningResult a = tuneGains(paper().model, paper().scenario, settings);
  const TuningResult b = tuneGains(paper().model, paper().scenario, settings);
  ASSERT_FALSE(a.tuned_point.empty());
  EXPECT_EQ(a.tuned_point, b.tuned_point);
  EXPECT_EQ((a.tuned_gains.K - b.tuned_gains.K).cwiseAbs().maxCoeff(), 0.0);
  ASSERT_EQ(a.evaluations.size(), b.evaluations.size());
  for (std::size_t i = 0; i < a.evaluations.size(); ++i) {
    EXPECT_EQ(a.evaluations[i].chain, b.evaluations[i].chain);
    EXPECT_EQ(a.evaluations[i].objective, b.evaluations[i].objective) << i;
  }
  TuningSettings other = settings;
  other.seed = 8;
  const TuningResult c = tuneGains(paper().model, paper().scenario, other);
  bool differs = c.evaluations.size() != a.evaluations.size();
  for (std::size_t i = 0; !differs && i < a.evaluations.size(); ++i)
    differs = a.evaluations[i].objective != c.evaluations[i].objective;
  EXPECT_TRUE(differs);
}

TEST(Tuner, AnEvaluationBudgetEndsTheRunCleanlyWithTheBestGainsSoFar) {
  const TuningSettings settings = smallSearch(30);
  const TuningResult result = tuneGains(paper().model, paper().scenario, settings);
  EXPECT_TRUE(result.budget_limited);
  EXPECT_LE(result.total_evaluations, 30);
  EXPECT_GE(result.total_evaluations, 2);
  ASSERT_FALSE(result.tuned_point.empty());
  // The best so far: no feasible evaluation settled sooner than the chosen one.
  ASSERT_TRUE(result.tuned_evaluation.feasible);
  for (const EvaluationRecord& e : result.evaluations)
    if (e.feasible) {
      EXPECT_GE(e.settling_time, result.tuned_evaluation.settling_time);
    }
  // ... and it is verified over the full duration like any result.
  EXPECT_EQ(result.tuned_runs.size(), 1u);
  EXPECT_EQ(result.status, TuningResult::Status::Tuned) << result.message;
  EXPECT_LE(result.tuned_settling_time, result.initial_settling_time);
}

TEST(Tuner, AWallTimeBudgetEndsTheRunCleanlyFlaggedBudgetLimited) {
  TuningSettings settings = smallSearch(100000);
  settings.max_wall_time = 0.3;
  const TuningResult result = tuneGains(paper().model, paper().scenario, settings);
  EXPECT_TRUE(result.budget_limited);
  EXPECT_LT(result.total_evaluations, 100000);
  EXPECT_GE(result.total_evaluations, 1);
  EXPECT_FALSE(result.tuned_point.empty());
  EXPECT_EQ(result.tuned_runs.size(), 1u);
}

TEST(Tuner, RobustModeMinimisesTheWorstCaseOverTheInitialConditions) {
  const Model& model = paper().model;
  TuningSettings settings = smallSearch(16);
  settings.dispersion.count = 1;
  settings.dispersion.attitude_deg = 1.0;
  settings.dispersion.joints_deg = 3.0;
  const TuningResult result = tuneGains(model, paper().scenario, settings);
  ASSERT_EQ(result.cases.size(), 2u);
  ASSERT_EQ(result.tuned_runs.size(), 2u);
  EXPECT_EQ(result.tuned_settling_time,
            std::max(result.tuned_runs[0].tracking.settling_time, result.tuned_runs[1].tracking.settling_time));
  // The evaluation of the tuned gains is the worse of the two cases, each
  // evaluated on its own here.
  const TuningProblem both = makeTuningProblem(model, paper().scenario, settings, 12.0);
  double worst_objective = 0.0, worst_settling = 0.0;
  for (const TuningCase& c : both.cases) {
    TuningProblem single = both;
    single.cases = {c};
    const GainEvaluation e = evaluateGains(model, single, result.tuned_gains);
    worst_objective = std::max(worst_objective, e.objective);
    worst_settling = std::max(worst_settling, e.settling_time);
  }
  const GainEvaluation combined = evaluateGains(model, both, result.tuned_gains);
  ASSERT_TRUE(combined.settled);
  EXPECT_EQ(combined.objective, worst_objective);
  EXPECT_EQ(combined.settling_time, worst_settling);
  EXPECT_EQ(result.tuned_evaluation.objective, combined.objective);
}

TEST(Objective, TheSurrogateTracksTheSettlingTimeAndFailuresStayFinite) {
  const Model& model = paper().model;
  const int n = 3 + model.nj;
  TuningSettings settings;
  const TuningProblem problem = makeTuningProblem(model, paper().scenario, settings, 14.0);
  EXPECT_EQ(problem.scenario.simulation.duration, 14.0);
  const GainEvaluation e = evaluateGains(model, problem, paper().scenario.controller.gains);
  ASSERT_TRUE(e.settled);
  // The executor's settling time for the same gains.
  Scenario s = paper().scenario;
  s.simulation.duration = 14.0;
  RunOptions options;
  options.record_history = false;
  EXPECT_EQ(e.settling_time, simulate(model, s, options).tracking.settling_time);
  // The soft maximum of smoothed times outside the band: near the true one,
  // above it by at most ln(24) / 10 s plus the band edge's width.
  EXPECT_GT(e.soft_settling_time, e.settling_time - 0.5);
  EXPECT_LT(e.soft_settling_time, e.settling_time + std::log(24.0) / 10.0 + 0.5);
  EXPECT_DOUBLE_EQ(e.objective, e.soft_settling_time);

  // Too slow for the horizon: not settled, a large finite objective.
  const TuningProblem short_problem = makeTuningProblem(model, paper().scenario, settings, 3.0);
  const GainEvaluation slow = evaluateGains(model, short_problem, uniformGains(n, 0.5, 0.5));
  EXPECT_FALSE(slow.settled);
  EXPECT_FALSE(slow.feasible);
  EXPECT_GT(slow.objective, 3.0);
  EXPECT_TRUE(std::isfinite(slow.objective));
  // Invalid gains: a failed evaluation, finite.
  const GainEvaluation invalid = evaluateGains(model, short_problem, uniformGains(n, -1.0));
  EXPECT_FALSE(invalid.completed);
  EXPECT_TRUE(std::isfinite(invalid.objective));
  EXPECT_GE(invalid.objective, 4.0 * 3.0);
}

TEST(Objective, ConstraintsAreMeasuredOnTheRun) {
  const Model& model = paper().model;
  const TuningProblem problem = makeTuningProblem(model, paper().scenario, TuningSettings{}, 14.0);
  const GainEvaluation e = evaluateGains(model, problem, paper().scenario.controller.gains);
  // Sign changes: the executor's per-actuator count.
  Scenario s = paper().scenario;
  s.simulation.duration = 14.0;
  const SimulationResult run = simulate(model, s);
  int worst = 0;
  for (const ActuatorSummary& a : run.torques.actuators) worst = std::max(worst, a.sign_changes);
  EXPECT_EQ(e.max_sign_changes, worst);
  // Overshoot from the run's history: the largest excursion past the target
  // relative to the largest initial joint error (attitude: no overshoot here).
  const VecX& e0 = run.history.front().error;
  double largest = 0.0, excursion = 0.0;
  for (int i = 3; i < e0.size(); ++i) largest = std::max(largest, std::abs(e0[i]));
  for (int i = 3; i < e0.size(); ++i)
    for (const HistorySample& sample : run.history)
      excursion = std::max(excursion, std::abs(e0[i]) > 1e-3 ? -std::copysign(1.0, e0[i]) * sample.error[i]
                                                               : std::abs(sample.error[i]));
  EXPECT_NEAR(e.overshoot, excursion / largest, 0.02 * excursion / largest);  // sampled every 20 ms vs 10 ms
  EXPECT_EQ(e.feasible, e.overshoot <= problem.overshoot_limit && e.max_sign_changes <= problem.chatter_limit);
}

}  // namespace
}  // namespace srw
