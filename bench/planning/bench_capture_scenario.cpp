// The shipped capture scenario, data/scenarios/capture_detumble.yaml: its
// detumble phase (60 s at the 5 ms control period, the closed-chain plant)
// from the capture state srexec starts it from (the target's closed-form
// drift, the arms waiting at the handles: planning/capture_start.hpp).
// The time is that of captureAndDetumble alone (no files, no plots); the
// counter real_time_factor is simulated time over wall time, the issue's
// figure. Here (bench/planning) because placing the arms needs the
// planner's inverse kinematics. Run with --benchmark_repetitions=5 and
// quote the median.
#include <benchmark/benchmark.h>

#include <chrono>

#include "control/capture_detumble.hpp"
#include "control/capture_scenario.hpp"
#include "planning/capture_start.hpp"

namespace {

void BM_CaptureDetumbleScenario(benchmark::State& state) {
  const srw::LoadedCaptureScenario loaded =
      srw::loadCaptureScenarioFile(SRW_DATA_DIR "/scenarios/capture_detumble.yaml");
  const srw::CaptureScenario& scenario = loaded.scenario;
  const srw::CaptureTarget target = srw::loadCaptureTarget(loaded.model, scenario.target_file);
  const srw::CaptureSetup setup = srw::captureSetup(target);
  const srw::FreeBodyState at_capture =
      srw::torqueFreeMotion(setup.body, setup.start, scenario.drift_duration).state;
  const srw::ArmsAtHandles arms =
      srw::armsAtHandles(loaded.model, target, setup, at_capture, scenario.initial_state.q);
  if (!arms.reached) {
    state.SkipWithError("an arm cannot reach its handle");
    return;
  }
  const srw::ClosedChainModel closed(loaded.model, setup.body, setup.welds);
  srw::VecX q = srw::VecX::Zero(closed.nq), u = srw::VecX::Zero(closed.nv);
  q.head(loaded.model.nq) = arms.q_robot;
  u.head(loaded.model.nv) = scenario.initial_state.u;
  srw::setTargetState(closed, at_capture, q, u);
  srw::CaptureDetumbleResult result;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    result = srw::captureAndDetumble(closed, q, u, scenario.settings);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    state.SetIterationTime(wall);
    state.counters["real_time_factor"] = scenario.settings.duration / wall;
  }
  state.counters["detumbled"] = result.status == srw::CaptureDetumbleResult::Status::Detumbled;
  state.counters["detumble_time_s"] = result.detumble_time;
}

}  // namespace

BENCHMARK(BM_CaptureDetumbleScenario)->Unit(benchmark::kSecond)->Iterations(1)->UseManualTime();
BENCHMARK_MAIN();
