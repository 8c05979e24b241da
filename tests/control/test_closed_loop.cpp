// The closed loop: the Lyapunov proof on the control model, the closed-form
// error dynamics, and the paper's scenario on the full nonlinear plant
// (converges, limits, no chatter, conservation), with and without limits,
// tracking a trajectory, and the free-floating momentum check.
#include <gtest/gtest.h>

#include <cmath>

#include "control/control_coordinates.hpp"
#include "control/scenario.hpp"
#include "control/simulation.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/rotation.hpp"
#include "tests/support/expect_documented.hpp"

namespace srw {
namespace {

std::string scientific(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3e", value);
  return buffer;
}

const LoadedScenario& paper() {
  static const LoadedScenario loaded = loadScenarioFile(SRW_DATA_DIR "/scenarios/paper.yaml");
  return loaded;
}

// The paper's start on the control model, continuous law, no limits, with
// diagonal gains that differ per coordinate (including K = Lambda, the
// double root).
Scenario controlModelScenario(const Model& model, double duration) {
  Scenario scenario = paper().scenario;
  const int n = 3 + model.nj;
  VecX k(n), lambda(n);
  for (int i = 0; i < n; ++i) {
    k[i] = 0.6 + 0.35 * (i % 5);
    lambda[i] = (i % 3 == 0) ? k[i] : 0.5 + 0.4 * (i % 4);
  }
  scenario.controller.gains = TrackingGains{k.asDiagonal(), lambda.asDiagonal()};
  scenario.controller.period = 0.0;
  scenario.controller.limits = unlimitedActuators(n);
  scenario.simulation.plant = PlantKind::ControlModel;
  scenario.simulation.integrator = IntegratorKind::RungeKutta4;
  scenario.simulation.step = 1e-3;
  scenario.controller.model_update_interval = 1e-3;
  scenario.simulation.output_interval = 0.01;
  scenario.simulation.duration = duration;
  // Start moving, so that e_dot(0) != 0 and both modes show.
  scenario.initial_state.u.tail(model.nj) = VecX::LinSpaced(model.nj, -0.2, 0.3);
  scenario.initial_state.u.segment<3>(3) = Vec3(0.01, -0.02, 0.015);
  return scenario;
}

// Closed form of e_dd + (k + l) e_dot + k l e = 0: roots -k and -l.
double closedFormError(double k, double l, double e0, double e_dot0, double t) {
  if (std::abs(k - l) < 1e-12) return (e0 + (e_dot0 + k * e0) * t) * std::exp(-k * t);
  const double A = (e_dot0 + l * e0) / (l - k);  // coefficient of exp(-k t)
  return A * std::exp(-k * t) + (e0 - A) * std::exp(-l * t);
}

TEST(ControlModelPlant, LyapunovFunctionNeverIncreasesAndMatchesItsClosedForm) {
  const Model& model = paper().model;
  const Scenario scenario = controlModelScenario(model, 8.0);
  const SimulationResult result = simulate(model, scenario);
  ASSERT_EQ(result.status, SimulationResult::Status::Completed) << result.message;
  const VecX k = scenario.controller.gains.K.diagonal(), l = scenario.controller.gains.Lambda.diagonal();
  const HistorySample& first = result.history.front();
  const VecX s0 = -first.theta_dot + k.asDiagonal() * first.error;  // e_dot = -Theta_dot (set-point)
  double worst_relative = 0.0;
  for (std::size_t i = 1; i < result.history.size(); ++i) {
    EXPECT_LE(result.history[i].V, result.history[i - 1].V * (1.0 + 1e-12)) << "t = " << result.history[i].time;
    // s_i(t) = s_i(0) exp(-l_i t): V = 1/2 sum k_i s_i(0)^2 exp(-2 l_i t).
    const double t = result.history[i].time;
    double V = 0.0;
    for (int c = 0; c < s0.size(); ++c) V += 0.5 * k[c] * s0[c] * s0[c] * std::exp(-2.0 * l[c] * t);
    worst_relative = std::max(worst_relative, std::abs(result.history[i].V - V) / V);
  }
  EXPECT_LT(worst_relative, 1e-9);
  EXPECT_EQ(result.lyapunov.increasing_steps, 0);
  RecordProperty("V_closed_form_worst_relative_deviation", scientific(worst_relative));
}

TEST(ControlModelPlant, ErrorFollowsTheSecondOrderClosedForm) {
  const Model& model = paper().model;
  const Scenario scenario = controlModelScenario(model, 8.0);
  const SimulationResult result = simulate(model, scenario);
  ASSERT_EQ(result.status, SimulationResult::Status::Completed) << result.message;
  const VecX k = scenario.controller.gains.K.diagonal(), l = scenario.controller.gains.Lambda.diagonal();
  const VecX e0 = result.history.front().error, e_dot0 = -result.history.front().theta_dot;
  double worst = 0.0;
  for (const HistorySample& sample : result.history)
    for (int c = 0; c < e0.size(); ++c)
      worst = std::max(worst, std::abs(sample.error[c] - closedFormError(k[c], l[c], e0[c], e_dot0[c], sample.time)));
  EXPECT_LT(worst, 1e-9);  // of errors up to 2.7 rad
  RecordProperty("closed_form_worst_error_rad", scientific(worst));
}

// Started on the reference, the control model tracks the trajectory with no
// error at all: the feed-forward Mc Theta_d_dd is exact there and the
// interpolated reference is C2.
TEST(ControlModelPlant, StartedOnTheTrajectoryStaysOnIt) {
  LoadedScenario loaded = loadScenarioFile(SRW_DATA_DIR "/scenarios/deploy_arms.yaml");
  Scenario& scenario = loaded.scenario;
  scenario.simulation.plant = PlantKind::ControlModel;
  scenario.controller.period = 0.0;
  scenario.simulation.step = 2e-3;
  scenario.controller.model_update_interval = 2e-3;
  scenario.simulation.duration = 14.0;
  const SimulationResult result = simulate(loaded.model, scenario);
  ASSERT_EQ(result.status, SimulationResult::Status::Completed) << result.message;
  double worst = 0.0;
  for (const CoordinateSummary& c : result.tracking.coordinates) worst = std::max(worst, c.peak_error);
  EXPECT_LT(worst, 1e-9);
  // The reference did move: the arms deploy by up to 55 deg.
  double moved = 0.0;
  for (int i = 3; i < result.history.back().theta.size(); ++i)
    moved = std::max(moved, std::abs(result.history.back().theta[i] - result.history.front().theta[i]));
  EXPECT_GT(moved, 0.9);
}

// The paper's section 3 on the full nonlinear plant under its torque limits.
TEST(PaperScenario, ConvergesBelowOneNanoradianWithinTheLimitsWithoutChatter) {
  const SimulationResult result = simulate(paper().model, paper().scenario);
  ASSERT_EQ(result.status, SimulationResult::Status::Completed) << result.message;
  EXPECT_TRUE(result.tracking.converged);
  EXPECT_LT(result.tracking.max_final_error, 1e-9);
  EXPECT_TRUE(result.torques.limits_respected);
  bool any_saturated = false;
  for (const ActuatorSummary& a : result.torques.actuators) {
    EXPECT_LE(a.peak_applied, a.limit) << a.name;
    any_saturated = any_saturated || a.saturated_fraction > 0.0;
    // Chatter would flip the sign every few periods (thousands of changes);
    // a smooth transient changes sign at most a couple of times.
    EXPECT_LE(a.sign_changes, 3) << a.name;
  }
  EXPECT_TRUE(any_saturated) << "the limits should be active in the paper's scenario";
  for (const HistorySample& sample : result.history)
    for (int i = 0; i < sample.applied.size(); ++i)
      ASSERT_LE(std::abs(sample.applied[i]), paper().scenario.controller.limits.torque[i]);
  // No force on the base: linear momentum stays zero; angular momentum
  // changes exactly by the base torque's impulse.
  EXPECT_LT(result.momentum.linear_drift, 1e-6);           // kg m/s (3810 kg moving at ~0.05 m/s)
  EXPECT_LT(result.momentum.angular_balance_drift, 1e-6);  // kg m^2/s (impulse ~ 100 kg m^2/s)
  // The figures README.md and control/README.md quote for this run.
  using namespace documented;
  EXPECT_TRUE(sameTime(result.tracking.settling_time, kPaperSettling_s));
  EXPECT_TRUE(sameTime(result.tracking.precision_time, kPaperPrecisionFrom_s));
  // V non-increasing at every control instant, saturation and all.
  EXPECT_EQ(result.lyapunov.increasing_steps, 0);
  // The step asks for what no actuator has at t = 0.
  const VecX& first = result.history.front().commanded;
  EXPECT_TRUE(sameRelative(first.head<3>().cwiseAbs().maxCoeff(), kPaperInitialBaseTorque_Nm));
  EXPECT_TRUE(sameRelative(first.tail(first.size() - 3).cwiseAbs().maxCoeff(), kPaperInitialJointTorque_Nm));
  RecordProperty("sign_changes", result.torques.sign_changes);
  RecordProperty("V_max_relative_increase", scientific(result.lyapunov.max_relative_increase));
}

// The paper's third conclusion: the law works unsaturated too.
TEST(PaperScenario, ConvergesWithTheLimitsRemoved) {
  const LoadedScenario unlimited = loadScenarioFile(SRW_DATA_DIR "/scenarios/paper_unlimited.yaml");
  const SimulationResult result = simulate(unlimited.model, unlimited.scenario);
  ASSERT_EQ(result.status, SimulationResult::Status::Completed) << result.message;
  EXPECT_TRUE(result.tracking.converged);
  EXPECT_LT(result.tracking.max_final_error, 1e-9);
  EXPECT_EQ(result.torques.saturated_fraction, 0.0);
  // A different regime: it uses more than the paper's limits allow.
  const VecX& limits = paper().scenario.controller.limits.torque;
  bool beyond = false;
  for (int i = 0; i < limits.size(); ++i) beyond = beyond || result.torques.actuators[i].peak_applied > limits[i];
  EXPECT_TRUE(beyond);
  for (const ActuatorSummary& a : result.torques.actuators) EXPECT_LE(a.sign_changes, 3) << a.name;
}

TEST(PaperScenario, AlternativeModelIntegratorAndUpdateIntervalAgree) {
  Scenario base = paper().scenario;
  base.simulation.duration = 6.0;
  const SimulationResult reference = simulate(paper().model, base);
  auto final_theta = [](const SimulationResult& r) { return r.history.back().theta; };

  Scenario dormand_prince = base;
  dormand_prince.simulation.integrator = IntegratorKind::DormandPrince;
  dormand_prince.simulation.adaptive.relative_tolerance = 1e-10;
  dormand_prince.simulation.adaptive.absolute_tolerance = 1e-12;
  const SimulationResult adaptive = simulate(paper().model, dormand_prince);
  ASSERT_EQ(adaptive.status, SimulationResult::Status::Completed);
  // Same zero-order hold, two integrators: RK4's error at h = 5 ms only.
  EXPECT_LT((final_theta(adaptive) - final_theta(reference)).cwiseAbs().maxCoeff(), 1e-7);

  Scenario frozen = base;
  frozen.controller.model_update_interval = 0.1;  // Mc frozen for 20 periods
  const SimulationResult slow_updates = simulate(paper().model, frozen);
  EXPECT_EQ(slow_updates.cost.model_updates, 61);
  EXPECT_EQ(reference.cost.model_updates, 1201);
  EXPECT_LT(slow_updates.tracking.max_final_error, 2.0 * reference.tracking.max_final_error + 1e-6);

  Scenario reduced = paper().scenario;
  reduced.controller.model_kind = ControlModelKind::ZeroLinearMomentum;
  const SimulationResult schur = simulate(paper().model, reduced);
  EXPECT_TRUE(schur.tracking.converged);
  EXPECT_TRUE(schur.torques.limits_respected);
}

TEST(TrajectoryTracking, TracksTheSmoothDeploymentWithBoundedError) {
  const LoadedScenario loaded = loadScenarioFile(SRW_DATA_DIR "/scenarios/deploy_arms.yaml");
  const SimulationResult result = simulate(loaded.model, loaded.scenario);
  ASSERT_EQ(result.status, SimulationResult::Status::Completed) << result.message;
  double worst = 0.0;
  for (const CoordinateSummary& c : result.tracking.coordinates) worst = std::max(worst, c.peak_error);
  // The law neglects the nonlinear terms; on the light wrist links they
  // leave a few hundredths of a radian during a 12 s deployment of up to 55 deg.
  EXPECT_LT(worst, 0.06);
  EXPECT_LT(result.tracking.max_final_error, 1e-9);  // 18 s after the reference stopped
  EXPECT_TRUE(result.torques.limits_respected);
  RecordProperty("peak_tracking_error_rad", scientific(worst));
}

// The base's angular velocity that momentum conservation prescribes for the
// joint motion (zero momentum: M_base,base u_base + M_base,joints q_dot = 0).
Vec3 baseRateFromMomentumConservation(const Model& model, Data& data, const VecX& q, const VecX& q_dot) {
  const MatX& M = massMatrix(model, data, q);
  const VecX u_base = -M.topLeftCorner<6, 6>().ldlt().solve(M.topRightCorner(6, model.nj) * q_dot);
  return u_base.tail<3>();
}

// Base torque forced to zero: no external force or torque, so the momenta
// stay zero and the base attitude drift is the one momentum conservation
// dictates: checked pointwise (the base rate) and integrated (the attitude,
// from the recorded joint motion alone).
TEST(FreeFloating, AttitudeDriftMatchesMomentumConservation) {
  LoadedScenario loaded = loadScenarioFile(SRW_DATA_DIR "/scenarios/free_floating.yaml");
  Scenario& scenario = loaded.scenario;
  const Model& model = loaded.model;
  scenario.simulation.duration = 14.0;
  scenario.simulation.output_interval = scenario.controller.period;
  const SimulationResult result = simulate(model, scenario);
  ASSERT_EQ(result.status, SimulationResult::Status::Completed) << result.message;
  Data data(model);
  const int nj = model.nj;
  double worst_rate = 0.0, rate_scale = 0.0;
  for (const HistorySample& sample : result.history) {
    ASSERT_EQ(sample.applied.head<3>(), Vec3::Zero());
    EXPECT_LT(sample.linear_momentum.norm(), 1e-9);
    EXPECT_LT(sample.angular_momentum.norm(), 1e-9);
    VecX q(model.nq), u(model.nv);
    plantStateFromControlState(model, sample.theta, sample.theta_dot, Vec3::Zero(), Vec3::Zero(), q, u);
    const Vec3 predicted = baseRateFromMomentumConservation(model, data, q, sample.theta_dot.tail(nj));
    worst_rate = std::max(worst_rate, (predicted - u.segment<3>(3)).norm());
    rate_scale = std::max(rate_scale, predicted.norm());
  }
  EXPECT_LT(worst_rate, 1e-9 * std::max(1.0, rate_scale / 1e-3));

  // Integrate the attitude from the joint motion alone: quaternion RK4 with
  // the prescribed base rate, joints interpolated (cubic Hermite) between
  // the recorded samples.
  const std::vector<HistorySample>& h = result.history;
  auto joints_at = [&](std::size_t k, double fraction, VecX& position, VecX& rate) {
    const double dt = h[k + 1].time - h[k].time, s = fraction;
    const VecX& p0 = h[k].theta.tail(nj);
    const VecX& p1 = h[k + 1].theta.tail(nj);
    const VecX& v0 = h[k].theta_dot.tail(nj);
    const VecX& v1 = h[k + 1].theta_dot.tail(nj);
    position = (2 * s * s * s - 3 * s * s + 1) * p0 + (s * s * s - 2 * s * s + s) * dt * v0 +
               (-2 * s * s * s + 3 * s * s) * p1 + (s * s * s - s * s) * dt * v1;
    rate = ((6 * s * s - 6 * s) * p0 + (3 * s * s - 4 * s + 1) * dt * v0 + (-6 * s * s + 6 * s) * p1 +
            (3 * s * s - 2 * s) * dt * v1) / dt;
  };
  VecX q = neutralConfiguration(model), u = VecX::Zero(model.nv);
  q.segment<4>(3) = quaternionFromRotation(rotationFromRollPitchYaw(h.front().theta.head<3>()));
  auto quaternion_rate = [&](const Eigen::Vector4d& quaternion, std::size_t k, double fraction) {
    VecX position, rate;
    joints_at(k, fraction, position, rate);
    VecX q_stage = q;
    q_stage.segment<4>(3) = quaternion.normalized();
    q_stage.tail(nj) = position;
    VecX u_stage = VecX::Zero(model.nv), q_dot(model.nq);
    u_stage.segment<3>(3) = baseRateFromMomentumConservation(model, data, q_stage, rate);
    configurationRate(model, q_stage, u_stage, q_dot);
    return Eigen::Vector4d(q_dot.segment<4>(3));
  };
  Eigen::Vector4d quaternion = q.segment<4>(3);
  for (std::size_t k = 0; k + 1 < h.size(); ++k) {
    const double dt = h[k + 1].time - h[k].time;
    const Eigen::Vector4d k1 = quaternion_rate(quaternion, k, 0.0);
    const Eigen::Vector4d k2 = quaternion_rate(quaternion + 0.5 * dt * k1, k, 0.5);
    const Eigen::Vector4d k3 = quaternion_rate(quaternion + 0.5 * dt * k2, k, 0.5);
    const Eigen::Vector4d k4 = quaternion_rate(quaternion + dt * k3, k, 1.0);
    quaternion += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    quaternion.normalize();
  }
  q.segment<4>(3) = quaternion;
  const Vec3 predicted_rpy = rollPitchYawFromRotation(baseRotation(q));
  const Vec3 simulated_rpy = h.back().theta.head<3>();
  const double drift = (simulated_rpy - h.front().theta.head<3>()).cwiseAbs().maxCoeff();
  EXPECT_GT(drift, 5e-3);  // the arms do turn the free base (here by ~0.6 deg)
  EXPECT_LT((predicted_rpy - simulated_rpy).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, drift / 1e-2));
  RecordProperty("attitude_drift_rad", scientific(drift));
  RecordProperty("attitude_prediction_error_rad", scientific((predicted_rpy - simulated_rpy).cwiseAbs().maxCoeff()));
  // The joints are still controlled.
  EXPECT_LT(result.tracking.max_final_joint_error, 1e-3);
}

TEST(Executor, AttitudeSingularityIsAStatusNotACrash) {
  Scenario scenario = paper().scenario;
  scenario.simulation.duration = 1.0;
  scenario.initial_state.q.segment<4>(3) =
      quaternionFromRotation(rotationFromRollPitchYaw(Vec3(0.0, 3.14159265358979323846 / 2, 0.0)));
  const SimulationResult result = simulate(paper().model, scenario);
  EXPECT_EQ(result.status, SimulationResult::Status::AttitudeSingular);
  EXPECT_FALSE(result.tracking.converged);
  EXPECT_NE(result.message.find("pitch"), std::string::npos);
}

TEST(Executor, SummaryWithoutHistoryIsTheSame) {
  Scenario scenario = paper().scenario;
  scenario.simulation.duration = 2.0;
  RunOptions options;
  options.record_history = false;
  const SimulationResult without = simulate(paper().model, scenario, options);
  const SimulationResult with = simulate(paper().model, scenario);
  EXPECT_TRUE(without.history.empty());
  EXPECT_EQ(with.history.size(), 201u);
  EXPECT_EQ(without.tracking.max_final_error, with.tracking.max_final_error);
  EXPECT_EQ(without.torques.sign_changes, with.torques.sign_changes);
  EXPECT_EQ(without.lyapunov.final_value, with.lyapunov.final_value);
}

TEST(Executor, RejectsAnInvalidScenario) {
  Scenario scenario = paper().scenario;
  scenario.simulation.duration = 0.0;
  EXPECT_THROW(simulate(paper().model, scenario), ScenarioError);
  scenario = paper().scenario;
  scenario.controller.limits.torque[5] = -1.0;
  EXPECT_THROW(simulate(paper().model, scenario), ScenarioError);
  scenario = paper().scenario;
  scenario.controller.period = 0.0;
  scenario.controller.limits.rate.setConstant(10.0);  // rate limits need a period
  EXPECT_THROW(simulate(paper().model, scenario), ScenarioError);
}

// The tuner switches the momentum bookkeeping off: the run itself must not
// change (the bookkeeping only reads the state), and what it would have
// reported is absent rather than zero.
TEST(Executor, SkippingTheConservationBookkeepingChangesNothingButItsFigures) {
  Scenario scenario = paper().scenario;
  scenario.simulation.duration = 4.0;
  RunOptions with, without;
  without.conservation_checks = false;
  const SimulationResult a = simulate(paper().model, scenario, with);
  const SimulationResult b = simulate(paper().model, scenario, without);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t k = 0; k < a.history.size(); ++k) {
    EXPECT_EQ(a.history[k].theta, b.history[k].theta);
    EXPECT_EQ(a.history[k].applied, b.history[k].applied);
  }
  EXPECT_EQ(a.tracking.max_final_error, b.tracking.max_final_error);
  EXPECT_TRUE(std::isfinite(a.momentum.linear_drift));
  EXPECT_TRUE(std::isnan(b.momentum.linear_drift));
  EXPECT_TRUE(std::isnan(b.momentum.angular_balance_drift));
  EXPECT_TRUE(std::isnan(b.history.back().kinetic_energy));
  EXPECT_TRUE(std::isnan(b.history.back().linear_momentum[0]));
}

}  // namespace
}  // namespace srw
