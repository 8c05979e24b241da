// Collision and clearance queries of the reference robot (he2013) with the
// reference target (data/targets/reference.yaml), at the paper's stowed
// posture: the full collision check, the full minimum-distance query, the
// motion check of a planner-sized edge and of a long one, and references
// (forward kinematics and placement alone; FCL's own broad phase).
#include <benchmark/benchmark.h>

#include "collision/clearance.hpp"
#include "collision/motion_check.hpp"
#include "collision/target_file.hpp"
#include "core/kinematics.hpp"
#include "core/robot_file.hpp"
#include "core/state_file.hpp"

namespace {

using namespace srw;

struct Setup {
  Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  CollisionModel cm{model, {targetWorldObject(loadTargetFile(SRW_DATA_DIR "/targets/reference.yaml"))}};
  VecX stowed = loadStateFile(model, SRW_DATA_DIR "/states/paper_initial.yaml").q;
};

const Setup& setup() {
  static const Setup s;
  return s;
}

void BM_UpdatePlacements(benchmark::State& state) {
  const Setup& s = setup();
  CollisionData cd(s.cm);
  for (auto _ : state) {
    updatePlacements(s.cm, cd, s.stowed);
    benchmark::DoNotOptimize(cd.aabb.data());
  }
}
BENCHMARK(BM_UpdatePlacements)->Unit(benchmark::kMicrosecond);

void BM_InCollision(benchmark::State& state) {
  const Setup& s = setup();
  CollisionData cd(s.cm);
  for (auto _ : state) benchmark::DoNotOptimize(inCollision(s.cm, cd, s.stowed));
}
BENCHMARK(BM_InCollision)->Unit(benchmark::kMicrosecond);

void BM_InCollisionFclBroadphase(benchmark::State& state) {
  const Setup& s = setup();
  CollisionData cd(s.cm);
  for (auto _ : state) benchmark::DoNotOptimize(inCollisionFclBroadphase(s.cm, cd, s.stowed));
}
BENCHMARK(BM_InCollisionFclBroadphase)->Unit(benchmark::kMicrosecond);

void BM_IsClearAbove5cm(benchmark::State& state) {
  const Setup& s = setup();
  CollisionData cd(s.cm);
  for (auto _ : state) benchmark::DoNotOptimize(isClearAbove(s.cm, cd, s.stowed, 0.05));
}
BENCHMARK(BM_IsClearAbove5cm)->Unit(benchmark::kMicrosecond);

void BM_ClearancePerCategory(benchmark::State& state) {
  const Setup& s = setup();
  CollisionData cd(s.cm);
  int evaluated = 0;
  for (auto _ : state) {
    const ClearanceResult r = clearance(s.cm, cd, s.stowed);
    evaluated = r.pairs_evaluated;
    benchmark::DoNotOptimize(r.minimum.distance);
  }
  state.counters["pairs_evaluated"] = evaluated;
  state.counters["pairs_checked"] = static_cast<double>(s.cm.pairs().size());
}
BENCHMARK(BM_ClearancePerCategory)->Unit(benchmark::kMicrosecond);

void BM_ClearanceMinimumOnly(benchmark::State& state) {
  const Setup& s = setup();
  CollisionData cd(s.cm);
  ClearanceOptions options;
  options.per_category = false;
  for (auto _ : state) benchmark::DoNotOptimize(clearance(s.cm, cd, s.stowed, options).minimum.distance);
}
BENCHMARK(BM_ClearanceMinimumOnly)->Unit(benchmark::kMicrosecond);

void BM_ClearanceAndGradient(benchmark::State& state) {
  const Setup& s = setup();
  CollisionData cd(s.cm);
  for (auto _ : state) {
    const ClearanceResult r = clearance(s.cm, cd, s.stowed);
    benchmark::DoNotOptimize(distanceGradient(s.cm, cd, r.minimum).data());
  }
}
BENCHMARK(BM_ClearanceAndGradient)->Unit(benchmark::kMicrosecond);

// A planner-sized edge: from the stowed posture, every joint of every arm
// turning by 0.1 rad (signs alternating): 21 x 0.1 rad = a joint-space step
// of 0.46 rad (norm).
void BM_MotionCheckPlannerEdge(benchmark::State& state) {
  const Setup& s = setup();
  CollisionData cd(s.cm);
  VecX to = s.stowed;
  for (int j = 0; j < s.model.nj; ++j) to[7 + j] += (j % 2 ? 0.1 : -0.1);
  MotionCheckResult r;
  for (auto _ : state) {
    r = checkMotion(s.cm, cd, s.stowed, to);
    benchmark::DoNotOptimize(r.s);
  }
  state.counters["free"] = r.status == MotionStatus::Free;
  state.counters["steps"] = r.steps;
  state.counters["pair_evaluations"] = r.pair_evaluations;
}
BENCHMARK(BM_MotionCheckPlannerEdge)->Unit(benchmark::kMicrosecond);

// A long edge: from the all-zero posture to the stowed one (joints turning
// by up to 155 deg).
void BM_MotionCheckZeroToStowed(benchmark::State& state) {
  const Setup& s = setup();
  CollisionData cd(s.cm);
  VecX from = s.stowed;
  from.tail(s.model.nj).setZero();
  MotionCheckResult r;
  for (auto _ : state) {
    r = checkMotion(s.cm, cd, from, s.stowed);
    benchmark::DoNotOptimize(r.s);
  }
  state.counters["free"] = r.status == MotionStatus::Free;
  state.counters["steps"] = r.steps;
  state.counters["pair_evaluations"] = r.pair_evaluations;
}
BENCHMARK(BM_MotionCheckZeroToStowed)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
