// Command shaping (control/command_shaping.hpp): the shaped command is checked
// from the outside, by evaluating it and recomputing its feed-forward torques
// with the control mass matrix at the commanded configuration; a closed form
// (a path along which Mc is constant); the 1/sqrt(f) time scaling; and the
// closed loop, where the errors must be measured from the set-point.
#include <gtest/gtest.h>

#include <cmath>

#include "control/command_shaping.hpp"
#include "control/control_coordinates.hpp"
#include "control/control_model.hpp"
#include "control/scenario.hpp"
#include "control/simulation.hpp"
#include "tests/support/paper_scenario.hpp"
#include "core/dynamics.hpp"
#include "core/rotation.hpp"

namespace srw {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

const LoadedScenario& paper() { return testing::paperScenario(); }
VecX startOf(const Scenario& scenario, const Model& model) {
  return testing::initialControlCoordinates(model, scenario);
}
VecX targetOf(const Scenario& scenario) { return testing::setpointOf(scenario); }

// max_i |T_i| / T_max,i of the feed-forward actuator torques at the command's
// instant, from core's mass matrix directly (not through the control model's
// mapping): with the base translation locked (the paper's control model) and
// the velocity terms neglected, the torques on the rotation and the joints
// are M_rr nu_dot with nu_dot = [E(roll, pitch) rpy_dd; joint accelerations]
// (w_IB_B = E rpy_dot), i.e. [T_B; tau] = M_rr B Theta_d_dd.
double feedForwardFraction(const Model& model, Data& data, const ActuatorLimits& limits,
                           const TrackingReference& command) {
  const int n = 3 + model.nj;
  VecX q(model.nq), u(model.nv);
  plantStateFromControlState(model, command.position, VecX::Zero(n), Vec3::Zero(), Vec3::Zero(), q, u);
  const MatX M = massMatrix(model, data, q);
  VecX nu_dot(n);
  nu_dot.head<3>() = angularVelocityFromAngleRates(command.position.head<3>()) * command.acceleration.head<3>();
  nu_dot.tail(model.nj) = command.acceleration.tail(model.nj);
  const VecX actuator = M.bottomRightCorner(n, n) * nu_dot;
  double fraction = 0.0;
  for (int i = 0; i < n; ++i) fraction = std::max(fraction, std::abs(actuator[i]) / limits.torque[i]);
  return fraction;
}

TEST(CommandShaping, TheFeedForwardStaysWithinTheFractionAndRidesIt) {
  const Model& model = paper().model;
  const Scenario& scenario = paper().scenario;
  Data data(model);
  CommandShaping shaping;
  shaping.enabled = true;
  shaping.torque_fraction = 0.8;
  const VecX start = startOf(scenario, model), target = targetOf(scenario);
  const ShapedCommand command = ShapedCommand::build(model, data, ControlModelKind::Paper, start, target,
                                                     scenario.controller.limits, shaping);
  ASSERT_GT(command.duration(), 1.0);

  TrackingReference at;
  command.evaluate(0.0, at);
  EXPECT_LT((at.position - start).norm(), 1e-15);
  EXPECT_EQ(at.rate.norm(), 0.0);
  command.evaluate(command.duration(), at);
  EXPECT_LT((at.position - target).norm(), 1e-12);
  EXPECT_EQ(at.rate.norm(), 0.0);

  // Sampled off the grid: never above f (beyond the variation of Mc inside
  // one interval), and at f almost all the time (a time-optimal command
  // always has a binding actuator; only the switch interval is below).
  const int samples = 997;
  int riding = 0;
  double worst = 0.0;
  for (int k = 1; k < samples; ++k) {
    command.evaluate(command.duration() * k / samples, at);
    const double fraction = feedForwardFraction(model, data, scenario.controller.limits, at);
    worst = std::max(worst, fraction);
    if (fraction > 0.8 * 0.97) ++riding;
  }
  EXPECT_LE(worst, 0.8 * 1.01);
  EXPECT_GE(riding, static_cast<int>(0.97 * (samples - 1)));

  // Position, rate and acceleration are consistent (central differences).
  TrackingReference before, after;
  const double h = 1e-6;
  for (double t : {0.3, 1.7, 0.61 * command.duration(), command.duration() - 0.2}) {
    command.evaluate(t, at);
    command.evaluate(t - h, before);
    command.evaluate(t + h, after);
    EXPECT_LT(((after.position - before.position) / (2 * h) - at.rate).norm(), 1e-6 * (1 + at.rate.norm()));
    EXPECT_LT(((after.rate - before.rate) / (2 * h) - at.acceleration).norm(), 1e-6 * (1 + at.acceleration.norm()));
  }
}

// A yaw rotation of the base, arms still: Mc does not depend on yaw and E = I
// at zero roll and pitch, so g = Mc e_yaw Delta is constant and the command is
// the bang-bang of a double integrator: T = 2 / sqrt(a), a = min_i f T_i / |g_i|.
TEST(CommandShaping, ConstantInertiaGivesTheBangBangClosedForm) {
  const Model& model = paper().model;
  const ActuatorLimits& limits = paper().scenario.controller.limits;
  Data data(model);
  const int n = 3 + model.nj;
  VecX start = startOf(paper().scenario, model);
  start.head<3>().setZero();
  VecX target = start;
  target[2] = 10 * kDegree;
  VecX q(model.nq), u(model.nv);
  plantStateFromControlState(model, start, VecX::Zero(n), Vec3::Zero(), Vec3::Zero(), q, u);
  MatX Mc;
  controlMassMatrix(model, data, q, ControlModelKind::ZeroLinearMomentum, Mc);
  for (double f : {1.0, 0.5}) {
    double a = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) a = std::min(a, f * limits.torque[i] / std::abs(Mc(i, 2) * target[2]));
    CommandShaping shaping;
    shaping.enabled = true;
    shaping.torque_fraction = f;
    shaping.intervals = 40;
    const ShapedCommand command =
        ShapedCommand::build(model, data, ControlModelKind::ZeroLinearMomentum, start, target, limits, shaping);
    EXPECT_NEAR(command.duration(), 2.0 / std::sqrt(a), 1e-9 * command.duration()) << "f = " << f;
    double sigma = 0, sigma_dot = 0, sigma_dd = 0;
    command.pathParameter(0.25 * command.duration(), sigma, sigma_dot, sigma_dd);
    EXPECT_NEAR(sigma_dd, a, 1e-9 * a);
    command.pathParameter(0.75 * command.duration(), sigma, sigma_dot, sigma_dd);
    EXPECT_NEAR(sigma_dd, -a, 1e-9 * a);
    EXPECT_NEAR(sigma, 1.0 - 0.5 * a * std::pow(0.25 * command.duration(), 2), 1e-9);
  }
}

TEST(CommandShaping, DurationScalesAsOneOverTheSquareRootOfTheFraction) {
  const Model& model = paper().model;
  const Scenario& scenario = paper().scenario;
  Data data(model);
  CommandShaping shaping;
  shaping.enabled = true;
  shaping.torque_fraction = 1.0;
  const VecX start = startOf(scenario, model), target = targetOf(scenario);
  const double full =
      ShapedCommand::build(model, data, ControlModelKind::Paper, start, target, scenario.controller.limits, shaping)
          .duration();
  shaping.torque_fraction = 0.25;
  const double quarter =
      ShapedCommand::build(model, data, ControlModelKind::Paper, start, target, scenario.controller.limits, shaping)
          .duration();
  EXPECT_NEAR(quarter / full, 2.0, 1e-12);
  // The grid is a discretisation: 4 times finer changes the duration by
  // Mc's variation over an interval, well under a percent.
  shaping.torque_fraction = 1.0;
  shaping.intervals = 800;
  const double fine =
      ShapedCommand::build(model, data, ControlModelKind::Paper, start, target, scenario.controller.limits, shaping)
          .duration();
  EXPECT_NEAR(fine / full, 1.0, 5e-3);
}

TEST(CommandShaping, AStartOnTargetIsAnEmptyCommandAndBadSettingsThrow) {
  const Model& model = paper().model;
  const ActuatorLimits& limits = paper().scenario.controller.limits;
  Data data(model);
  const VecX target = targetOf(paper().scenario);
  CommandShaping shaping;
  shaping.enabled = true;
  const ShapedCommand empty =
      ShapedCommand::build(model, data, ControlModelKind::Paper, target, target, limits, shaping);
  EXPECT_EQ(empty.duration(), 0.0);
  TrackingReference at;
  empty.evaluate(1.0, at);
  EXPECT_EQ(at.position, target);

  const VecX start = startOf(paper().scenario, model);
  for (double f : {0.0, -0.5, 1.5, std::nan("")}) {
    shaping.torque_fraction = f;
    EXPECT_THROW(ShapedCommand::build(model, data, ControlModelKind::Paper, start, target, limits, shaping),
                 std::invalid_argument) << f;
  }
  shaping.torque_fraction = 0.8;
  shaping.intervals = 1;
  EXPECT_THROW(ShapedCommand::build(model, data, ControlModelKind::Paper, start, target, limits, shaping),
               std::invalid_argument);
  shaping.intervals = 200;
  ActuatorLimits no_base = limits;
  no_base.torque.head<3>().setZero();  // the attitude must move, but there is no base actuator
  EXPECT_THROW(ShapedCommand::build(model, data, ControlModelKind::Paper, start, target, no_base, shaping),
               std::invalid_argument);
  const ActuatorLimits unlimited = unlimitedActuators(3 + model.nj);
  EXPECT_THROW(ShapedCommand::build(model, data, ControlModelKind::Paper, start, target, unlimited, shaping),
               std::invalid_argument);
}

// Roll and yaw wrap: from yaw 179 deg to -179 deg the command takes the 2 deg
// the short way round, exactly as long as from 0 to 2 deg (Mc does not
// depend on yaw), and the reported error is the 2 deg.
TEST(CommandShaping, AttitudeTakesTheShortWayRound) {
  const Model& model = paper().model;
  const ActuatorLimits& limits = paper().scenario.controller.limits;
  Data data(model);
  CommandShaping shaping;
  shaping.enabled = true;
  VecX start = startOf(paper().scenario, model);
  start.head<3>() << 0.0, 0.0, 179.0 * kDegree;
  VecX target = start;
  target[2] = -179.0 * kDegree;
  const ShapedCommand wrapped =
      ShapedCommand::build(model, data, ControlModelKind::Paper, start, target, limits, shaping);
  VecX near_start = start, near_target = start;
  near_start[2] = 0.0;
  near_target[2] = 2.0 * kDegree;
  const ShapedCommand plain =
      ShapedCommand::build(model, data, ControlModelKind::Paper, near_start, near_target, limits, shaping);
  EXPECT_NEAR(wrapped.duration(), plain.duration(), 1e-9 * plain.duration());
  TrackingReference end;
  wrapped.evaluate(wrapped.duration(), end);
  EXPECT_NEAR(end.position[2], 181.0 * kDegree, 1e-12);  // the command itself is not wrapped

  Scenario scenario = paper().scenario;
  scenario.initial_state.q = VecX::Zero(model.nq);
  scenario.initial_state.q.segment<4>(3) = quaternionFromRotation(rotationFromRollPitchYaw(start.head<3>()));
  scenario.initial_state.q.tail(model.nj) = start.tail(model.nj);
  VecX setpoint = start;
  setpoint[2] = -179.0 * kDegree;
  scenario.reference = Reference::setpoint(setpoint);
  scenario.simulation.plant = PlantKind::ControlModel;
  scenario.simulation.duration = 8.0;
  scenario.controller.shaping = shaping;
  scenario.controller.gains = uniformGains(3 + model.nj, 4.0, 4.0);
  const SimulationResult result = simulate(model, scenario);
  ASSERT_EQ(result.status, SimulationResult::Status::Completed) << result.message;
  EXPECT_NEAR(result.tracking.coordinates[2].initial_error, 2.0 * kDegree, 1e-12);
  EXPECT_NEAR(result.command.duration, wrapped.duration(), 1e-12);
  EXPECT_LE(result.tracking.settling_time, wrapped.duration() + 0.05);
  EXPECT_LT(result.tracking.coordinates[2].final_error, 1e-9);
}

TEST(CommandShapingClosedLoop, AStartOnTheSetPointIsSettledFromTheStart) {
  const Model& model = paper().model;
  Scenario scenario = paper().scenario;
  scenario.reference = Reference::setpoint(startOf(scenario, model));
  scenario.controller.shaping.enabled = true;
  scenario.simulation.duration = 1.0;
  const SimulationResult result = simulate(model, scenario);
  ASSERT_EQ(result.status, SimulationResult::Status::Completed) << result.message;
  EXPECT_EQ(result.command.duration, 0.0);
  EXPECT_EQ(result.tracking.settling_time, 0.0);  // never outside the band
  EXPECT_LT(result.tracking.max_final_error, 1e-9);
}

// On the control model as plant the feed-forward is the plant's own inverse
// dynamics (up to the 5 ms freeze of Mc), so with f < 1 nothing saturates,
// the tracking error stays small, and the set-point is reached when the
// command ends: the settling time (measured from the set-point) is the
// command's duration.
TEST(CommandShapingClosedLoop, OnTheControlModelTheManoeuvreEndsWithTheCommand) {
  const Model& model = paper().model;
  Scenario scenario = paper().scenario;
  scenario.simulation.plant = PlantKind::ControlModel;
  scenario.simulation.duration = 10.0;
  scenario.controller.shaping.enabled = true;
  scenario.controller.shaping.torque_fraction = 0.8;
  scenario.controller.gains = uniformGains(3 + model.nj, 4.0, 4.0);
  const SimulationResult result = simulate(model, scenario);
  ASSERT_EQ(result.status, SimulationResult::Status::Completed) << result.message;
  ASSERT_TRUE(std::isfinite(result.command.duration));
  EXPECT_EQ(result.torques.saturated_fraction, 0.0);
  EXPECT_TRUE(result.torques.limits_respected);
  EXPECT_LE(result.tracking.settling_time, result.command.duration + 0.05);
  EXPECT_GE(result.tracking.settling_time, result.command.duration - 0.5);
  double tracking = 0.0;
  for (const HistorySample& sample : result.history)
    tracking = std::max(tracking, (sample.reference - sample.theta).cwiseAbs().maxCoeff());
  EXPECT_LT(tracking, 1e-3);

  // Errors are reported from the set-point, not from the command: at t = 0
  // the command is the start and the error is the whole manoeuvre.
  const VecX start = startOf(scenario, model), target = targetOf(scenario);
  const HistorySample& first = result.history.front();
  EXPECT_LT((first.reference - start).norm(), 1e-15);
  EXPECT_LT((first.error - (target - start)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(result.tracking.coordinates[4].initial_error, 155.24 * kDegree, 1e-12);
}

TEST(CommandShapingClosedLoop, ShapingNeedsASetPointAControlledBaseAndLimits) {
  const Model& model = paper().model;
  Scenario scenario = paper().scenario;
  scenario.controller.shaping.enabled = true;
  EXPECT_NO_THROW(validateScenario(model, scenario));
  Scenario free_base = scenario;
  free_base.controller.attitude_control = false;
  EXPECT_THROW(validateScenario(model, free_base), ScenarioError);
  Scenario unlimited = scenario;
  unlimited.controller.limits = unlimitedActuators(3 + model.nj);
  EXPECT_THROW(validateScenario(model, unlimited), ScenarioError);
  Scenario fraction = scenario;
  fraction.controller.shaping.torque_fraction = 1.2;
  EXPECT_THROW(validateScenario(model, fraction), ScenarioError);
}

}  // namespace
}  // namespace srw
