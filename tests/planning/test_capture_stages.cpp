// The capture pipeline's stages (capture_stages.hpp) called on their own,
// each from a set-up and the earlier stages' results: the start check, the
// goal stage (the reference target's goal set; an unreachable one), the
// sampling stage (OMPL's own status with and without a path), the
// optimisation stage and the verification of its trajectory. The facts
// checked come from outside the stage (forward kinematics of the goal, the
// target's frames, a margin no motion can keep).
#include <gtest/gtest.h>

#include <cmath>

#include "core/base_motion.hpp"
#include "core/kinematics.hpp"
#include "planning/capture_stages.hpp"
#include "tests/support/reference_capture.hpp"
#include "tests/support/reference_robot.hpp"
#include "tests/support/wall_time.hpp"

namespace srw {
namespace {

constexpr double kPi = 3.14159265358979323846;

const Model& robot() { return testing::referenceRobot(); }
const RobotState& stowed() { return testing::stowedState(); }
const CaptureTarget& referenceTarget() { return testing::referenceCaptureTarget(); }

RobotState withJoint(const RobotState& state, int joint, double value) {
  RobotState s = state;
  s.q[7 + joint] = value;
  return s;
}

// The set-up with the start check's margin, as planCapture composes it.
CaptureSetup checkedSetup(const CaptureTarget& target, const RobotState& start, const CapturePlannerOptions& options) {
  CaptureSetup setup = captureSetup(robot(), target, start, options);
  const StartCheck check = checkStart(setup);
  EXPECT_EQ(check.status, PlanStatus::Success) << check.message;
  setup.planning_margin = check.planning_margin;
  return setup;
}

// Every handle's tool frame at `joints` with the base placed by the centre of
// mass at the set-up's attitude: the worst position [m] and angle [rad]
// error against `frame(handle)`.
template <class Frame>
std::pair<double, double> worstToolError(const CaptureSetup& setup, const VecX& joints, Frame frame) {
  const Model& model = *setup.model;
  BaseMotionData base(model);
  Data data(model);
  forwardKinematics(model, data,
                    configurationWithCenterOfMass(model, base, setup.placement.R_IB, setup.placement.c_I, joints));
  double position = 0.0, angle = 0.0;
  for (const Handle& h : setup.target->handles) {
    const Eigen::Isometry3d X_IT = toolPose(model, data, h.arm);
    const Eigen::Isometry3d X_goal = frame(h);
    position = std::max(position, (X_IT.translation() - X_goal.translation()).norm());
    angle = std::max(angle, Eigen::AngleAxisd(X_goal.linear().transpose() * X_IT.linear()).angle());
  }
  return {position, angle};
}

TEST(CaptureStages, StartCheckRefusesAStartWithTheElbowFoldedIntoTheShoulder) {
  // Joint 3 of arm 1 at 177.6 deg: link 3 overlaps link 1 (see
  // test_capture_planner_statuses.cpp, which checks the geometry).
  const RobotState start = withJoint(stowed(), robot().arms[0].first_joint + 2, 3.10);
  const CapturePlannerOptions options;
  const CaptureSetup setup = captureSetup(robot(), referenceTarget(), start, options);
  const StartCheck check = checkStart(setup);
  EXPECT_EQ(check.status, PlanStatus::StartInCollision) << check.message;
  EXPECT_NE(check.message.find("arm1/link1"), std::string::npos) << check.message;

  const StartCheck fine = checkStart(captureSetup(robot(), referenceTarget(), stowed(), options));
  EXPECT_EQ(fine.status, PlanStatus::Success) << fine.message;
  EXPECT_GT(fine.planning_margin, 0.0);
  EXPECT_LE(fine.planning_margin, options.margin + options.resolution);
}

TEST(CaptureStages, GoalStageOnTheReferenceTargetReturnsItsGoalSet) {
  CapturePlannerOptions options;
  options.threads = 1;
  const CaptureSetup setup = checkedSetup(referenceTarget(), stowed(), options);
  const GoalSet goals = findGoals(setup);
  ASSERT_TRUE(goals.found()) << planStatusName(goals.status) << ": " << goals.message;
  const Model& model = robot();
  ASSERT_EQ(goals.grasp_joints.size(), model.nj);
  ASSERT_EQ(goals.grasp_sets.size(), model.arms.size());
  ASSERT_EQ(goals.combination.posture.size(), model.arms.size());
  for (const Handle& h : referenceTarget().handles) {
    EXPECT_EQ(goals.grasp_sets[h.arm].reach, ReachKind::Reachable);
    ASSERT_FALSE(goals.grasp_sets[h.arm].postures.empty());
    EXPECT_LT(goals.combination.posture[h.arm], static_cast<int>(goals.grasp_sets[h.arm].postures.size()));
  }
  // The approach runs from the pre-grasp to the grasp, in steps of at most
  // a centimetre of the tools (a few hundredths of a radian of the joints).
  ASSERT_GE(goals.approach_path.size(), 2u);
  EXPECT_EQ(goals.approach_path.front(), goals.pregrasp_joints);
  EXPECT_EQ(goals.approach_path.back(), goals.grasp_joints);
  for (std::size_t i = 1; i < goals.approach_path.size(); ++i)
    EXPECT_LT((goals.approach_path[i] - goals.approach_path[i - 1]).norm(), 0.1);
  // Every tool on its grasp frame, and on its pre-grasp frame at the
  // pre-grasp, by forward kinematics with the base placed by the centre of
  // mass (not by the stage's own inverse kinematics).
  const CaptureTarget& target = referenceTarget();
  const auto [grasp_position, grasp_angle] =
      worstToolError(setup, goals.grasp_joints, [&](const Handle& h) { return target.graspPose(h); });
  EXPECT_LT(grasp_position, 1e-5);
  EXPECT_LT(grasp_angle, 1e-4);
  const auto [pre_position, pre_angle] =
      worstToolError(setup, goals.pregrasp_joints, [&](const Handle& h) { return target.preGraspPose(h); });
  EXPECT_LT(pre_position, 1e-5);
  EXPECT_LT(pre_angle, 1e-4);
  // A stage changes nothing it is given: called again, the same goal.
  const GoalSet again = findGoals(setup);
  EXPECT_EQ(again.grasp_joints, goals.grasp_joints);
  EXPECT_EQ(again.approach_path, goals.approach_path);
}

TEST(CaptureStages, GoalStageNamesTheArmWhoseHandleIsOutOfReach) {
  CaptureTarget far = referenceTarget();
  far.geometry.X_IT.translation() += Vec3(3.0, 0.0, 0.0);  // 3 m further out: no arm reaches
  CapturePlannerOptions options;
  options.threads = 1;
  const CaptureSetup setup = checkedSetup(far, stowed(), options);
  const GoalSet goals = findGoals(setup);
  EXPECT_EQ(goals.status, PlanStatus::Unreachable) << goals.message;
  EXPECT_GE(goals.unreachable_arm, 0);
  EXPECT_GT(goals.out_of_reach, 1.0);  // [m] the handles moved 3 m: well over a metre short
  EXPECT_TRUE(goals.approach_path.empty());
}

TEST(CaptureStages, SamplingStageKeepsOmplsStatus) {
  CapturePlannerOptions options;
  options.threads = 1;
  options.time_budget = testing::wallTimeBudget(20.0);
  {
    const CaptureSetup setup = checkedSetup(referenceTarget(), stowed(), options);
    const GoalSet goals = findGoals(setup);
    ASSERT_TRUE(goals.found()) << goals.message;
    const SamplingResult sampling = sampleToPregrasp(setup, goals);
    EXPECT_TRUE(sampling.found()) << sampling.message;
    EXPECT_EQ(sampling.path.status, "Exact solution");
    ASSERT_GE(sampling.path.waypoints.size(), 2u);
    EXPECT_EQ(sampling.path.waypoints.back(), goals.pregrasp_joints);
  }
  // No path: arm 1's elbow written as -142 + 360 deg, beyond the fold band
  // that every path to a grasp would cross (test_capture_planner_statuses.cpp
  // checks the geometry). OMPL runs out of time, and says so in its words.
  const int elbow = robot().arms[0].first_joint + 2;
  const double stowed_elbow = stowed().q[7 + elbow];
  const RobotState start = withJoint(stowed(), elbow, stowed_elbow + 2.0 * kPi);
  options.default_position_limit = stowed_elbow + 2.0 * kPi + 0.1;
  options.time_budget = testing::wallTimeBudget(2.0);
  const CaptureSetup setup = checkedSetup(referenceTarget(), start, options);
  const GoalSet goals = findGoals(setup);
  ASSERT_TRUE(goals.found()) << goals.message;
  const SamplingResult sampling = sampleToPregrasp(setup, goals);
  EXPECT_EQ(sampling.status, PlanStatus::NoPathWithinBudget) << sampling.message;
  EXPECT_FALSE(sampling.path.solved);
  EXPECT_TRUE(sampling.path.waypoints.empty());
  EXPECT_FALSE(sampling.path.status.empty());
  // RRTConnect (OMPL 1.5) reports its closest approach when the time runs
  // out, "Approximate solution", which the stage does not take for a path;
  // a planner without approximate solutions says "Timeout".
  EXPECT_TRUE(sampling.path.status == "Approximate solution" || sampling.path.status == "Timeout")
      << sampling.path.status;
  EXPECT_GT(sampling.time_budget, 0.0);
}

TEST(CaptureStages, OptimisationStageReturnsAVerifiedTrajectoryThatAnImpossibleMarginFails) {
  CapturePlannerOptions options;
  options.threads = 1;
  options.time_budget = testing::wallTimeBudget(20.0);
  const CaptureSetup setup = checkedSetup(referenceTarget(), stowed(), options);
  const GoalSet goals = findGoals(setup);
  ASSERT_TRUE(goals.found()) << goals.message;
  const SamplingResult sampling = sampleToPregrasp(setup, goals);
  ASSERT_TRUE(sampling.found()) << sampling.message;
  const OptimisedTrajectory optimised = optimiseTrajectory(setup, goals, sampling);
  ASSERT_TRUE(optimised.verified) << optimised.message;
  ASSERT_TRUE(optimised.trajectory);
  EXPECT_GE(optimised.runs, 1);
  EXPECT_EQ(optimised.warm_start, 0);
  EXPECT_TRUE(optimised.optimizer.feasible);
  const Verification& v = optimised.verification;
  EXPECT_TRUE(v.clearance.clear) << v.clearance.violation;
  EXPECT_TRUE(v.execution.run);
  EXPECT_TRUE(v.execution.verified) << v.execution.problem;
  EXPECT_GE(v.time_scale, 1.0);
  EXPECT_GT(v.pregrasp_time, 0.0);
  EXPECT_LT(v.pregrasp_time, optimised.trajectory->duration());
  EXPECT_NEAR(v.samples.time.back(), optimised.trajectory->duration(), 1e-9);
  // The planned motion ends with every tool on its grasp frame, at the base
  // pose the motion itself produces (forward kinematics of the last sample).
  {
    Data data(robot());
    forwardKinematics(robot(), data, v.samples.configuration.back());
    for (const Handle& h : referenceTarget().handles) {
      const Eigen::Isometry3d X_IT = toolPose(robot(), data, h.arm);
      EXPECT_LT((X_IT.translation() - referenceTarget().graspPose(h).translation()).norm(), 1e-4);
    }
  }

  // The verification on its own: the same trajectory, re-checked, is clear
  // at the set-up's margin and not at one of a metre (the arms start within
  // centimetres of each other and of the base).
  const Verification again =
      checkPlannedClearance(setup, *optimised.trajectory, options.base_mode, v.time_scale, v.pregrasp_time);
  EXPECT_TRUE(again.clearance.clear);
  CaptureSetup strict = captureSetup(robot(), referenceTarget(), stowed(), options);
  strict.planning_margin = 1.0;
  const Verification impossible =
      checkPlannedClearance(strict, *optimised.trajectory, options.base_mode, v.time_scale, v.pregrasp_time);
  EXPECT_FALSE(impossible.clearance.clear);
  EXPECT_FALSE(impossible.clearance.violation.empty());
}

}  // namespace
}  // namespace srw
