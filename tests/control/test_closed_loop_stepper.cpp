// The executor split into a stepper and a monitor (closed_loop_stepper.hpp,
// run_monitor.hpp), checked by what the split promises:
// - a hand-written loop over ClosedLoopStepper + RunMonitor is simulate(),
//   bit for bit (so a campaign or a phased scenario can write its own loop);
// - the monitor only reads: the same stepper run with and without one goes
//   through the same plant states, bit for bit;
// - one advance() holds the torque of the last control() (zero-order hold):
//   on the control-model plant Mc Theta_dd = Tc with Mc frozen, Theta(h) =
//   Theta(0) + Theta_dot(0) h + 1/2 Mc^-1 Tc h^2, which RK4 integrates
//   exactly (a polynomial of degree 2), computed here from the stepper's own
//   torque and Mc;
// - the work counters: RK4 takes interval/step sub-steps per advance, four
//   right-hand sides each.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "control/closed_loop_stepper.hpp"
#include "control/run_monitor.hpp"
#include "control/simulation.hpp"
#include "control/tracking_law.hpp"
#include "tests/support/paper_scenario.hpp"

namespace srw {
namespace {

const Model& model() { return testing::paperScenario().model; }

Scenario shortScenario(PlantKind plant, double duration = 0.2) {
  Scenario scenario = testing::paperScenario().scenario;
  scenario.simulation.plant = plant;
  scenario.simulation.duration = duration;
  scenario.simulation.output_interval = 2.0 * scenario.controller.period;
  return scenario;
}

TEST(ClosedLoopStepper, AHandWrittenLoopIsSimulate) {
  const Scenario scenario = shortScenario(PlantKind::FullNonlinear);
  const SimulationResult expected = simulate(model(), scenario);
  ASSERT_EQ(expected.status, RunStatus::Completed);

  ClosedLoopStepper stepper(model(), scenario);
  RunMonitor monitor(model(), scenario, stepper, RunOptions{});
  SimulationResult result;
  stepper.start();
  for (long k = 0;; ++k) {
    stepper.control(k);
    monitor.observe(k, stepper);
    if (k == stepper.steps()) break;
    ASSERT_EQ(stepper.advance().status, RunStatus::Completed) << k;
  }
  monitor.finish(RunStatus::Completed, stepper.steps(), result);

  EXPECT_EQ(VecX(stepper.q()), expected.final_state.q);
  EXPECT_EQ(VecX(stepper.u()), expected.final_state.u);
  ASSERT_EQ(result.history.size(), expected.history.size());
  for (std::size_t i = 0; i < result.history.size(); ++i) {
    EXPECT_EQ(result.history[i].theta, expected.history[i].theta) << i;
    EXPECT_EQ(result.history[i].applied, expected.history[i].applied) << i;
    EXPECT_EQ(result.history[i].V, expected.history[i].V) << i;
  }
  for (std::size_t i = 0; i < result.tracking.coordinates.size(); ++i)
    EXPECT_EQ(result.tracking.coordinates[i].final_error, expected.tracking.coordinates[i].final_error) << i;
  EXPECT_EQ(result.tracking.error_integral, expected.tracking.error_integral);
  EXPECT_EQ(result.torques.saturated_fraction, expected.torques.saturated_fraction);
  EXPECT_EQ(result.torques.sign_changes, expected.torques.sign_changes);
  EXPECT_EQ(result.lyapunov.final_value, expected.lyapunov.final_value);
  EXPECT_EQ(result.lyapunov.increasing_steps, expected.lyapunov.increasing_steps);
  EXPECT_EQ(result.momentum.angular_balance_drift, expected.momentum.angular_balance_drift);
  EXPECT_EQ(stepper.integratorSteps(), expected.cost.integrator_steps);
  EXPECT_EQ(stepper.rhsEvaluations(), expected.cost.rhs_evaluations);
}

TEST(ClosedLoopStepper, TheMonitorOnlyReads) {
  const Scenario scenario = shortScenario(PlantKind::FullNonlinear, 0.1);
  ClosedLoopStepper watched(model(), scenario), alone(model(), scenario);
  RunMonitor monitor(model(), scenario, watched, RunOptions{});
  watched.start();
  alone.start();
  for (long k = 0; k <= watched.steps(); ++k) {
    watched.control(k);
    alone.control(k);
    monitor.observe(k, watched);
    ASSERT_EQ(watched.plantState(), alone.plantState()) << k;
    ASSERT_EQ(watched.appliedTorque(), alone.appliedTorque()) << k;
    if (k == watched.steps()) break;
    ASSERT_EQ(watched.advance().status, RunStatus::Completed);
    ASSERT_EQ(alone.advance().status, RunStatus::Completed);
  }
}

TEST(ClosedLoopStepper, OneAdvanceHoldsTheTorqueOfTheLastControl) {
  const Scenario scenario = shortScenario(PlantKind::ControlModel);
  ClosedLoopStepper stepper(model(), scenario);
  stepper.start();
  const double h = stepper.interval();
  for (long k = 0; k < 5; ++k) {
    stepper.control(k);
    const VecX theta = stepper.theta(), theta_dot = stepper.thetaDot();
    VecX Tc(theta.size());
    controlTorqueFromActuatorTorques(theta.head<3>(), stepper.appliedTorque(), Tc);
    const VecX acceleration = stepper.controlMassMatrix().llt().solve(Tc);
    ASSERT_GT(acceleration.cwiseAbs().maxCoeff(), 0.0);
    ASSERT_EQ(stepper.advance().status, RunStatus::Completed);
    // Round-off: of the closed form's own size, and of adding a small step
    // to Theta (one ulp of |Theta| per operation).
    const VecX displacement = theta_dot * h + 0.5 * acceleration * h * h;
    const VecX moved = stepper.plantState().head(theta.size()) - theta;
    EXPECT_LE((moved - displacement).cwiseAbs().maxCoeff(),
              1e-12 * displacement.cwiseAbs().maxCoeff() + 1e-15 * theta.cwiseAbs().maxCoeff())
        << k;
    const VecX rate_change = stepper.plantState().tail(theta.size()) - theta_dot;
    EXPECT_LE((rate_change - acceleration * h).cwiseAbs().maxCoeff(),
              1e-12 * (acceleration * h).cwiseAbs().maxCoeff() + 1e-15 * theta_dot.cwiseAbs().maxCoeff())
        << k;
  }
  const long substeps = std::lround(scenario.controller.period / scenario.simulation.step);
  EXPECT_EQ(stepper.integratorSteps(), 5 * substeps);
  EXPECT_EQ(stepper.rhsEvaluations(), 4 * stepper.integratorSteps());
  EXPECT_EQ(stepper.controlUpdates(), 5);
}

// A run stopped on request at instant k ran k intervals: with every actuator
// saturated throughout (limits far below what the law asks), the saturated
// fraction is exactly 1, not (k + 1) / k.
TEST(RunMonitor, ARunStoppedOnRequestCountsOnlyTheIntervalsItRan) {
  Scenario scenario = shortScenario(PlantKind::FullNonlinear, 1.0);
  scenario.controller.limits.torque.setConstant(1e-9);
  RunOptions options;
  int calls = 0;
  options.on_control_instant = [&](double, const ConstVectorRef&, const ConstVectorRef&, const VecX&, const Vec3&) {
    return ++calls == 4;  // at instant k = 3
  };
  const SimulationResult result = simulate(model(), scenario, options);
  ASSERT_TRUE(result.stopped_on_request);
  EXPECT_NEAR(result.end_time, 3.0 * scenario.controller.period, 1e-12);
  EXPECT_EQ(result.torques.saturated_fraction, 1.0);
  for (const ActuatorSummary& actuator : result.torques.actuators)
    EXPECT_EQ(actuator.saturated_fraction, 1.0) << actuator.name;
}

}  // namespace
}  // namespace srw
