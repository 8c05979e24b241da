// The physical limit: the per-axis bound against closed forms and
// independent computations, its momentum argument checked on runs of the
// full nonlinear plant, and the time-optimal transcription (Ipopt) on a small
// robot: feasible between its nodes and no faster than the bound allows.
#include <gtest/gtest.h>

#include <cmath>

#include "control/control_coordinates.hpp"
#include "control/scenario.hpp"
#include "control/simulation.hpp"
#include "control/tuning/settling_bound.hpp"
#include "control/tuning/time_optimal.hpp"
#include "core/kinematics.hpp"
#include "core/robot_file.hpp"
#include "core/rotation.hpp"
#include "tests/support/expect_documented.hpp"
#include "tests/support/wall_time.hpp"

namespace srw {
namespace {

using namespace documented;

constexpr double kDegree = M_PI / 180.0;

const LoadedScenario& paper() {
  static const LoadedScenario loaded = loadScenarioFile(SRW_DATA_DIR "/scenarios/paper.yaml");
  return loaded;
}

// The minimum time of the double integrator x'' = u, |u| <= F, from rest over
// distance D to a final speed <= v_f, by bisection on the switching time of
// accelerate-then-brake (an independent computation).
double bruteForceTime(double D, double F, double v_f) {
  // Accelerate for t1, brake for t2 to speed max(v_f, 0): distance covered.
  double low = 0.0, high = 2.0 * std::sqrt(D / F) + v_f / F + 10.0;
  for (int i = 0; i < 200; ++i) {
    const double t1 = 0.5 * (low + high);
    const double peak = F * t1;
    const double end_speed = std::min(peak, v_f);
    const double t2 = (peak - end_speed) / F;
    const double distance = 0.5 * F * t1 * t1 + peak * t2 - 0.5 * F * t2 * t2;
    (distance < D ? low : high) = t1;
  }
  const double t1 = 0.5 * (low + high), peak = F * t1;
  return t1 + (peak - std::min(peak, v_f)) / F;
}

TEST(DoubleIntegrator, MatchesTheBangBangClosedFormAndABruteForceSearch) {
  EXPECT_NEAR(doubleIntegratorTime(0.05236 * 6100.0, 100.0), 2.0 * std::sqrt(0.05236 * 6100.0 / 100.0), 1e-12);
  EXPECT_NEAR(doubleIntegratorTime(2.0, 50.0), 0.4, 1e-12);  // 2 sqrt(2 / 50)
  for (double v_f : {0.0, 1.0, 5.0, 13.0, 40.0}) {
    SCOPED_TRACE(v_f);
    EXPECT_NEAR(doubleIntegratorTime(7.0, 3.0, v_f), bruteForceTime(7.0, 3.0, v_f), 1e-9);
  }
  EXPECT_EQ(doubleIntegratorTime(-1.0, 3.0), 0.0);
  EXPECT_EQ(doubleIntegratorTime(1.0, INFINITY), 0.0);
  EXPECT_EQ(doubleIntegratorTime(1.0, 0.0), INFINITY);
}

// The locked robot's inertia about the system centre of mass, in base axes,
// from the bodies directly (independent of the control model code).
Mat3 lockedInertiaAboutCenterOfMass(const Model& model, const VecX& q) {
  Data data(model);
  forwardKinematics(model, data, q);
  const Vec3 com = centerOfMass(model, data);
  Mat3 I = Mat3::Zero();
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    const Body& body = model.bodies[b];
    const Mat3& R = data.R_IL[b];
    const Vec3 r = data.p_ICm[b] - com;
    I += R * body.I_Cm_L * R.transpose() + body.mass * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());
  }
  const Mat3 R_IB = data.R_IL[0];
  return R_IB.transpose() * I * R_IB;
}

TEST(PerAxisBound, APureBasePitchStepIsTheBangBangTimeOnTheLockedInertia) {
  // Arms held at their targets (straight), the base pitched by 3 deg: only
  // the pitch moves, so D = I_yy d with I_yy the whole robot's inertia about
  // its centre of mass, and the band (made negligible here) gives no slack.
  const Model& model = paper().model;
  Scenario scenario = paper().scenario;
  scenario.initial_state.q = neutralConfiguration(model);
  scenario.initial_state.q.segment<4>(3) = quaternionFromRotation(rotationFromRollPitchYaw(Vec3(0.0, 3.0 * kDegree, 0.0)));
  scenario.analysis.settling_band = 1e-18;  // the band's slack goes as its square root
  const SettlingBound bound = perAxisSettlingBound(model, scenario);
  ASSERT_TRUE(bound.available) << bound.reason;
  const double I_yy = lockedInertiaAboutCenterOfMass(model, neutralConfiguration(model))(1, 1);
  const double expected = 2.0 * std::sqrt(3.0 * kDegree * I_yy / 100.0);
  EXPECT_NEAR(bound.axes[1].time, expected, 1e-6 * expected);
  EXPECT_NEAR(bound.axes[1].effective_inertia, I_yy, 1e-6 * I_yy);
  EXPECT_EQ(bound.limiting_axis, 1);
  // The orientation: about 6100 kg m^2, at least about 3.6 s.
  EXPECT_GT(I_yy, 5876.0);  // more than the base alone
  EXPECT_GT(bound.time, 3.5);
  EXPECT_TRUE(sameTime(bound.time, kPurePitchStep_s));  // control/tuning/README.md
  RecordProperty("pitch_only_bound_s", std::to_string(bound.time));
  RecordProperty("locked_inertia_yy_kg_m2", std::to_string(I_yy));
}

TEST(PerAxisBound, ThePaperManoeuvreIsLimitedByTheBigJointsAndTheBasePitch) {
  const SettlingBound bound = perAxisSettlingBound(paper().model, paper().scenario);
  ASSERT_TRUE(bound.available) << bound.reason;
  ASSERT_EQ(bound.axes.size(), 24u);
  // Each axis: its own bang-bang time, the largest is the bound.
  double largest = 0.0;
  for (const AxisSettlingBound& axis : bound.axes) {
    EXPECT_GE(axis.time, 0.0);
    largest = std::max(largest, axis.time);
  }
  EXPECT_EQ(bound.time, largest);
  const std::string limiting = bound.axes[bound.limiting_axis].name;
  EXPECT_NE(limiting.find("link2"), std::string::npos) << limiting;
  // Base pitch (3 deg on ~6600 kg m^2 with the arms' share, 100 N m): the
  // rest-to-rest time to the exact target is 2 sqrt(D / F) ~ 3.65 s; the band
  // lets it enter 1 mrad early and brake inside, hence a little less.
  const AxisSettlingBound& pitch = bound.axes[1];
  EXPECT_NEAR(pitch.distance, 3.0 * kDegree, 1e-12);
  EXPECT_GT(pitch.time, 2.9);
  EXPECT_LT(pitch.time, 2.0 * std::sqrt(pitch.momentum_distance / pitch.force_limit));
  // The figures control/tuning/README.md and README.md quote.
  const AxisSettlingBound& limiting_axis = bound.axes[bound.limiting_axis];
  EXPECT_EQ(limiting, "arm2/link2");
  EXPECT_TRUE(sameTime(bound.time, kPerAxisFigure_s));
  EXPECT_TRUE(sameRelative(limiting_axis.momentum_distance, kPerAxisMomentumDistance));
  EXPECT_NEAR(limiting_axis.distance, 155.24 * kDegree, 1e-12);
  EXPECT_EQ(bound.base_time, pitch.time);
  EXPECT_TRUE(sameTime(pitch.time, kBaseAxesBound_s));
  EXPECT_TRUE(sameRelative(pitch.momentum_distance, kPitchMomentumDistance));
  EXPECT_TRUE(sameTime(2.0 * std::sqrt(pitch.momentum_distance / pitch.force_limit), kPitchRestToRest_s));
  EXPECT_TRUE(sameRelative(kTunedSettling_s / bound.time, kTunedOverPerAxis));
  EXPECT_TRUE(sameRelative(kTunedSettling_s / pitch.time, kTunedOverBaseAxes));
  RecordProperty("per_axis_bound_s", std::to_string(bound.time));
  RecordProperty("per_axis_limiting", limiting);
  RecordProperty("base_pitch_bound_s", std::to_string(pitch.time));
}

TEST(PerAxisBound, NotAvailableForATrajectoryOrAMovingStart) {
  Scenario moving = paper().scenario;
  moving.initial_state.u[4] = 0.01;
  EXPECT_FALSE(perAxisSettlingBound(paper().model, moving).available);
  const LoadedScenario deploy = loadScenarioFile(SRW_DATA_DIR "/scenarios/deploy_arms.yaml");
  const SettlingBound bound = perAxisSettlingBound(deploy.model, deploy.scenario);
  EXPECT_FALSE(bound.available);
  EXPECT_NE(bound.reason.find("trajectory"), std::string::npos);
}

// The argument behind the bound, on the full nonlinear plant: over [0, T]
// from rest, integral (T - t) Tc_i dt = D_i (the line integral of row i of Mc
// along the path actually taken) for the base attitude (the angular momentum
// balance: joint torques are internal), and that path's D is the straight
// path's. Checked on the default gains' run and on the tuned gains' (faster,
// closer to the bound; with and without command shaping), which all settle
// no sooner than the bound.
class MomentumBalance : public ::testing::TestWithParam<const char*> {};

TEST_P(MomentumBalance, TheBaseTorqueSuppliesTheMomentumDistanceOfTheActualPath) {
  const Model& model = paper().model;
  Scenario scenario = paper().scenario;
  if (std::string(GetParam()) != "default") {
    const GainsFile file = loadGainsFile(model, GetParam());
    scenario.controller.gains = file.gains;
    if (file.shaping) scenario.controller.shaping = *file.shaping;
  }
  scenario.simulation.duration = 20.0;
  scenario.simulation.output_interval = scenario.controller.period;
  const SimulationResult run = simulate(model, scenario);
  ASSERT_EQ(run.status, SimulationResult::Status::Completed);
  const int n = 3 + model.nj;
  std::vector<VecX> path;
  for (const HistorySample& sample : run.history) path.push_back(sample.theta);
  const VecX D_path = pathIntegral(model, ControlModelKind::ZeroLinearMomentum, path);
  const double T = run.history.back().time;
  VecX impulse_moment = VecX::Zero(n);  // integral (T - t) Tc dt, Tc held over each period
  for (std::size_t k = 0; k + 1 < run.history.size(); ++k) {
    const HistorySample& s = run.history[k];
    const double dt = run.history[k + 1].time - s.time;
    VecX Tc(n);
    controlTorqueFromActuatorTorques(s.theta.head<3>(), s.applied, Tc);
    impulse_moment += (T - s.time - 0.5 * dt) * dt * Tc;
  }
  const SettlingBound bound = perAxisSettlingBound(model, scenario);
  // control/tuning/README.md: within 1 % (roll, yaw) and 8 % (pitch); the
  // actual path's D within 3 % of the straight path's.
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(bound.axes[i].name);
    const double balance = i == 1 ? kMomentumBalancePitch : kMomentumBalanceRollYaw;
    EXPECT_NEAR(impulse_moment[i], D_path[i], balance * std::abs(D_path[i]));
    EXPECT_NEAR(std::abs(D_path[i]), bound.axes[i].momentum_distance,
                kPathMomentumDistance * bound.axes[i].momentum_distance);
  }
  for (int i = 0; i < n; ++i)
    EXPECT_GE(run.tracking.coordinates[i].settling_time, bound.axes[i].time) << bound.axes[i].name;
  EXPECT_GE(run.tracking.settling_time, bound.time);
}

INSTANTIATE_TEST_SUITE_P(PaperRuns, MomentumBalance,
                         ::testing::Values("default", SRW_DATA_DIR "/tuning/paper_lambda_gains.yaml",
                                           SRW_DATA_DIR "/tuning/paper_shaped_gains.yaml"));

// A small robot (one 4-joint arm): the transcription converges quickly.
LoadedScenario smallScenario() {
  LoadedScenario loaded{loadRobotFile(SRW_TEST_DATA_DIR "/robots/one_arm.yaml"), paper().scenario};
  const Model& model = loaded.model;
  Scenario& s = loaded.scenario;
  const int n = 3 + model.nj;
  s.initial_state.q = neutralConfiguration(model);
  s.initial_state.q.segment<4>(3) = quaternionFromRotation(rotationFromRollPitchYaw(Vec3(1.0, 2.0, -1.5) * kDegree));
  s.initial_state.q.tail(model.nj) << 0.6, -0.8, 1.0, 0.3;
  s.initial_state.u = VecX::Zero(model.nv);
  s.reference = Reference::setpoint(VecX::Zero(n));
  s.controller.gains = uniformGains(n, 1.5);
  s.controller.limits = unlimitedActuators(n);
  s.controller.limits.torque << 20.0, 20.0, 20.0, 10.0, 10.0, 10.0, 5.0;
  return loaded;
}

TEST(TimeOptimal, OnASmallRobotTheManoeuvreHoldsBetweenTheNodes) {
  const LoadedScenario loaded = smallScenario();
  const Model& model = loaded.model;
  TimeOptimalOptions options;
  options.nodes = 128;  // fine enough that the limits hold between the nodes to a few percent
  options.max_wall_time = testing::wallTimeBudget(120.0);
  const TimeOptimalResult optimal = timeOptimalManeuver(model, loaded.scenario, options);
  ASSERT_TRUE(optimal.attempted) << optimal.status;
  ASSERT_FALSE(optimal.positions.empty()) << optimal.status;
  RecordProperty("ipopt_status", optimal.status);
  RecordProperty("time_s", std::to_string(optimal.time));
  EXPECT_TRUE(optimal.solved) << optimal.status;
  EXPECT_LT(optimal.torque_violation, 1e-4);
  // The boundary conditions: from the start at rest, to the band at rest.
  const int n = 3 + model.nj;
  VecX theta0(n);
  controlCoordinates(model, loaded.scenario.initial_state.q, theta0);
  EXPECT_LT((optimal.theta.front() - theta0).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(optimal.theta.back().cwiseAbs().maxCoeff(), loaded.scenario.analysis.settling_band + 1e-6);
  EXPECT_LT(optimal.rates.back().head(n).cwiseAbs().maxCoeff(), 1e-6);
  // Between the nodes the exact forces stay near the limits (a few percent
  // with 128 intervals; 16 give 70 %) and the base force at zero.
  const TimeOptimalCheck check = checkTimeOptimal(model, loaded.scenario, optimal);
  RecordProperty("max_torque_ratio_between_nodes", std::to_string(check.max_torque_ratio));
  EXPECT_TRUE(sameRelative(check.max_torque_ratio, kSmallRobotTorqueRatioBetweenNodes));
  EXPECT_TRUE(sameTime(optimal.time, kSmallRobotTimeOptimal_s));
  EXPECT_LT(check.max_base_force, 1e-6);    // no force on the base, by construction
  // A feasible manoeuvre of the plant does not beat the base axes' momentum
  // bound. (It does beat the joints' straight-path estimate: the shoulder's
  // 2.29 s; settling_bound.hpp says why that one is no bound.)
  const SettlingBound bound = perAxisSettlingBound(model, loaded.scenario);
  double base_bound = 0.0;
  for (int i = 0; i < 3; ++i) base_bound = std::max(base_bound, bound.axes[i].time);
  EXPECT_GE(optimal.time, 0.95 * base_bound);
  EXPECT_TRUE(sameTime(bound.time, kSmallRobotShoulderFigure_s));
  EXPECT_LT(optimal.time, bound.time);
  RecordProperty("per_axis_estimate_s", std::to_string(bound.time));
  RecordProperty("base_axes_bound_s", std::to_string(base_bound));
}

TEST(TimeOptimal, NotAttemptedWithoutTorqueLimitsOrForATrajectory) {
  Scenario unlimited = paper().scenario;
  unlimited.controller.limits = unlimitedActuators(3 + paper().model.nj);
  EXPECT_FALSE(timeOptimalManeuver(paper().model, unlimited).attempted);
  const LoadedScenario deploy = loadScenarioFile(SRW_DATA_DIR "/scenarios/deploy_arms.yaml");
  EXPECT_FALSE(timeOptimalManeuver(deploy.model, deploy.scenario).attempted);
}

}  // namespace
}  // namespace srw
