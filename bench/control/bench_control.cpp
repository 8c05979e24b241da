// The executor's speed: wall time and real-time factor of the paper's
// scenario (40 s simulated, full nonlinear plant, 27 generalised speeds),
// the way the gain tuner calls it (no history) and the way srexec does; and
// the cost of one controller update. The scenario benchmarks measure wall
// time (UseRealTime; the CPU column is the process's own time, lower when
// the machine is shared). Counters: `real_time_factor` is simulated seconds
// per wall second; `rhs_per_s` right-hand-side evaluations (forward
// dynamics) per wall second; `converged` 1 when every run reached 1e-9 rad.
#include <benchmark/benchmark.h>

#include "control/command_shaping.hpp"
#include "control/control_coordinates.hpp"
#include "control/control_model.hpp"
#include "core/joint_trajectory.hpp"
#include "control/scenario.hpp"
#include "control/simulation.hpp"
#include "control/tracking_law.hpp"

namespace {

using namespace srw;

const LoadedScenario& paper() {
  static const LoadedScenario loaded = loadScenarioFile(SRW_DATA_DIR "/scenarios/paper.yaml");
  return loaded;
}

void runScenario(benchmark::State& state, const Scenario& scenario, bool history) {
  RunOptions options;
  options.record_history = history;
  long evaluations = 0;
  bool converged = true;
  for (auto _ : state) {
    const SimulationResult result = simulate(paper().model, scenario, options);
    evaluations += result.cost.rhs_evaluations;
    converged = converged && result.tracking.converged;
    benchmark::DoNotOptimize(result.tracking.max_final_error);
  }
  const double iterations = static_cast<double>(state.iterations());
  state.counters["real_time_factor"] =
      benchmark::Counter(scenario.simulation.duration * iterations, benchmark::Counter::kIsRate);
  state.counters["rhs_per_s"] = benchmark::Counter(static_cast<double>(evaluations), benchmark::Counter::kIsRate);
  state.counters["converged"] = converged ? 1.0 : 0.0;
}

// The paper scenario as shipped: RK4, step = control period = 5 ms.
void BM_PaperScenarioRk4Step5ms(benchmark::State& state) { runScenario(state, paper().scenario, false); }
BENCHMARK(BM_PaperScenarioRk4Step5ms)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();

// The same with the time history kept (srexec).
void BM_PaperScenarioRk4Step5msWithHistory(benchmark::State& state) { runScenario(state, paper().scenario, true); }
BENCHMARK(BM_PaperScenarioRk4Step5msWithHistory)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();

// RK4 at 1 ms (control period 5 ms).
void BM_PaperScenarioRk4Step1ms(benchmark::State& state) {
  Scenario scenario = paper().scenario;
  scenario.simulation.step = 0.001;
  runScenario(state, scenario, false);
}
BENCHMARK(BM_PaperScenarioRk4Step1ms)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

// Dormand-Prince 5(4), rtol 1e-10, atol 1e-12, restarted every control instant.
void BM_PaperScenarioDormandPrince(benchmark::State& state) {
  Scenario scenario = paper().scenario;
  scenario.simulation.integrator = IntegratorKind::DormandPrince;
  scenario.simulation.adaptive.relative_tolerance = 1e-10;
  scenario.simulation.adaptive.absolute_tolerance = 1e-12;
  runScenario(state, scenario, false);
}
BENCHMARK(BM_PaperScenarioDormandPrince)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

// One controller update: Mc from the state, then the law.
void BM_ControllerUpdate(benchmark::State& state) {
  const Model& model = paper().model;
  const Scenario& scenario = paper().scenario;
  Data data(model);
  MatX Mc;
  TrackingLawOutput out;
  const int n = 3 + model.nj;
  const VecX theta = VecX::Constant(n, 0.1), theta_dot = VecX::Constant(n, 0.01);
  TrackingReference reference{VecX::Zero(n), VecX::Zero(n), VecX::Zero(n)};
  for (auto _ : state) {
    controlMassMatrix(model, data, scenario.initial_state.q, ControlModelKind::Paper, Mc);
    evaluateTrackingLaw(scenario.controller.gains, Mc, theta, theta_dot, reference, out);
    benchmark::DoNotOptimize(out.Tc.data());
  }
}
BENCHMARK(BM_ControllerUpdate)->Unit(benchmark::kMicrosecond);

// One reference evaluation of a 49-knot, 24-coordinate trajectory.
void BM_TrajectoryEvaluate(benchmark::State& state) {
  const JointTrajectory trajectory = readJointTrajectoryCsv(SRW_DATA_DIR "/scenarios/deploy_arms.csv");
  VecX p, v, a;
  double t = 0.0;
  for (auto _ : state) {
    trajectory.evaluate(t, p, v, a);
    t = t > 12.0 ? 0.0 : t + 0.005;
    benchmark::DoNotOptimize(p.data());
  }
}
BENCHMARK(BM_TrajectoryEvaluate)->Unit(benchmark::kNanosecond);

}  // namespace

// Building the shaped command of the paper manoeuvre (control/command_shaping.hpp):
// 2N + 1 = 401 control mass matrices and the two phase-plane passes. Paid
// once per simulate() call with shaping on.
void BM_ShapedCommandBuild(benchmark::State& state) {
  const Model& model = paper().model;
  const Scenario& scenario = paper().scenario;
  Data data(model);
  VecX start(3 + model.nj);
  controlCoordinates(model, scenario.initial_state.q, start);
  TrackingReference target, scratch;
  scenario.reference.evaluate(0.0, target, scratch);
  CommandShaping shaping;
  shaping.enabled = true;
  double duration = 0.0;
  for (auto _ : state) {
    const ShapedCommand command = ShapedCommand::build(model, data, scenario.controller.model_kind, start,
                                                       target.position, scenario.controller.limits, shaping);
    duration = command.duration();
    benchmark::DoNotOptimize(command);
  }
  state.counters["command_duration_s"] = duration;
}
BENCHMARK(BM_ShapedCommandBuild)->Unit(benchmark::kMillisecond);

// The paper scenario with the tuned gains and command shaping
// (data/scenarios/paper_tuned.yaml), as the tuner evaluates it (no history).
void BM_PaperTunedShapedScenario(benchmark::State& state) {
  static const LoadedScenario tuned = loadScenarioFile(SRW_DATA_DIR "/scenarios/paper_tuned.yaml");
  runScenario(state, tuned.scenario, false);
}
BENCHMARK(BM_PaperTunedShapedScenario)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();

BENCHMARK_MAIN();
