// The capture plan against every bound the planner is given, each read from
// CapturePlannerOptions and the robot file (never a literal): joint
// positions, rates and torques along the whole trajectory, the inverse
// kinematics' outputs (grasp and pre-grasp postures), and that the time
// scaling leaves no needless slack (some rate or torque reaches its share).
// The motion is checked independently of the planner's own figures: the
// free base driven by the planned joints through core's forward dynamics,
// and every joint torque from core's mass matrix and Q_N at that state.
// Only the public API of planning/capture_planner.hpp and
// planning/inverse_kinematics.hpp is used.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <functional>
#include <limits>

#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/rotation.hpp"
#include "planning/capture_planner.hpp"
#include "planning/inverse_kinematics.hpp"
#include "planning/joint_path.hpp"
#include "planning/so3.hpp"
#include "tests/support/documented_figures.hpp"
#include "tests/support/driven_motion.hpp"
#include "tests/support/reference_robot.hpp"
#include "tests/support/wall_time.hpp"

namespace srw {
namespace {

const Model& robot() { return testing::referenceRobot(); }
const RobotState& stowed() { return testing::stowedState(); }

// The bounds a plan must respect, per joint, as the options document them:
// the robot file's limit where it gives one, else the option's default.
struct PlanningLimits {
  VecX lower, upper, rate, torque;
};

PlanningLimits limitsFor(const Model& model, const CapturePlannerOptions& options) {
  PlanningLimits limits{VecX(model.nj), VecX(model.nj), VecX(model.nj), VecX(model.nj)};
  for (int j = 0; j < model.nj; ++j) {
    const JointLimits& l = model.bodies[model.joint_body[j]].limits;
    limits.lower[j] = l.position_min.value_or(-options.default_position_limit);
    limits.upper[j] = l.position_max.value_or(options.default_position_limit);
    limits.rate[j] = l.rate.value_or(options.default_rate_limit);
    limits.torque[j] = options.torque_safety * l.torque.value_or(options.default_torque_limit);
  }
  return limits;
}

struct FreeBasePlan {
  CapturePlannerOptions options;
  CaptureTarget target;
  CapturePlan plan;
};

// One plan of the reference capture per test process (the tests share it).
const FreeBasePlan& referencePlan() {
  static const FreeBasePlan planned = [] {
    FreeBasePlan p;
    p.options.time_budget = testing::wallTimeBudget(60.0);  // generous: outcomes are tested, the benchmark times it
    p.target = loadCaptureTarget(robot(), SRW_DATA_DIR "/targets/capture_reference.yaml");
    p.plan = planCapture(robot(), p.target, stowed(), p.options);
    return p;
  }();
  return planned;
}

// Free base, zero wrench: base accelerations from the base rows of
// M u_dot + Q_N = 0 with the joints' accelerations prescribed.
Vec6 baseAcceleration(const MatX& M, const VecX& Q_N, const VecX& joint_acceleration) {
  const int nj = static_cast<int>(joint_acceleration.size());
  return -M.topLeftCorner<6, 6>().llt().solve(M.topRightCorner(6, nj) * joint_acceleration + Q_N.head<6>());
}

using testing::DrivenState;

std::vector<DrivenState> drivenFreeBase(const JointPath& path, const std::vector<double>& times) {
  return testing::drivenMotion(robot(), stowed().q, path, false, times);
}

std::vector<double> sampleTimes(const JointPath& path, int per_interval = 8) {
  const std::vector<double> knots = path.knotTimes();
  std::vector<double> times;
  for (std::size_t i = 0; i + 1 < knots.size(); ++i)
    for (int k = 0; k < per_interval; ++k) times.push_back(knots[i] + (knots[i + 1] - knots[i]) * k / per_interval);
  times.push_back(knots.back());
  return times;
}

TEST(CapturePlanBounds, PositionsRatesAndTorquesStayWithinThePlannersOwnBounds) {
  const FreeBasePlan& p = referencePlan();
  ASSERT_EQ(p.plan.status, PlanStatus::Success) << p.plan.message;
  ASSERT_TRUE(p.plan.trajectory);
  const Model& model = robot();
  const PlanningLimits limits = limitsFor(model, p.options);
  const JointPath& path = *p.plan.trajectory;
  const std::vector<double> times = sampleTimes(path);
  const std::vector<DrivenState> states = drivenFreeBase(path, times);
  Data data(model);
  double worst_position = -std::numeric_limits<double>::infinity();  // > 0: outside
  double peak_rate_share = 0.0, peak_torque_share = 0.0;
  for (const DrivenState& s : states) {
    const VecX joints = s.q.tail(model.nj), rates = s.u.tail(model.nj);
    worst_position = std::max(worst_position, (joints - limits.upper).maxCoeff());
    worst_position = std::max(worst_position, (limits.lower - joints).maxCoeff());
    peak_rate_share = std::max(peak_rate_share, (rates.cwiseAbs().array() / limits.rate.array()).maxCoeff());
    const MatX& M = massMatrix(model, data, s.q);
    const VecX Q_N = nonlinearEffects(model, data, s.q, s.u);
    const Vec6 a_base = baseAcceleration(M, Q_N, s.joint_acceleration);
    const VecX tau = M.bottomLeftCorner(model.nj, 6) * a_base +
                     M.bottomRightCorner(model.nj, model.nj) * s.joint_acceleration + Q_N.tail(model.nj);
    peak_torque_share = std::max(peak_torque_share, (tau.cwiseAbs().array() / limits.torque.array()).maxCoeff());
  }
  RecordProperty("peak_rate_share", std::to_string(peak_rate_share));
  RecordProperty("peak_torque_share", std::to_string(peak_torque_share));
  EXPECT_LE(worst_position, 0.0);
  // Torques within torque_safety of the limits and rates within the rate
  // limits, at samples between the knots too (1e-6: the spline's rate
  // constraint holds on its control points, a convex hull, exactly).
  EXPECT_LE(peak_rate_share, 1.0 + 1e-6);
  EXPECT_LE(peak_torque_share, 1.0 + 1e-6);
  // When the plan was slowed down for its limits (time_scale > 1; the
  // planner multiplies by 1 + 1e-9 for round-off), it was slowed exactly to
  // the binding rate or torque share, no more: some sample sits at it.
  RecordProperty("time_scale", std::to_string(p.plan.time_scale));
  if (p.plan.time_scale > 1.0 + 1e-6) {
    EXPECT_GT(std::max(peak_rate_share, peak_torque_share), 0.97);
  }
}

TEST(CapturePlanBounds, InverseKinematicsOutputsAreWithinTheBoundsAndSolveTheirFrames) {
  const FreeBasePlan& p = referencePlan();
  ASSERT_EQ(p.plan.status, PlanStatus::Success) << p.plan.message;
  const Model& model = robot();
  const PlanningLimits limits = limitsFor(model, p.options);
  for (const VecX* joints : {&p.plan.grasp_joints, &p.plan.pregrasp_joints}) {
    ASSERT_EQ(joints->size(), model.nj);
    EXPECT_LE((*joints - limits.upper).maxCoeff(), 0.0);
    EXPECT_LE((limits.lower - *joints).maxCoeff(), 0.0);
  }
  // They are inverse kinematics solutions: with the base placed where the
  // planner placed it (the start attitude, the system centre of mass fixed),
  // the grasp posture puts every tool on its grasp frame, the pre-grasp one
  // on its pre-grasp frame.
  Data data(model);
  BaseMotionData base(model);
  for (const bool grasp : {true, false}) {
    const VecX& joints = grasp ? p.plan.grasp_joints : p.plan.pregrasp_joints;
    const VecX q = configurationWithCenterOfMass(model, base, p.plan.R_IB0, p.plan.c_I, joints);
    forwardKinematics(model, data, q);
    for (const Handle& h : p.target.handles) {
      const Eigen::Isometry3d X = toolPose(model, data, h.arm);
      const Eigen::Isometry3d G = grasp ? p.target.graspPose(h) : p.target.preGraspPose(h);
      EXPECT_LT((X.translation() - G.translation()).norm(), 1e-6) << model.arms[h.arm].name << (grasp ? " grasp" : " pre-grasp");
      EXPECT_LT((X.linear() - G.linear()).norm(), 1e-6) << model.arms[h.arm].name << (grasp ? " grasp" : " pre-grasp");
    }
  }
  // The trajectory starts where the robot is.
  EXPECT_LT((p.plan.trajectory->position(0.0) - stowed().q.tail(model.nj)).cwiseAbs().maxCoeff(), 1e-12);
}

// planning/README.md: the free base drifts ~1e-5 rad on the reference
// capture, against ~6e-3 rad for straight joint-space interpolation between
// the same ends; both from the driven motion, not the planner's figures.
TEST(CapturePlanBounds, FreeBaseDriftIsTheDocumentedOrderOfMagnitude) {
  const FreeBasePlan& p = referencePlan();
  ASSERT_EQ(p.plan.status, PlanStatus::Success) << p.plan.message;
  const JointPath& path = *p.plan.trajectory;
  const auto drift = [](const JointPath& motion) {
    const DrivenState end = drivenFreeBase(motion, {motion.duration()}).back();
    return so3::log(baseRotation(stowed().q).transpose() * baseRotation(end.q)).norm();
  };
  const WaypointPath straight({path.position(0.0), path.position(path.duration())}, {path.duration()});
  const double plan_drift = drift(path), straight_drift = drift(straight);
  RecordProperty("plan_drift_rad", std::to_string(plan_drift));
  RecordProperty("straight_drift_rad", std::to_string(straight_drift));
  using namespace documented;
  EXPECT_LT(plan_drift, kReferenceCaptureDrift_rad * kOrderOfMagnitude);
  EXPECT_GT(plan_drift, kReferenceCaptureDrift_rad / kOrderOfMagnitude);
  EXPECT_LT(straight_drift, kStraightInterpolationDrift_rad * kOrderOfMagnitude);
  EXPECT_GT(straight_drift, kStraightInterpolationDrift_rad / kOrderOfMagnitude);
}

// The self-motion search must find a strictly better posture when one
// exists: the score (arm 1's first joint angle) changes along the arm's
// self-motion, so walking it in the right direction raises the score; a
// search that returned its start unchanged would fail here.
TEST(CapturePlanBounds, SelfMotionSearchStrictlyImprovesAScoreThatCanBeImproved) {
  const Model& model = robot();
  Data data(model);
  BaseMotionData base(model);
  const CapturePlannerOptions options;
  const PlanningLimits limits = limitsFor(model, options);
  const JointBounds bounds{limits.lower, limits.upper};
  const CaptureTarget target = loadCaptureTarget(model, SRW_DATA_DIR "/targets/capture_reference.yaml");
  const BasePlacement placement{baseRotation(stowed().q), systemCenterOfMass(model, base, stowed().q)};
  std::vector<std::optional<Eigen::Isometry3d>> goals(model.arms.size());
  for (const Handle& h : target.handles) goals[h.arm] = target.graspPose(h);
  const IkResult solution = solveRobotIk(model, data, base, placement, goals, stowed().q.tail(model.nj), bounds);
  ASSERT_TRUE(solution.converged);
  const int arm = 0, first = model.arms[arm].first_joint;
  const auto score = [&](const VecX& joints) { return joints[first]; };
  const IkResult better = searchSelfMotion(model, data, base, placement, goals, solution, arm, bounds, score);
  EXPECT_GT(score(better.joints), score(solution.joints) + 0.01);
  EXPECT_TRUE(better.converged);
  EXPECT_LE((better.joints - limits.upper).maxCoeff(), 0.0);
  EXPECT_LE((limits.lower - better.joints).maxCoeff(), 0.0);
  // Still a solution: every tool on its grasp frame with the base re-placed.
  const VecX q = configurationWithCenterOfMass(model, base, placement.R_IB, placement.c_I, better.joints);
  forwardKinematics(model, data, q);
  for (const Handle& h : target.handles) {
    const Eigen::Isometry3d X = toolPose(model, data, h.arm), G = target.graspPose(h);
    EXPECT_LT((X.translation() - G.translation()).norm(), 1e-8) << model.arms[h.arm].name;
    EXPECT_LT((X.linear() - G.linear()).norm(), 1e-8) << model.arms[h.arm].name;
  }
}

}  // namespace
}  // namespace srw
