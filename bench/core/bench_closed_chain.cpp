// Closed-chain dynamics (core/closed_chain.hpp) on the reference robot
// holding an 800 kg target with all three tools welded, against the open
// tree's forward dynamics at the same robot state, in microseconds. The
// issue's goal: ClosedChain/ForwardDynamics_RangeSpace under 3x
// ClosedChain/OpenTreeForwardDynamics.
#include <benchmark/benchmark.h>

#include <random>

#include "core/closed_chain.hpp"
#include "core/dynamics.hpp"
#include "core/robot_file.hpp"
#include "tests/support/grasped_target.hpp"

namespace srw {
namespace {

struct Fixture {
  Model robot = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  testing::Grasped grasped;
  VecX u, Q;
  std::unique_ptr<ClosedChainModel> model;

  Fixture() {
    std::mt19937 rng(2015);
    grasped = testing::graspAt(robot, testing::asymmetricTarget(), {0, 1, 2}, rng);
    model = std::make_unique<ClosedChainModel>(robot, testing::asymmetricTarget(), grasped.welds);
    u = testing::consistentSpeeds(*model, grasped.q, rng);
    Q = VecX::Zero(model->nv);
    Q.segment(6, robot.nj) = testing::randomSpeeds(robot, rng, 10.0, 10.0).tail(robot.nj);
  }
};

const Fixture& fixture() {
  static const Fixture instance;
  return instance;
}

void OpenTree(benchmark::State& state) {
  const Fixture& f = fixture();
  Data data(f.robot);
  const VecX q = f.grasped.q.head(f.robot.nq), u = f.u.head(f.robot.nv), Q = f.Q.head(f.robot.nv);
  for (auto _ : state) benchmark::DoNotOptimize(forwardDynamics(f.robot, data, q, u, Q).data());
}

void ClosedChain(benchmark::State& state, ClosedChainMethod method) {
  const Fixture& f = fixture();
  ClosedChainData data(*f.model);
  ClosedChainOptions options;
  options.method = method;
  for (auto _ : state)
    benchmark::DoNotOptimize(closedChainForwardDynamics(*f.model, data, f.grasped.q, f.u, f.Q, options).data());
}

void ClosedChainRangeSpace(benchmark::State& state) { ClosedChain(state, ClosedChainMethod::RangeSpace); }
void ClosedChainNullSpace(benchmark::State& state) { ClosedChain(state, ClosedChainMethod::NullSpace); }

void Projection(benchmark::State& state) {
  const Fixture& f = fixture();
  ClosedChainData data(*f.model);
  VecX q = f.grasped.q, u = f.u;
  for (auto _ : state) {
    state.PauseTiming();
    q = f.grasped.q;
    u = f.u;
    integrateConfiguration(*f.model, q, 1e-9 * VecX::Ones(f.model->nv));  // an integration step's drift
    state.ResumeTiming();
    benchmark::DoNotOptimize(projectClosedChainState(*f.model, data, q, u).iterations);
  }
}

}  // namespace
}  // namespace srw

BENCHMARK(srw::OpenTree)->Name("ClosedChain/OpenTreeForwardDynamics")->Unit(benchmark::kMicrosecond);
BENCHMARK(srw::ClosedChainRangeSpace)->Name("ClosedChain/ForwardDynamics_RangeSpace")->Unit(benchmark::kMicrosecond);
BENCHMARK(srw::ClosedChainNullSpace)->Name("ClosedChain/ForwardDynamics_NullSpace")->Unit(benchmark::kMicrosecond);
BENCHMARK(srw::Projection)->Name("ClosedChain/ProjectionAfterAStep")->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
