// The gain tuner's speed: one evaluation of the closed loop as the tuner
// runs it (the paper scenario, full nonlinear plant, the automatic horizon,
// history sampled for the surrogate), the per-axis bound, and whole tuning
// runs on the paper scenario with the shipped tuning files (the goal:
// under 60 s on this 2-core machine). Counters: `evaluations_per_s`,
// `evaluations`, `tuned_settling_s`, `per_axis_bound_s`, `ratio`
// (tuned / bound), `budget_limited`.
#include <benchmark/benchmark.h>

#include "control/scenario.hpp"
#include "control/tuning/gain_tuner.hpp"
#include "control/tuning/settling_bound.hpp"
#include "control/tuning/tuning_objective.hpp"
#include "control/tuning/tuning_settings.hpp"

namespace {

using namespace srw;

const LoadedScenario& paper() {
  static const LoadedScenario loaded = loadScenarioFile(SRW_DATA_DIR "/scenarios/paper.yaml");
  return loaded;
}

// One evaluation at the horizon `auto` gives for the default gains (13.84 s).
void BM_PaperEvaluation(benchmark::State& state) {
  const TuningSettings settings;
  const TuningProblem problem = makeTuningProblem(paper().model, paper().scenario, settings, 13.84);
  int evaluations = 0;
  for (auto _ : state) {
    const GainEvaluation e = evaluateGains(paper().model, problem, paper().scenario.controller.gains);
    benchmark::DoNotOptimize(e.objective);
    ++evaluations;
  }
  state.counters["evaluations_per_s"] = benchmark::Counter(evaluations, benchmark::Counter::kIsRate);
  state.counters["horizon_s"] = problem.scenario.simulation.duration;
}
BENCHMARK(BM_PaperEvaluation)->Unit(benchmark::kMillisecond)->Iterations(10);

void BM_PerAxisBound(benchmark::State& state) {
  for (auto _ : state) {
    const SettlingBound bound = perAxisSettlingBound(paper().model, paper().scenario);
    benchmark::DoNotOptimize(bound.time);
  }
}
BENCHMARK(BM_PerAxisBound)->Unit(benchmark::kMillisecond);

void tuningRun(benchmark::State& state, const char* tuning_file) {
  const TuningSettings settings = loadTuningFile(paper().model, std::string(SRW_DATA_DIR "/tuning/") + tuning_file);
  const SettlingBound bound = perAxisSettlingBound(paper().model, paper().scenario);
  TuningResult result;
  for (auto _ : state) result = tuneGains(paper().model, paper().scenario, settings);
  state.counters["evaluations"] = result.total_evaluations;
  state.counters["evaluations_per_s"] = result.total_evaluations / result.search_wall_time;
  state.counters["search_wall_s"] = result.search_wall_time;
  state.counters["run_wall_s"] = result.wall_time;
  state.counters["initial_settling_s"] = result.initial_settling_time;
  state.counters["tuned_settling_s"] = result.tuned_settling_time;
  state.counters["per_axis_bound_s"] = bound.time;
  state.counters["ratio"] = result.tuned_settling_time / bound.time;
  state.counters["budget_limited"] = result.budget_limited ? 1.0 : 0.0;
  state.counters["converged"] = result.tuned_converged ? 1.0 : 0.0;
}

// K and Lambda grouped and the command shaping's torque fraction (21
// parameters), CRS2 then BOBYQA, 1600 evaluations / 50 s: the shipped run.
void BM_TuningRunPaperShaped(benchmark::State& state) { tuningRun(state, "paper_shaped.yaml"); }
BENCHMARK(BM_TuningRunPaperShaped)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// K and Lambda grouped (20 parameters), CRS2 then BOBYQA, 1000 evaluations / 50 s.
void BM_TuningRunPaperLambda(benchmark::State& state) { tuningRun(state, "paper_lambda.yaml"); }
BENCHMARK(BM_TuningRunPaperLambda)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// The paper's law (Lambda = I), K grouped (10 parameters).
void BM_TuningRunPaperLaw(benchmark::State& state) { tuningRun(state, "paper_law.yaml"); }
BENCHMARK(BM_TuningRunPaperLaw)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
