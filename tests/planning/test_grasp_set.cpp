// The goal stage as facts about the target: outcomes that do not depend on
// the seed, unreachable distances bracketed by bounds computed here from
// core's kinematics alone, penetrating handles refused before planning, and
// the executed motion (not only the planned one) verified.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "collision/geometry.hpp"
#include "core/kinematics.hpp"
#include "planning/capture_planner.hpp"
#include "tests/support/capture_battery.hpp"
#include "tests/support/reference_capture.hpp"
#include "tests/support/reference_robot.hpp"
#include "tests/support/wall_time.hpp"

namespace srw {
namespace {

constexpr double kPi = 3.14159265358979323846;

const Model& robot() { return testing::referenceRobot(); }
const RobotState& stowed() { return testing::stowedState(); }
CaptureTarget referenceTarget() { return testing::referenceCaptureTarget(); }

// The reference target with arm `arm`'s handle moved by `shift` along its
// approach (negative: out of the cube).
CaptureTarget withHandleShifted(int arm, double shift) {
  CaptureTarget t = referenceTarget();
  for (Handle& h : t.handles)
    if (h.arm == arm) h.p_TG += shift * h.approach_T;
  return t;
}

TEST(GraspSet, EveryPostureAttainsTheGraspFrameWithinTheBounds) {
  const CaptureTarget target = referenceTarget();
  const Model& model = robot();
  CapturePlannerOptions options;
  options.seed = 1;
  const CapturePlan plan = planCapture(model, target, stowed(), options);
  ASSERT_EQ(plan.grasp_sets.size(), model.arms.size());
  Data data(model);
  forwardKinematics(model, data, stowed().q);
  const Vec3 c_I = centerOfMass(model, data);
  for (const Handle& h : target.handles) {
    const ArmGraspSet& set = plan.grasp_sets[h.arm];
    ASSERT_EQ(set.reach, ReachKind::Reachable);
    // A traced self-motion, not a handful of samples.
    EXPECT_GT(set.postures.size(), 50u) << model.arms[h.arm].name;
    const Arm& arm = model.arms[h.arm];
    for (std::size_t k = 0; k < set.postures.size(); k += 7) {
      VecX joints = stowed().q.tail(model.nj);
      joints.segment(arm.first_joint, arm.bodies.size()) = set.postures[k].joints;
      EXPECT_LE(set.postures[k].joints.cwiseAbs().maxCoeff(), kPi + 1e-12);
      // The base placed by core's centre of mass, independently of the planner.
      const VecX q = testing::placedConfiguration(model, data, stowed().q, joints, c_I);
      const Vec6 e = testing::graspError(model, data, h.arm, target.graspPose(h), q);
      EXPECT_LT(e.head<3>().norm(), 1e-8) << "posture " << k;
      EXPECT_LT(e.tail<3>().norm(), 1e-8) << "posture " << k;
    }
    // Sorted best first.
    for (std::size_t k = 1; k < set.postures.size(); ++k) EXPECT_GE(set.postures[k - 1].score, set.postures[k].score);
  }
}

TEST(GraspSet, TheOutcomeAndTheGoalDoNotDependOnTheSeedOrTheThreads) {
  const CaptureTarget target = referenceTarget();
  VecX first_grasp;
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
    CapturePlannerOptions options;
    options.seed = seed;
    options.threads = seed % 2 ? 1 : 2;
    options.time_budget = testing::wallTimeBudget(20.0);
    // The goal stage only: a budget that ends the plan in the sampling stage
    // would still have found the goal; the full pipeline is run below.
    const CapturePlan plan = planCapture(robot(), target, stowed(), options);
    ASSERT_EQ(plan.status, PlanStatus::Success) << "seed " << seed << ": " << plan.message;
    if (seed == 1) first_grasp = plan.grasp_joints;
    // The goal stage draws no random number: the same grasp every time.
    EXPECT_EQ(plan.grasp_joints, first_grasp) << "seed " << seed;
    EXPECT_TRUE(plan.execution.verified) << plan.execution.problem;
  }
}

TEST(GraspSet, UnreachableDistanceIsSeedIndependentAndBracketed) {
  // The reference cube 1 m farther out: every handle beyond reach.
  CaptureTarget target = referenceTarget();
  target.geometry.X_IT.translation().x() += 1.0;
  const Model& model = robot();
  double first = -1.0;
  int arm = -1;
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
    CapturePlannerOptions options;
    options.seed = seed;
    const CapturePlan plan = planCapture(model, target, stowed(), options);
    ASSERT_EQ(plan.status, PlanStatus::Unreachable) << plan.message;
    if (seed == 1) {
      first = plan.out_of_reach;
      arm = plan.unreachable_arm;
    }
    EXPECT_EQ(plan.unreachable_arm, arm);
    EXPECT_NEAR(plan.out_of_reach, first, 1e-3) << "seed " << seed;
  }
  ASSERT_GE(arm, 0);
  const Handle* h = target.handleOfArm(arm);
  ASSERT_TRUE(h);
  const Vec3 p_handle = target.graspPose(*h).translation();
  // Lower bound: the chain's length and the base's largest recoil.
  Data data(model);
  const Vec3 p_first = testing::firstJointPosition(model, data, arm, stowed().q);
  const double lower = (p_handle - p_first).norm() - testing::armReach(model, arm) - testing::baseRecoilBound(model);
  EXPECT_GE(first, lower);
  // Upper bound: no posture gets closer than the least distance, so any
  // posture's distance is at least the reported one: here the best of 2000
  // random postures, each refined by this test's own Newton steps.
  std::mt19937 rng(11);
  const double searched = testing::leastToolDistance(robot(), arm, p_handle, stowed().q, 2000, 20, rng);
  EXPECT_LE(first, searched + 1e-6);
  std::printf("unreachable: reported %.4f m, independent search %.4f m, lower bound %.4f m\n", first, searched, lower);
}

TEST(GraspSet, OrientationOutOfReachIsConfirmedByAnIndependentSearch) {
  // The first case of the seeded battery the planner calls out of reach in
  // orientation only; then, independently: this test's position-only Newton
  // steps put the tool point on the handle's point, and its full-pose solver
  // from 100 random restarts never attains the frame.
  const Model& model = robot();
  std::mt19937 rng(2026);
  const std::vector<testing::BatteryCase> battery =
      testing::captureBattery(model, stowed().q.tail(model.nj), rng, 24);
  const testing::BatteryCase* found = nullptr;
  CapturePlan plan;
  for (const testing::BatteryCase& c : battery) {
    plan = planCapture(model, c.target, c.start, CapturePlannerOptions());
    if (plan.status == PlanStatus::Unreachable && plan.out_of_reach == 0.0) {
      found = &c;
      break;
    }
  }
  ASSERT_TRUE(found) << "no orientation-only unreachable case among the first 24";
  EXPECT_GT(plan.out_of_reach_angle, 0.0);
  EXPECT_NE(plan.message.find("orientation"), std::string::npos) << plan.message;
  const Handle& h = *found->target.handleOfArm(plan.unreachable_arm);
  const Eigen::Isometry3d goal = found->target.graspPose(h);
  std::mt19937 search_rng(3);
  EXPECT_LT(testing::leastToolDistance(model, h.arm, goal.translation(), found->start.q, 200, 20, search_rng), 1e-6);
  Data data(model);
  forwardKinematics(model, data, found->start.q);
  const Vec3 c_I = centerOfMass(model, data);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  const Arm& arm = model.arms[h.arm];
  for (int restart = 0; restart < 100; ++restart) {
    VecX joints = found->start.q.tail(model.nj);
    for (std::size_t i = 0; i < arm.bodies.size(); ++i) joints[arm.first_joint + i] = angle(search_rng);
    EXPECT_FALSE(testing::independentIk(model, data, h.arm, goal, found->start.q, c_I, joints)) << "restart " << restart;
  }
}

TEST(GraspSet, AHandleThatSinksTheToolIntoTheTargetIsRefusedBeforePlanning) {
  // Arm 1's handle (0.1 m above the top face, approached straight down)
  // moved 0.1 m down: flush, and the tool capsule (radius 0.05 m, ending at
  // the tool point) sinks 0.05 m in. Moved 0.05 m, the capsule's end touches.
  const Model& model = robot();
  const CaptureTarget flush = withHandleShifted(0, 0.1);
  const CapturePlan plan = planCapture(model, flush, stowed(), CapturePlannerOptions());
  EXPECT_EQ(plan.status, PlanStatus::HandlePenetrates) << plan.message;
  EXPECT_EQ(plan.unreachable_arm, 0);
  EXPECT_NE(plan.message.find("arm1"), std::string::npos) << plan.message;
  EXPECT_NE(plan.message.find("inside target"), std::string::npos) << plan.message;
  EXPECT_TRUE(plan.grasp_sets.empty());  // refused before the goal stage
  // Independently: the depth of the tool capsule, from the grasp frame alone.
  const Handle& h = *flush.handleOfArm(0);
  const Eigen::Isometry3d G = flush.graspPose(h);
  const CollisionShape& s = model.bodies[model.arms[0].bodies.back()].collision.at(0);
  Capsule c;
  c.a = G * (s.from - model.arms[0].p_LTool);
  c.b = G * (s.to - model.arms[0].p_LTool);
  c.radius = s.radius;
  Box box;
  box.center = flush.geometry.X_IT.translation();
  box.R = flush.geometry.X_IT.linear();
  box.half_size = 0.5 * flush.geometry.box_size;
  EXPECT_NEAR(capsuleBoxDistance(c, box).distance, -0.05, 1e-9);
  // Half-way (the capsule's end on the face) is a touch, not a penetration.
  const CapturePlan touching = planCapture(model, withHandleShifted(0, 0.05), stowed(), CapturePlannerOptions());
  EXPECT_NE(touching.status, PlanStatus::HandlePenetrates) << touching.message;
}

TEST(GraspSet, AnExecutionThatFallsShortOfThePlanIsCaught) {
  // A controller too weak to follow (gains 0.02 and the paper's control
  // model as feed-forward, base translation neglected): the plan is clear as
  // planned, the executed motion is not at the grasp.
  CapturePlannerOptions options;
  options.execution.gain_K = 0.02;
  options.execution.gain_Lambda = 0.02;
  options.execution.feedforward = FeedForward::ControlModel;
  options.execution.control_model = ControlModelKind::Paper;
  options.execution.settle_time = 0.0;
  // The budget is not what is tested: a loaded machine must not turn it
  // into the status.
  options.time_budget = testing::wallTimeBudget(120.0);
  const CapturePlan plan = planCapture(robot(), referenceTarget(), stowed(), options);
  ASSERT_TRUE(plan.plan_clearance.clear);
  EXPECT_EQ(plan.status, PlanStatus::ExecutionNotVerified) << plan.message;
  ASSERT_TRUE(plan.execution.run);
  EXPECT_FALSE(plan.execution.verified);
  EXPECT_GT(plan.execution.final_position_error, options.execution.position_tolerance);
  // Independently of the check: run the scenario it ran and measure the
  // tools at the end with core's kinematics.
  const SimulationResult run = simulate(robot(), plan.execution_scenario);
  ASSERT_FALSE(run.history.empty());
  EXPECT_GT(run.tracking.max_final_joint_error, 1e-3);
}

TEST(GraspSet, AFreeBasePlanThatDoesNotReduceTheDriftIsFlagged) {
  CapturePlannerOptions options;
  options.drift_reduction = 1e-9;  // asks 1e9 x: no plan does that
  options.drift_floor = 0.0;
  const CapturePlan plan = planCapture(robot(), referenceTarget(), stowed(), options);
  EXPECT_EQ(plan.status, PlanStatus::DriftNotReduced) << plan.message;
  EXPECT_TRUE(plan.trajectory);
  EXPECT_GT(plan.plan_figures.final_drift, 1e-9 * plan.straight_figures.final_drift);
}

}  // namespace
}  // namespace srw
