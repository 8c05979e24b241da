// The capture pipeline on the shipped targets and on the test cases: each
// result is checked independently of the planner's own figures: the base's
// motion by integrating core's forward dynamics with the planned joints
// driven, the clearance by the collision library's sampled and continuous
// checks at that base pose, the tools against their grasp frames by core's
// kinematics, torques by core's inverse dynamics.
#include <gtest/gtest.h>

#include <map>

#include "collision/target_file.hpp"
#include "collision/trajectory_clearance.hpp"
#include "core/dynamics.hpp"
#include "core/joint_trajectory.hpp"
#include "core/free_floating.hpp"
#include "core/kinematics.hpp"
#include "core/robot_file.hpp"
#include "core/rotation.hpp"
#include "core/state_file.hpp"
#include "planning/capture_planner.hpp"
#include "planning/so3.hpp"
#include "tests/support/capture_battery.hpp"
#include "tests/support/driven_motion.hpp"
#include "tests/support/reference_robot.hpp"
#include "tests/support/wall_time.hpp"

namespace srw {
namespace {

const Model& robot() { return testing::referenceRobot(); }
const RobotState& stowed() { return testing::stowedState(); }

struct Planned {
  CaptureTarget target;
  CapturePlan plan;
};

// Plans are cached per (file, mode): several tests look at the same plan.
const Planned& planFor(const std::string& file, BaseMode mode = BaseMode::Free, unsigned seed = 1) {
  static std::map<std::string, std::unique_ptr<Planned>> cache;
  const std::string key = file + (mode == BaseMode::Free ? "/free/" : "/held/") + std::to_string(seed);
  auto& slot = cache[key];
  if (!slot) {
    slot = std::make_unique<Planned>();
    slot->target = loadCaptureTarget(robot(), file);
    CapturePlannerOptions options;
    options.base_mode = mode;
    options.seed = seed;
    options.time_budget = testing::wallTimeBudget(60.0);  // generous: the tests check outcomes, the benchmark times them
    slot->plan = planCapture(robot(), slot->target, stowed(), options);
  }
  return *slot;
}

// The base driven by the planned joints (tests/support/driven_motion.hpp);
// full configurations at `times`.
std::vector<VecX> drivenMotion(const JointPath& path, bool base_held, const std::vector<double>& times) {
  std::vector<VecX> q;
  for (const testing::DrivenState& s : testing::drivenMotion(robot(), stowed().q, path, base_held, times))
    q.push_back(s.q);
  return q;
}

std::vector<double> sampleTimes(const JointPath& path, int per_interval = 6) {
  const std::vector<double> knots = path.knotTimes();
  std::vector<double> times;
  for (std::size_t i = 0; i + 1 < knots.size(); ++i)
    for (int k = 0; k < per_interval; ++k) times.push_back(knots[i] + (knots[i + 1] - knots[i]) * k / per_interval);
  times.push_back(knots.back());
  return times;
}

double finalDrift(const JointPath& path) {
  const std::vector<VecX> q = drivenMotion(path, false, {path.duration()});
  return so3::log(baseRotation(stowed().q).transpose() * baseRotation(q.back())).norm();
}

// Independent checks of a successful plan.
void expectValidCapture(const Planned& p, BaseMode mode, double margin = 0.02) {
  const Model& model = robot();
  const CapturePlan& plan = p.plan;
  ASSERT_EQ(plan.status, PlanStatus::Success) << plan.message;
  ASSERT_TRUE(plan.trajectory);
  const JointPath& path = *plan.trajectory;
  const std::vector<double> times = sampleTimes(path);
  const std::vector<VecX> q = drivenMotion(path, mode == BaseMode::Held, times);

  // Tools on their handles at the end (base pose from the dynamics).
  Data data(model);
  forwardKinematics(model, data, q.back());
  for (const Handle& h : p.target.handles) {
    const Eigen::Isometry3d X = toolPose(model, data, h.arm), G = p.target.graspPose(h);
    EXPECT_LT((X.translation() - G.translation()).norm(), 1e-4) << model.arms[h.arm].name;
    EXPECT_LT(so3::log(X.linear().transpose() * G.linear()).norm(), 1e-3 * M_PI / 180.0) << model.arms[h.arm].name;
  }
  // Clear by the margin: the full model up to the pre-grasp, after it the
  // tools may touch the target (sampled and continuous checks).
  const CollisionModel full(model, {targetWorldObject(p.target.geometry)});
  std::vector<std::pair<std::string, std::string>> touching;
  for (const Handle& h : p.target.handles) touching.emplace_back(model.arms[h.arm].name + "/link7", p.target.geometry.name);
  const CollisionModel grasp = full.withAllowedPairs(touching);
  CollisionData cd(full);
  ConfigurationSamples before, after;
  for (std::size_t k = 0; k < times.size(); ++k) {
    ConfigurationSamples& part = times[k] <= plan.pregrasp_time + 1e-9 ? before : after;
    part.time.push_back(times[k]);
    part.q.push_back(q[k]);
  }
  after.time.insert(after.time.begin(), before.time.back());
  after.q.insert(after.q.begin(), before.q.back());
  TrajectoryClearanceOptions options;
  options.margin = margin;
  const TrajectoryClearance c1 = trajectoryClearance(full, cd, before, options);
  const TrajectoryClearance c2 = trajectoryClearance(grasp, cd, after, options);
  EXPECT_FALSE(c1.violation || c1.unresolved) << full.pairName(c1.violation_pair.pair) << " at t = " << c1.violation_time;
  EXPECT_FALSE(c2.violation || c2.unresolved) << grasp.pairName(c2.violation_pair.pair) << " at t = " << c2.violation_time;
  // Torques within the paper's joint limit (50 N m) and rates within the
  // planning limit, by inverse dynamics at the samples.
  VecX joints, qd, qdd;
  for (std::size_t k = 0; k < times.size(); ++k) {
    path.evaluate(times[k], joints, qd, qdd);
    VecX joint_torques;
    if (mode == BaseMode::Held) {  // base not turning, no base force
      VecX nu = VecX::Zero(model.nv - 3), nu_dot = VecX::Zero(model.nv - 3);
      nu.tail(model.nj) = qd;
      nu_dot.tail(model.nj) = qdd;
      const VecX u = zeroLinearMomentumSpeeds(model, data, q[k], nu);
      joint_torques = zeroBaseForceInverseDynamics(model, data, q[k], u, nu_dot).tail(model.nj);
    } else {  // nothing on the base
      joint_torques = zeroBaseWrenchInverseDynamics(model, data, q[k], zeroMomentumSpeeds(model, data, q[k], qd), qdd);
    }
    EXPECT_LE(joint_torques.cwiseAbs().maxCoeff(), 50.0);
    EXPECT_LE(qd.cwiseAbs().maxCoeff(), 0.3 + 1e-9);
  }
}

TEST(CapturePlanner, ReferenceCaptureFreeBase) {
  const Planned& p = planFor(SRW_DATA_DIR "/targets/capture_reference.yaml");
  expectValidCapture(p, BaseMode::Free);
  // The base drift: at least 20 times smaller than straight joint-space
  // interpolation between the same end configurations, and below 1e-3 rad.
  const JointPath& path = *p.plan.trajectory;
  const double plan_drift = finalDrift(path);
  const WaypointPath straight({path.position(0.0), path.position(path.duration())}, {path.duration()});
  const double straight_drift = finalDrift(straight);
  EXPECT_LT(plan_drift, 1e-3);
  EXPECT_LT(20.0 * plan_drift, straight_drift) << "plan " << plan_drift << " rad, straight " << straight_drift << " rad";
  // The planner's own report agrees with this independent integration.
  EXPECT_NEAR(p.plan.plan_figures.final_drift, plan_drift, 1e-6);
  EXPECT_NEAR(p.plan.straight_figures.final_drift, straight_drift, 1e-3 * straight_drift);
  // The written trajectory carries the predicted attitude as the base reference.
  const JointTrajectory file = planTrajectory(robot(), p.plan);
  VecX fq, fqd, fqdd;
  file.evaluate(path.duration(), fq, fqd, fqdd);
  const std::vector<VecX> q = drivenMotion(path, false, {path.duration()});
  EXPECT_LT((fq.head<3>() - rollPitchYawFromRotation(baseRotation(q.back()))).norm(), 1e-6);
}

TEST(CapturePlanner, SameSeedSamePlan) {
  const Planned& first = planFor(SRW_DATA_DIR "/targets/capture_reference.yaml");
  // A second, separate run with the same seed (not the cached one).
  const CaptureTarget target = loadCaptureTarget(robot(), SRW_DATA_DIR "/targets/capture_reference.yaml");
  CapturePlannerOptions options;
  options.time_budget = testing::wallTimeBudget(60.0);
  const CapturePlan second = planCapture(robot(), target, stowed(), options);
  ASSERT_EQ(second.status, PlanStatus::Success);
  ASSERT_EQ(second.plan_samples.time.size(), first.plan.plan_samples.time.size());
  for (std::size_t k = 0; k < second.plan_samples.time.size(); ++k) {
    EXPECT_EQ(second.plan_samples.time[k], first.plan.plan_samples.time[k]);
    EXPECT_EQ(second.plan_samples.joints[k], first.plan.plan_samples.joints[k]);
  }
}

TEST(CapturePlanner, EveryShippedTargetIsCaptured) {
  for (const char* name : {"capture_rotated", "capture_edge"}) {
    SCOPED_TRACE(name);
    expectValidCapture(planFor(std::string(SRW_DATA_DIR "/targets/") + name + ".yaml"), BaseMode::Free);
  }
}

TEST(CapturePlanner, HeldBaseKeepsTheAttitudeAndReportsItsTorque) {
  const Planned& p = planFor(SRW_DATA_DIR "/targets/capture_reference.yaml", BaseMode::Held);
  expectValidCapture(p, BaseMode::Held);
  const JointTrajectory file = planTrajectory(robot(), p.plan);
  const Vec3 rpy0 = rollPitchYawFromRotation(baseRotation(stowed().q));
  for (int k = 0; k < file.knotCount(); ++k) EXPECT_LT((file.position.row(k).head<3>().transpose() - rpy0).norm(), 1e-12);
  EXPECT_GT(p.plan.plan_figures.peak_base_torque, 0.0);
  EXPECT_GT(p.plan.straight_figures.peak_base_torque, 0.0);
}

TEST(CapturePlanner, TargetWhereTheStraightPathCollidesIsPlannedAround) {
  const Planned& p = planFor(SRW_TEST_DATA_DIR "/planning/target_detour.yaml");
  expectValidCapture(p, BaseMode::Free);
  // The straight joint-space line between the plan's end configurations
  // runs through the box (collision library, base held at the start pose).
  const Model& model = robot();
  const CollisionModel full(model, {targetWorldObject(p.target.geometry)});
  CollisionData cd(full);
  const JointPath& path = *p.plan.trajectory;
  VecX a = stowed().q, b = stowed().q;
  a.tail(model.nj) = path.position(0.0);
  b.tail(model.nj) = path.position(path.duration());
  EXPECT_EQ(checkMotion(full, cd, a, b).status, MotionStatus::Collision);
  EXPECT_FALSE(p.plan.straight_clearance.clear);
  EXPECT_GE(p.plan.sampled_path.size(), 3u);
}

TEST(CapturePlanner, OutOfReachIsUnreachableWithItsDistance) {
  const Planned& p = planFor(SRW_TEST_DATA_DIR "/planning/target_unreachable.yaml");
  EXPECT_EQ(p.plan.status, PlanStatus::Unreachable);
  EXPECT_FALSE(p.plan.trajectory);
  ASSERT_GE(p.plan.unreachable_arm, 0);
  // Bounds independent of the planner: no closer than the handle's distance
  // from the arm's first joint less the chain's length and the base's
  // largest recoil, and no farther than from where the tool starts.
  Data data(robot());
  const Handle* h = p.target.handleOfArm(p.plan.unreachable_arm);
  ASSERT_TRUE(h);
  const double gap = (p.target.graspPose(*h).translation() -
                      testing::firstJointPosition(robot(), data, h->arm, stowed().q)).norm();
  EXPECT_GE(p.plan.out_of_reach, gap - testing::armReach(robot(), h->arm) - testing::baseRecoilBound(robot()));
  forwardKinematics(robot(), data, stowed().q);
  EXPECT_LE(p.plan.out_of_reach,
            (toolPose(robot(), data, h->arm).translation() - p.target.graspPose(*h).translation()).norm());
}

TEST(CapturePlanner, TargetOverlappingTheRobotIsReported) {
  const Planned& p = planFor(SRW_TEST_DATA_DIR "/planning/target_overlap.yaml");
  EXPECT_EQ(p.plan.status, PlanStatus::TargetOverlapsRobot) << p.plan.message;
  EXPECT_FALSE(p.plan.trajectory);
}

TEST(CapturePlanner, OptimiserFailureFallsBackToTheSampledPathFlagged) {
  // Two Ipopt iterations cannot reach a feasible point from the warm start.
  const CaptureTarget target = loadCaptureTarget(robot(), SRW_DATA_DIR "/targets/capture_reference.yaml");
  CapturePlannerOptions options;
  options.optimizer.max_iterations = 2;
  const CapturePlan plan = planCapture(robot(), target, stowed(), options);
  ASSERT_EQ(plan.status, PlanStatus::OptimizerNotConverged) << plan.message;
  ASSERT_TRUE(plan.trajectory);
  EXPECT_TRUE(plan.fallback);
  EXPECT_EQ(plan.base_mode, BaseMode::Held);
  // It is the sampled path and the approach, stopping at every waypoint.
  std::vector<VecX> waypoints = plan.sampled_path;
  waypoints.insert(waypoints.end(), plan.approach_path.begin() + 1, plan.approach_path.end());
  const std::vector<double> knots = plan.trajectory->knotTimes();
  ASSERT_EQ(knots.size(), waypoints.size());
  VecX q, qd, qdd;
  for (std::size_t i = 0; i < knots.size(); ++i) {
    plan.trajectory->evaluate(knots[i], q, qd, qdd);
    EXPECT_LT((q - waypoints[i]).norm(), 1e-12);
    EXPECT_LT(qd.norm(), 1e-12);
  }
  EXPECT_TRUE(plan.plan_clearance.clear);
  EXPECT_LT(plan.final_tool_position_error, 1e-6);  // the base held: the IK's own poses
}

TEST(CapturePlanner, StartNotAtRestIsMisuse) {
  RobotState moving = stowed();
  moving.u[10] = 0.1;
  const CaptureTarget target = loadCaptureTarget(robot(), SRW_DATA_DIR "/targets/capture_reference.yaml");
  EXPECT_THROW(planCapture(robot(), target, moving, CapturePlannerOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace srw
