// The executor's sensor and actuator model (SensorActuatorModel in
// control/simulation.hpp) by what it must do to the plant:
// - off when exact: unit scales, no noise, no delay give the very run of a
//   scenario without it (bit for bit);
// - a delay of d periods leaves a plant at rest untouched for d periods
//   (nothing reaches it), and the run is the undelayed one shifted;
// - a torque scale s multiplies the first interval's displacement of the
//   control-model plant (constant acceleration from rest: Theta(h) - Theta(0)
//   = 1/2 Mc^-1 s Tc h^2, linear in s);
// - the full plant's angular momentum balance L - L0 - J = 0 still holds
//   (J integrates the torque the plant really received);
// - the noise is reproducible from its seed, changes the run, and the
//   reported errors are the true ones (at t = 0 the reference minus the
//   plant's own start).
#include <gtest/gtest.h>

#include "control/simulation.hpp"
#include "tests/support/paper_scenario.hpp"

namespace srw {
namespace {

Scenario shortScenario(PlantKind plant, double duration = 0.2) {
  Scenario scenario = testing::paperScenario().scenario;
  scenario.simulation.plant = plant;
  scenario.simulation.duration = duration;
  scenario.simulation.output_interval = scenario.controller.period;
  return scenario;
}

const Model& model() { return testing::paperScenario().model; }

TEST(SensorActuatorModel, ExactActuatorsGiveTheSameRun) {
  const Scenario plain = shortScenario(PlantKind::FullNonlinear);
  Scenario exact = plain;
  exact.controller.sensor_actuator.torque_scale = VecX::Ones(3 + model().nj);
  ASSERT_TRUE(exact.controller.sensor_actuator.enabled());
  const SimulationResult a = simulate(model(), plain), b = simulate(model(), exact);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t k = 0; k < a.history.size(); ++k) {
    EXPECT_EQ(a.history[k].theta, b.history[k].theta) << k;
    EXPECT_EQ(a.history[k].applied, b.history[k].applied) << k;
  }
}

TEST(SensorActuatorModel, DelayHoldsThePlantAtRestThenShiftsTheRun) {
  const int d = 3;
  const Scenario plain = shortScenario(PlantKind::ControlModel);
  Scenario delayed = plain;
  delayed.controller.sensor_actuator.delay_periods = d;
  const SimulationResult a = simulate(model(), plain), b = simulate(model(), delayed);
  ASSERT_GT(b.history.size(), static_cast<std::size_t>(d + 2));
  for (int k = 0; k <= d; ++k) {
    EXPECT_EQ(b.history[k].theta, b.history[0].theta) << "moved at instant " << k;
    EXPECT_EQ(b.history[k].theta_dot.cwiseAbs().maxCoeff(), 0.0) << k;
  }
  EXPECT_GT((b.history[d + 1].theta - b.history[0].theta).cwiseAbs().maxCoeff(), 0.0);
  // The first torque reaches the plant d periods late: the delayed plant's
  // first motion is the undelayed plant's first interval (same start, same
  // first command, same Mc at rest).
  const VecX first_plain = a.history[1].theta - a.history[0].theta;
  const VecX first_delayed = b.history[d + 1].theta - b.history[d].theta;
  EXPECT_LT((first_plain - first_delayed).cwiseAbs().maxCoeff(), 1e-12 * first_plain.cwiseAbs().maxCoeff());
}

TEST(SensorActuatorModel, TorqueScaleScalesTheFirstDisplacement) {
  const double s = 1.3;
  Scenario plain = shortScenario(PlantKind::ControlModel);
  plain.controller.limits = unlimitedActuators(3 + model().nj);  // a saturated torque would not scale
  Scenario scaled = plain;
  scaled.controller.sensor_actuator.torque_scale = VecX::Constant(3 + model().nj, s);
  const SimulationResult a = simulate(model(), plain), b = simulate(model(), scaled);
  const VecX da = a.history[1].theta - a.history[0].theta, db = b.history[1].theta - b.history[0].theta;
  ASSERT_GT(da.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT((db - s * da).cwiseAbs().maxCoeff(), 1e-9 * da.cwiseAbs().maxCoeff());
  // The controller's own torques are the same in the first instant (it does
  // not know its actuators are off).
  EXPECT_EQ(a.history[0].applied, b.history[0].applied);
}

TEST(SensorActuatorModel, MomentumBalanceHoldsWithScaleErrorsAndDelay) {
  const Scenario plain = shortScenario(PlantKind::FullNonlinear, 0.5);
  Scenario scenario = plain;
  SensorActuatorModel& errors = scenario.controller.sensor_actuator;
  errors.torque_scale = VecX::Constant(3 + model().nj, 0.9);
  errors.torque_scale.head<3>() << 0.5, 1.2, 0.8;
  errors.delay_periods = 2;
  const SimulationResult exact = simulate(model(), plain), result = simulate(model(), scenario);
  ASSERT_EQ(result.status, SimulationResult::Status::Completed);
  // The balance L - L0 - J is the integrator's error alone: no larger than
  // with exact actuators (were J the controller's torque, it would be off by
  // the integral of the scale error times T_B: ~10 N m s here).
  const double impulse = result.history.back().angular_impulse.norm();
  EXPECT_GT(impulse, 1e-2);  // the base torque acted
  EXPECT_LT(result.momentum.angular_balance_drift, 10.0 * exact.momentum.angular_balance_drift + 1e-9 * impulse);
  EXPECT_LT(result.momentum.linear_drift, 10.0 * exact.momentum.linear_drift + 1e-12);
}

TEST(SensorActuatorModel, NoiseIsReproducibleAndErrorsAreTrue) {
  const Scenario plain = shortScenario(PlantKind::FullNonlinear);
  Scenario noisy = plain;
  noisy.controller.sensor_actuator.angle_noise = 1e-3;
  noisy.controller.sensor_actuator.rate_noise = 1e-3;
  noisy.controller.sensor_actuator.noise_seed = 42;
  Scenario other = noisy;
  other.controller.sensor_actuator.noise_seed = 43;
  const SimulationResult a = simulate(model(), plain), b = simulate(model(), noisy), b2 = simulate(model(), noisy),
                         c = simulate(model(), other);
  EXPECT_EQ(b.history.back().theta, b2.history.back().theta);
  EXPECT_NE(b.history.back().theta, c.history.back().theta);
  EXPECT_NE(a.history[1].applied, b.history[1].applied);
  // At t = 0 the plant is where it started whatever the sensors say: the
  // reported error is the noise-free run's.
  EXPECT_LE((a.history[0].error - b.history[0].error).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(a.history[0].theta, b.history[0].theta);
}

TEST(SensorActuatorModel, InvalidSettingsAreRefusedByName) {
  auto refused = [](const std::function<void(SensorActuatorModel&)>& edit, const std::string& field) {
    Scenario scenario = shortScenario(PlantKind::FullNonlinear);
    edit(scenario.controller.sensor_actuator);
    try {
      validateScenario(model(), scenario);
      ADD_FAILURE() << field << " accepted";
    } catch (const ScenarioError& error) {
      EXPECT_EQ(error.field(), field);
    }
  };
  refused([](SensorActuatorModel& e) { e.angle_noise = -1.0; }, "controller.sensor_actuator.angle_noise");
  refused([](SensorActuatorModel& e) { e.rate_noise = std::nan(""); }, "controller.sensor_actuator.rate_noise");
  refused([](SensorActuatorModel& e) { e.torque_scale = VecX::Ones(2); }, "controller.sensor_actuator.torque_scale");
  refused([](SensorActuatorModel& e) { e.torque_scale = -VecX::Ones(3 + model().nj); },
          "controller.sensor_actuator.torque_scale");
  refused([](SensorActuatorModel& e) { e.delay_periods = -1; }, "controller.sensor_actuator.delay_periods");
}

}  // namespace
}  // namespace srw
