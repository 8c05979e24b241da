// One evaluation of the trajectory problem, Ipopt's inner loop: the
// reference capture's problem at the planner's sizes (16 control points, 2
// grid points per knot interval, T = 20 s), the point a straight reference
// with noise (not an optimum: every clearance category finds pairs).
//   BM_Evaluate/<held>/<derivatives>/<threads>
// held 0: free base (drift variables and defects), 1: base held;
// derivatives 0: values only (Ipopt's f and g), 1: with the gradient and the
// Jacobian. Compare medians over repetitions (bench/run.sh) on a quiet machine.
#include <benchmark/benchmark.h>

#include <random>

#include "collision/target_file.hpp"
#include "core/kinematics.hpp"
#include "core/robot_file.hpp"
#include "core/state_file.hpp"
#include "planning/capture_target.hpp"
#include "planning/trajectory_problem.hpp"

namespace {

using namespace srw;

struct Capture {
  Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  RobotState start = loadStateFile(model, SRW_DATA_DIR "/states/paper_initial.yaml");
  CaptureTarget target = loadCaptureTarget(model, SRW_DATA_DIR "/targets/capture_reference.yaml");
  CollisionModel full{model, {targetWorldObject(target.geometry)}};
  CollisionModel grasp = full.withAllowedPairs({{"arm1/link7", "target"}, {"arm2/link7", "target"}, {"arm3/link7", "target"}});
};

const Capture& capture() {
  static const Capture c;
  return c;
}

void BM_Evaluate(benchmark::State& state) {
  const Capture& c = capture();
  BaseMotionData base(c.model);
  TrajectoryProblemData data;
  data.model = &c.model;
  data.collision = &c.full;
  data.grasp_collision = &c.grasp;
  data.R_IB0 = baseRotation(c.start.q);
  data.c_I = systemCenterOfMass(c.model, base, c.start.q);
  data.start_joints = c.start.q.tail(c.model.nj);
  for (const Handle& h : c.target.handles) data.goals.push_back({h.arm, c.target.graspPose(h), c.target.preGraspPose(h)});
  data.bounds = {VecX::Constant(c.model.nj, -M_PI), VecX::Constant(c.model.nj, M_PI)};
  data.rate_limit = VecX::Constant(c.model.nj, 0.3);
  TrajectoryProblemSettings settings;
  settings.base_mode = state.range(0) == 0 ? BaseMode::Free : BaseMode::Held;
  settings.duration = 20.0;
  settings.control_points = 16;
  settings.subsamples = 2;
  settings.approach_intervals = 3;
  settings.threads = static_cast<int>(state.range(2));
  TrajectoryProblem problem(data, settings);

  VecX goal(c.model.nj);
  for (int a = 0; a < 3; ++a) goal.segment(7 * a, 7) << 0.1, 0.8, -1.2, 0.2, 0.3, 0.4, 0.1;
  const WaypointPath reference({data.start_joints, goal}, {problem.duration()});
  VecX x = problem.initialGuess(reference);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (int i = 0; i < problem.controlVariableCount(); ++i) x[i] += noise(rng);
  x = problem.withConsistentDrift(x);
  problem.normaliseCosts(x);

  const bool derivatives = state.range(1) != 0;
  ProblemEvaluation out;
  for (auto _ : state) {
    problem.evaluate(x, out, derivatives);
    benchmark::DoNotOptimize(out.cost);
  }
  state.counters["constraints"] = problem.constraintCount();
  state.counters["variables"] = problem.variableCount();
}
BENCHMARK(BM_Evaluate)
    ->ArgNames({"held", "derivatives", "threads"})
    ->Args({0, 0, 1})
    ->Args({0, 1, 1})
    ->Args({1, 0, 1})
    ->Args({1, 1, 1})
    ->Args({0, 1, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
