// The capture and cooperative detumble (control/capture_detumble.hpp): the
// stowed reference robot catching the reference cube tumbling at 5 deg/s,
// 10 s of detumble at the 5 ms control period. The counter
// real_time_factor is simulated time over wall time (the figure).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>

#include "control/capture_detumble.hpp"
#include "tests/support/grasped_target.hpp"

namespace {

void BM_CaptureDetumble10s(benchmark::State& state) {
  std::mt19937 rng(1540);
  const srw::testing::CaptureCase c = srw::testing::captureCase(5.0 * M_PI / 180.0, rng);
  const srw::ClosedChainModel model(srw::testing::referenceRobot(), srw::testing::referenceCube(), c.welds);
  srw::CaptureDetumbleSettings settings;
  settings.duration = 10.0;
  double factor = 0.0;
  for (auto _ : state) {
    const srw::CaptureDetumbleResult result = srw::captureAndDetumble(model, c.q, c.u, settings);
    factor = result.real_time_factor;
    benchmark::DoNotOptimize(result.final_target_rate);
  }
  state.counters["real_time_factor"] = factor;
}

// The sweep of the note: tumble rates 1..10 deg/s and on to 90 deg/s
// (argument), 60 s of detumble each; counters give the outcome (status: 0
// detumbled, 1 not detumbled in the 60 s, 2 grasp too far or too fast, 3
// singular grasp), the detumble time, the peak torques, the peak internal
// force and the final rate. The capture's velocity tolerance is opened to
// 2 m/s so that the closing is never what limits the sweep. Run alone with
// --benchmark_filter=Sweep.
void BM_CaptureDetumbleSweep(benchmark::State& state) {
  std::mt19937 rng(1550);
  const double rate = static_cast<double>(state.range(0)) * M_PI / 180.0;
  const srw::testing::CaptureCase c = srw::testing::captureCase(rate, rng);
  const srw::ClosedChainModel model(srw::testing::referenceRobot(), srw::testing::referenceCube(), c.welds);
  srw::CaptureDetumbleSettings settings;
  settings.capture_velocity_tolerance = 2.0;
  srw::CaptureDetumbleResult result;
  for (auto _ : state) result = srw::captureAndDetumble(model, c.q, c.u, settings);
  state.counters["status"] = static_cast<int>(result.status);
  state.counters["detumbled"] = result.status == srw::CaptureDetumbleResult::Status::Detumbled;
  state.counters["detumble_time_s"] = result.detumble_time;
  state.counters["peak_joint_Nm"] = result.peak_joint_torque;
  state.counters["peak_base_Nm"] = result.peak_base_torque;
  state.counters["peak_internal_N"] = result.peak_internal_force;
  state.counters["peak_grasp_N"] = result.peak_grasp_force;
  state.counters["saturated"] = result.saturated_fraction;
  state.counters["final_rate"] = result.final_target_rate;
  // The holding figure at the default 0.1 s gripper closing time: the joint
  // torque that transmits the capture impulse spread over it.
  state.counters["closing_joint_Nm"] = result.capture.peak_closing_joint_torque;
  state.counters["closing_force_N"] =
      result.capture.closing_force.empty()
          ? 0.0
          : *std::max_element(result.capture.closing_force.begin(), result.capture.closing_force.end());
  state.counters["closing_held"] = result.capture.closing_within_limits;
}

}  // namespace

BENCHMARK(BM_CaptureDetumbleSweep)
    ->DenseRange(1, 10, 1)
    ->Arg(12)
    ->Arg(15)
    ->Arg(20)
    ->Arg(25)
    ->Arg(30)
    ->Arg(40)
    ->Arg(50)
    ->Arg(60)
    ->Arg(75)
    ->Arg(90)
    ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_CaptureDetumble10s)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK_MAIN();
