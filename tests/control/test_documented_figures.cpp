// The closed-loop tables of control/README.md, row by row, against the
// figures in tests/support/documented_figures.hpp (which the README cites):
// the paper law's K sweep and the command shaping's f sweep, on the full
// nonlinear plant under the paper's limits. Each table is one test so that
// its runs are made once (ctest runs every test in its own process). These
// runs also guard the law itself: a 1 % error in a gain moves the tuned
// run's settling time by several control periods (checked by planting it;
// see the closing note of issue 16).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "control/scenario.hpp"
#include "control/simulation.hpp"
#include "tests/support/expect_documented.hpp"
#include "tests/support/paper_scenario.hpp"

namespace srw {
namespace {

using namespace documented;

int maxSignChangesPerActuator(const SimulationResult& run) {
  int worst = 0;
  for (const ActuatorSummary& a : run.torques.actuators) worst = std::max(worst, a.sign_changes);
  return worst;
}

TEST(DocumentedFigures, ThePaperLawsGainSweep) {
  const Model& model = testing::paperScenario().model;
  ASSERT_EQ(testing::paperScenario().scenario.controller.period, kControlPeriod);
  const int n = 3 + model.nj;
  RunOptions options;
  options.record_history = false;
  for (const GainSweepRow& row : kGainSweep) {
    SCOPED_TRACE("K = " + std::to_string(row.K));
    Scenario scenario = testing::paperScenario().scenario;
    scenario.controller.gains = uniformGains(n, row.K, 1.0);
    const SimulationResult run = simulate(model, scenario, options);
    ASSERT_EQ(run.status, SimulationResult::Status::Completed) << run.message;
    EXPECT_TRUE(sameTime(run.tracking.settling_time, row.settling_s)) << "settling";
    EXPECT_TRUE(sameError(run.tracking.max_final_error, row.final_error_rad)) << "final error";
    EXPECT_EQ(run.tracking.converged, row.converged);
    EXPECT_TRUE(sameFraction(run.torques.saturated_fraction, row.saturated_fraction)) << "saturated";
    EXPECT_EQ(run.torques.sign_changes, row.sign_changes);
    EXPECT_EQ(run.lyapunov.increasing_steps, row.V_increases);
    EXPECT_TRUE(run.torques.limits_respected);
  }
}

TEST(DocumentedFigures, TheCommandShapingsTorqueFractionSweep) {
  const LoadedScenario tuned = loadScenarioFile(SRW_DATA_DIR "/scenarios/paper_tuned.yaml");
  ASSERT_TRUE(tuned.scenario.controller.shaping.enabled);
  EXPECT_NEAR(tuned.scenario.controller.shaping.torque_fraction, kTunedTorqueFraction, 0.0005);  // printed 0.888
  RunOptions options;
  options.record_history = false;
  double straight_line_command = 0.0;
  for (const ShapingSweepRow& row : kShapingSweep) {
    SCOPED_TRACE("f = " + std::to_string(row.torque_fraction));
    Scenario scenario = tuned.scenario;
    if (row.torque_fraction > 0.0) scenario.controller.shaping.torque_fraction = row.torque_fraction;
    const SimulationResult run = simulate(tuned.model, scenario, options);
    ASSERT_EQ(run.status, SimulationResult::Status::Completed) << run.message;
    EXPECT_TRUE(sameTime(run.command.duration, row.command_s)) << "command";
    EXPECT_TRUE(sameTime(run.tracking.settling_time, row.settling_s)) << "settling";
    EXPECT_TRUE(sameError(run.tracking.max_final_error, row.final_error_rad)) << "final error";
    EXPECT_TRUE(sameFraction(run.torques.saturated_fraction, row.saturated_fraction)) << "saturated";
    EXPECT_EQ(maxSignChangesPerActuator(run), row.max_sign_changes_per_actuator);
    EXPECT_TRUE(sameTime(run.tracking.precision_time, row.precision_from_s)) << "1e-9 rad from";
    EXPECT_TRUE(run.torques.limits_respected);
    if (row.torque_fraction == 0.0) EXPECT_TRUE(sameTime(run.tracking.settling_time, kTunedSettling_s));
    if (row.torque_fraction == 1.0) straight_line_command = run.command.duration;
  }
  // "within 6 % of what the shape allows"
  EXPECT_TRUE(sameRelative(kTunedSettling_s / straight_line_command, kTunedOverStraightLineCommand));

  Scenario step = tuned.scenario;
  step.controller.shaping.enabled = false;
  const SimulationResult unshaped = simulate(tuned.model, step, options);
  EXPECT_TRUE(sameTime(unshaped.tracking.settling_time, kUnshapedSettling_s));
  EXPECT_TRUE(sameFraction(unshaped.torques.saturated_fraction, kUnshapedSaturatedFraction));
}

}  // namespace
}  // namespace srw
