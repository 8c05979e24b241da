// Planning time of captures from the paper's stowed posture, split by stage
// (counters: seconds per plan, averaged over the iterations of a run).
// Every iteration plans with the next seed (1, 2, 3, ...), so the medians
// that bench/run.sh quotes over repetitions are medians over seeds. The
// `success` counter is the fraction of the iterations that planned.
//   BM_PlanCapture/<target>/<mode>: the shipped targets, free base; the
//   reference target also with the base held.
#include <benchmark/benchmark.h>

#include "core/robot_file.hpp"
#include "core/state_file.hpp"
#include "planning/capture_planner.hpp"

namespace {

using namespace srw;

const Model& robot() {
  static const Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  return model;
}

const char* const kTargets[] = {"capture_reference", "capture_rotated", "capture_edge"};

void BM_PlanCapture(benchmark::State& state) {
  const Model& model = robot();
  static const RobotState start = loadStateFile(model, SRW_DATA_DIR "/states/paper_initial.yaml");
  const CaptureTarget target =
      loadCaptureTarget(model, std::string(SRW_DATA_DIR "/targets/") + kTargets[state.range(0)] + ".yaml");
  CapturePlannerOptions options;
  options.base_mode = state.range(1) == 0 ? BaseMode::Free : BaseMode::Held;
  static unsigned int seed = 0;
  double goals = 0, sampling = 0, optimization = 0, verification = 0, iterations = 0, success = 0, drift = 0;
  for (auto _ : state) {
    options.seed = ++seed;
    const CapturePlan plan = planCapture(model, target, start, options);
    goals += plan.times.goals;
    sampling += plan.times.sampling;
    optimization += plan.times.optimization;
    verification += plan.times.verification;
    iterations += plan.optimizer.iterations;
    success += plan.status == PlanStatus::Success ? 1.0 : 0.0;
    drift += plan.trajectory ? plan.plan_figures.final_drift : 0.0;
  }
  const auto average = benchmark::Counter::kAvgIterations;
  state.counters["goals_s"] = benchmark::Counter(goals, average);
  state.counters["sampling_s"] = benchmark::Counter(sampling, average);
  state.counters["optimization_s"] = benchmark::Counter(optimization, average);
  state.counters["verification_s"] = benchmark::Counter(verification, average);
  state.counters["ipopt_iterations"] = benchmark::Counter(iterations, average);
  state.counters["success"] = benchmark::Counter(success, average);
  state.counters["final_drift_rad"] = benchmark::Counter(drift, average);
  state.SetLabel(std::string(kTargets[state.range(0)]) + (state.range(1) == 0 ? " free" : " held"));
}
BENCHMARK(BM_PlanCapture)
    ->ArgNames({"target", "held"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
