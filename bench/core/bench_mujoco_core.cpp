// The reference robot in MuJoCo, exported by core/model_export.hpp (no
// gravity, contacts disabled, RK4 integrator, h = 1 ms), at the same fixed
// random state as bench_core.cpp, in microseconds: the yardstick of the
// issue's goal (Core/ForwardDynamics <= Mujoco/mj_forward / 2).
//
// Two variants of each full MuJoCo call:
//   plain   - the exported model as it is (contacts disabled by the MJCF);
//   minimal - additionally mjDSBL_CONSTRAINT | EQUALITY | FRICTIONLOSS | LIMIT |
//             PASSIVE | ACTUATION | SENSOR | GRAVITY | CLAMPCTRL | WARMSTART:
//             the work our forwardDynamics does not do (constraint assembly,
//             actuator moments of the 21 motors, passive forces, sensors).
// And the smooth-dynamics building blocks one by one, each the analogue of a
// Core/ benchmark including its forward kinematics (MuJoCo: mj_kinematics +
// mj_comPos).
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include "core/model_export.hpp"
#include "core/robot_file.hpp"
#include "tests/support/random_state.hpp"

namespace srw {
namespace {

constexpr int kMinimalFlags = mjDSBL_CONSTRAINT | mjDSBL_EQUALITY | mjDSBL_FRICTIONLOSS | mjDSBL_LIMIT |
                              mjDSBL_CONTACT | mjDSBL_PASSIVE | mjDSBL_ACTUATION | mjDSBL_SENSOR |
                              mjDSBL_GRAVITY | mjDSBL_CLAMPCTRL | mjDSBL_WARMSTART;

// The exported model compiled by MuJoCo, and the state of bench_core.cpp.
struct Fixture {
  mjModel* m = nullptr;
  VecX q, u, u_dot, Q;

  Fixture() {
    const Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
    const std::string xml = exportMjcf(model);
    auto vfs = std::make_unique<mjVFS>();  // ~2 MB: not on the stack
    mj_defaultVFS(vfs.get());
    char error[1000] = "cannot create the file in MuJoCo's VFS";
    if (mj_makeEmptyFileVFS(vfs.get(), "robot.xml", static_cast<int>(xml.size())) == 0) {
      std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[mj_findFileVFS(vfs.get(), "robot.xml")]));
      m = mj_loadXML("robot.xml", vfs.get(), error, sizeof(error));
    }
    mj_deleteVFS(vfs.get());
    if (!m) throw std::runtime_error(std::string("mj_loadXML: ") + error);

    std::mt19937 rng(2013);  // the same draws as bench_core.cpp
    q = testing::randomConfiguration(model, rng);
    u = testing::randomSpeeds(model, rng);
    u_dot = testing::randomSpeeds(model, rng, 0.05, 1.0);
    Q = testing::randomSpeeds(model, rng, 10.0, 10.0);
  }
  ~Fixture() { mj_deleteModel(m); }
};

const Fixture& fixture() {
  static const Fixture instance;
  return instance;
}

// A private copy of the model (so flags can change) and its data, set to
// the fixture's state.
class Session {
 public:
  explicit Session(int extra_disable_flags = 0) : m_(mj_copyModel(nullptr, fixture().m)) {
    m_->opt.disableflags |= extra_disable_flags;
    d_ = mj_makeData(m_);
    reset();
  }
  ~Session() {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// Puts the fixture's state back (a step advances it).
  void reset() {
    const Fixture& f = fixture();
    d_->time = 0.0;
    for (int i = 0; i < m_->nq; ++i) d_->qpos[i] = f.q[i];
    for (int i = 0; i < m_->nv; ++i) {
      d_->qvel[i] = f.u[i];
      d_->qacc[i] = f.u_dot[i];
      d_->qfrc_applied[i] = f.Q[i];
    }
  }

  const mjModel* m() const { return m_; }
  mjData* d() const { return d_; }

 private:
  mjModel* m_;
  mjData* d_ = nullptr;
};

void Forward(benchmark::State& state, int flags) {
  Session s(flags);
  for (auto _ : state) {
    mj_forward(s.m(), s.d());
    benchmark::DoNotOptimize(s.d()->qacc);
    benchmark::ClobberMemory();
  }
}

void StepRk4(benchmark::State& state, int flags) {
  Session s(flags);
  if (s.m()->opt.integrator != mjINT_RK4) state.SkipWithError("the exported model does not select RK4");
  for (auto _ : state) {
    s.reset();
    mj_step(s.m(), s.d());
    benchmark::DoNotOptimize(s.d()->qpos);
    benchmark::ClobberMemory();
  }
}

// Analogue of Core/ForwardKinematics (MuJoCo also builds cdof and cinert).
void Kinematics(benchmark::State& state) {
  Session s;
  for (auto _ : state) {
    mj_kinematics(s.m(), s.d());
    mj_comPos(s.m(), s.d());
    benchmark::ClobberMemory();
  }
}

// Analogue of Core/MassMatrix: kinematics + composite rigid body.
void MassMatrix(benchmark::State& state) {
  Session s;
  for (auto _ : state) {
    mj_kinematics(s.m(), s.d());
    mj_comPos(s.m(), s.d());
    mj_crb(s.m(), s.d());
    benchmark::DoNotOptimize(s.d()->qM);
    benchmark::ClobberMemory();
  }
}

// Analogue of Core/NonlinearEffects: kinematics + velocities + RNE at zero
// acceleration.
void BiasForces(benchmark::State& state) {
  Session s;
  for (auto _ : state) {
    mj_kinematics(s.m(), s.d());
    mj_comPos(s.m(), s.d());
    mj_comVel(s.m(), s.d());
    mj_rne(s.m(), s.d(), 0, s.d()->qfrc_bias);
    benchmark::DoNotOptimize(s.d()->qfrc_bias);
    benchmark::ClobberMemory();
  }
}

// Analogue of Core/InverseDynamics: RNE with the fixture's accelerations.
void InverseDynamics(benchmark::State& state) {
  Session s;
  for (auto _ : state) {
    mj_kinematics(s.m(), s.d());
    mj_comPos(s.m(), s.d());
    mj_comVel(s.m(), s.d());
    mj_rne(s.m(), s.d(), 1, s.d()->qfrc_inverse);
    benchmark::DoNotOptimize(s.d()->qfrc_inverse);
    benchmark::ClobberMemory();
  }
}

// Analogue of Core/FactorAndSolveMassMatrix: sparse LDL^T and one solve.
void FactorAndSolve(benchmark::State& state) {
  Session s;
  mj_kinematics(s.m(), s.d());
  mj_comPos(s.m(), s.d());
  mj_crb(s.m(), s.d());
  for (auto _ : state) {
    mj_factorM(s.m(), s.d());
    mj_solveM(s.m(), s.d(), s.d()->qacc, s.d()->qfrc_applied, 1);
    benchmark::DoNotOptimize(s.d()->qacc);
    benchmark::ClobberMemory();
  }
}

// Analogue of Core/ForwardDynamics step by step: only the smooth dynamics
// (kinematics, CRB, LDL^T, velocities, RNE, one solve), none of mj_forward's
// other stages.
void SmoothForwardDynamics(benchmark::State& state) {
  Session s;
  const int nv = s.m()->nv;
  mjData* d = s.d();
  for (auto _ : state) {
    mj_kinematics(s.m(), d);
    mj_comPos(s.m(), d);
    mj_crb(s.m(), d);
    mj_factorM(s.m(), d);
    mj_comVel(s.m(), d);
    mj_rne(s.m(), d, 0, d->qfrc_bias);
    for (int i = 0; i < nv; ++i) d->qfrc_smooth[i] = d->qfrc_applied[i] - d->qfrc_bias[i];
    mj_solveM(s.m(), d, d->qacc, d->qfrc_smooth, 1);
    benchmark::DoNotOptimize(d->qacc);
    benchmark::ClobberMemory();
  }
}

// Inside the namespace: BENCHMARK_CAPTURE takes unqualified names.
BENCHMARK_CAPTURE(Forward, plain, 0)->Name("Mujoco/mj_forward")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Forward, minimal, kMinimalFlags)
    ->Name("Mujoco/mj_forward_minimal")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(StepRk4, plain, 0)->Name("Mujoco/mj_step_RK4_1ms")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(StepRk4, minimal, kMinimalFlags)
    ->Name("Mujoco/mj_step_RK4_1ms_minimal")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(Kinematics)->Name("Mujoco/Kinematics")->Unit(benchmark::kMicrosecond);
BENCHMARK(MassMatrix)->Name("Mujoco/MassMatrix_crb")->Unit(benchmark::kMicrosecond);
BENCHMARK(BiasForces)->Name("Mujoco/BiasForces_rne")->Unit(benchmark::kMicrosecond);
BENCHMARK(InverseDynamics)->Name("Mujoco/InverseDynamics_rne")->Unit(benchmark::kMicrosecond);
BENCHMARK(FactorAndSolve)->Name("Mujoco/FactorAndSolve")->Unit(benchmark::kMicrosecond);
BENCHMARK(SmoothForwardDynamics)->Name("Mujoco/SmoothForwardDynamics")->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace srw

BENCHMARK_MAIN();
