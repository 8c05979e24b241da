// Core algorithms on the reference robot (data/robots/he2013.yaml: 22
// bodies, nv = 27) at one fixed random state, in microseconds. The MuJoCo
// equivalents are in bench_mujoco_core.cpp; `make bench` prints both. The
// issue's goal: Core/ForwardDynamics at most half of Mujoco/mj_forward.
#include <benchmark/benchmark.h>

#include <random>

#include "core/base_motion.hpp"
#include "core/dynamics.hpp"
#include "core/free_floating.hpp"
#include "core/integrators.hpp"
#include "core/kinematics.hpp"
#include "core/robot_file.hpp"
#include "tests/support/random_state.hpp"

namespace srw {
namespace {

// The robot and one state shared by every benchmark (loaded once).
struct Fixture {
  Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  VecX q, u, u_dot, Q;

  Fixture() {
    std::mt19937 rng(2013);
    q = testing::randomConfiguration(model, rng);
    u = testing::randomSpeeds(model, rng);
    u_dot = testing::randomSpeeds(model, rng, 0.05, 1.0);
    Q = testing::randomSpeeds(model, rng, 10.0, 10.0);
  }
};

const Fixture& fixture() {
  static const Fixture instance;
  return instance;
}

void ForwardKinematics(benchmark::State& state) {
  const Fixture& f = fixture();
  Data data(f.model);
  for (auto _ : state) {
    forwardKinematics(f.model, data, f.q);
    benchmark::DoNotOptimize(data.S.data());
    benchmark::ClobberMemory();
  }
}

void MassMatrix(benchmark::State& state) {
  const Fixture& f = fixture();
  Data data(f.model);
  for (auto _ : state) benchmark::DoNotOptimize(massMatrix(f.model, data, f.q).data());
}

void NonlinearEffects(benchmark::State& state) {
  const Fixture& f = fixture();
  Data data(f.model);
  for (auto _ : state) benchmark::DoNotOptimize(nonlinearEffects(f.model, data, f.q, f.u).data());
}

void InverseDynamics(benchmark::State& state) {
  const Fixture& f = fixture();
  Data data(f.model);
  for (auto _ : state) benchmark::DoNotOptimize(inverseDynamics(f.model, data, f.q, f.u, f.u_dot).data());
}

void ForwardDynamics(benchmark::State& state) {
  const Fixture& f = fixture();
  Data data(f.model);
  for (auto _ : state) benchmark::DoNotOptimize(forwardDynamics(f.model, data, f.q, f.u, f.Q).data());
}

// The factorisation and the two triangular solves alone (M already built),
// the part of ForwardDynamics that is not kinematics, CRB or RNEA.
void FactorAndSolveMassMatrix(benchmark::State& state) {
  const Fixture& f = fixture();
  Data data(f.model);
  massMatrix(f.model, data, f.q);
  VecX x(f.model.nv);
  for (auto _ : state) {
    factorMassMatrix(f.model, data);
    x = f.Q;
    solveMassMatrix(f.model, data, x);
    benchmark::DoNotOptimize(x.data());
  }
}

void KineticEnergy(benchmark::State& state) {
  const Fixture& f = fixture();
  Data data(f.model);
  for (auto _ : state) benchmark::DoNotOptimize(kineticEnergy(f.model, data, f.q, f.u));
}

void MomentumOfTheRobot(benchmark::State& state) {
  const Fixture& f = fixture();
  Data data(f.model);
  for (auto _ : state) {
    const Momentum h = momentum(f.model, data, f.q, f.u);
    benchmark::DoNotOptimize(h.angular_about_com.data());
  }
}

void ToolJacobian(benchmark::State& state) {
  const Fixture& f = fixture();
  Data data(f.model);
  forwardKinematics(f.model, data, f.q);
  for (auto _ : state) benchmark::DoNotOptimize(toolJacobian(f.model, data, 0).data());
}

// One arm's tool pose and Jacobian with the base placed by the centre of
// mass (the grasp-set search's inner loop), the other arms' moment fixed.
void ArmToolWithRecoil(benchmark::State& state) {
  const Fixture& f = fixture();
  const VecX joints = f.q.tail(f.model.nj);
  const Arm& arm = f.model.arms[0];
  const VecX arm_joints = joints.segment(arm.first_joint, static_cast<Eigen::Index>(arm.bodies.size()));
  const Vec3 S_rest = firstMomentWithoutArm(f.model, 0, joints);
  const Mat3 R_IB = baseRotation(f.q);
  const Vec3 c_I(0.1, -0.2, 0.3);
  ArmChainKinematics chain;
  Eigen::Isometry3d X_IT;
  Matrix6X J_IT;
  for (auto _ : state) {
    armToolWithRecoil(f.model, 0, R_IB, c_I, S_rest, arm_joints, chain, X_IT, J_IT);
    benchmark::DoNotOptimize(J_IT.data());
    benchmark::ClobberMemory();
  }
}

// One classical RK4 step of the free-floating system, h = 1 ms (four
// forward dynamics, configuration rates, the quaternion projection). The
// state is reset every iteration so every step does the same work.
void RungeKutta4Step(benchmark::State& state) {
  const Fixture& f = fixture();
  Data data(f.model);
  const OdeRightHandSide rhs = freeFloatingRightHandSide(f.model, data, f.Q);
  const StateProjection project = freeFloatingProjection(f.model);
  const VecX y0 = stackState(f.q, f.u);
  VecX y = y0;
  RungeKutta4 rk4;
  for (auto _ : state) {
    y = y0;
    rk4.step(rhs, 0.0, y, 1e-3, project);
    benchmark::DoNotOptimize(y.data());
  }
}

// One Dormand-Prince 5(4) step of 1 ms: integrate over exactly one step
// with the step size preset (7 evaluations: the first-same-as-last one of
// a fresh start plus six stages). The tolerance is loose enough that the
// step is always accepted; the counters confirm it.
void DormandPrinceStep(benchmark::State& state) {
  const Fixture& f = fixture();
  Data data(f.model);
  const OdeRightHandSide rhs = freeFloatingRightHandSide(f.model, data, f.Q);
  const StateProjection project = freeFloatingProjection(f.model);
  const VecX y0 = stackState(f.q, f.u);
  VecX y = y0;
  AdaptiveOptions options;
  options.relative_tolerance = 1e-6;
  options.absolute_tolerance = 1e-9;
  options.initial_step = 1e-3;
  DormandPrince integrator(options);
  AdaptiveResult result;
  for (auto _ : state) {
    y = y0;
    result = integrator.integrate(rhs, 0.0, 1e-3, y, project);
    benchmark::DoNotOptimize(y.data());
  }
  state.counters["accepted"] = static_cast<double>(result.accepted_steps);
  state.counters["rejected"] = static_cast<double>(result.rejected_steps);
  state.counters["evaluations"] = static_cast<double>(result.evaluations);
}

}  // namespace
}  // namespace srw

BENCHMARK(srw::ForwardKinematics)->Name("Core/ForwardKinematics")->Unit(benchmark::kMicrosecond);
BENCHMARK(srw::MassMatrix)->Name("Core/MassMatrix")->Unit(benchmark::kMicrosecond);
BENCHMARK(srw::NonlinearEffects)->Name("Core/NonlinearEffects")->Unit(benchmark::kMicrosecond);
BENCHMARK(srw::InverseDynamics)->Name("Core/InverseDynamics")->Unit(benchmark::kMicrosecond);
BENCHMARK(srw::ForwardDynamics)->Name("Core/ForwardDynamics")->Unit(benchmark::kMicrosecond);
BENCHMARK(srw::FactorAndSolveMassMatrix)->Name("Core/FactorAndSolveMassMatrix")->Unit(benchmark::kMicrosecond);
BENCHMARK(srw::KineticEnergy)->Name("Core/KineticEnergy")->Unit(benchmark::kMicrosecond);
BENCHMARK(srw::MomentumOfTheRobot)->Name("Core/Momentum")->Unit(benchmark::kMicrosecond);
BENCHMARK(srw::ToolJacobian)->Name("Core/ToolJacobian")->Unit(benchmark::kMicrosecond);
BENCHMARK(srw::ArmToolWithRecoil)->Name("Core/ArmToolWithRecoil")->Unit(benchmark::kMicrosecond);
BENCHMARK(srw::RungeKutta4Step)->Name("Core/RungeKutta4Step_1ms")->Unit(benchmark::kMicrosecond);
BENCHMARK(srw::DormandPrinceStep)->Name("Core/DormandPrinceStep_1ms")->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
