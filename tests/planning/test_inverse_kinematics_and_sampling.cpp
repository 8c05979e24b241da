// Inverse kinematics (checked with core's tool poses and centre of mass) and
// the OMPL stage on a case the straight joint-space line cannot solve
// (checked segment by segment with the collision library's motion check).
#include <gtest/gtest.h>

#include <random>

#include "collision/motion_check.hpp"
#include "collision/target_file.hpp"
#include "core/kinematics.hpp"
#include "core/robot_file.hpp"
#include "core/state_file.hpp"
#include "planning/capture_target.hpp"
#include "planning/configuration_checker.hpp"
#include "planning/inverse_kinematics.hpp"
#include "planning/sampling_planner.hpp"
#include "tests/support/random_state.hpp"
#include "tests/support/reference_robot.hpp"
#include "tests/support/wall_time.hpp"

namespace srw {
namespace {

const Model& robot() { return testing::referenceRobot(); }

JointBounds planningBounds(const Model& model) {
  return {VecX::Constant(model.nj, -M_PI), VecX::Constant(model.nj, M_PI)};
}

TEST(InverseKinematics, OneArmReachesAPoseFromItsOwnKinematics) {
  const Model& model = robot();
  Data data(model);
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> angle(-2.0, 2.0);
  for (int trial = 0; trial < 5; ++trial) {
    VecX q = testing::randomConfiguration(model, rng);
    VecX target_q = q;
    for (int j = 0; j < 7; ++j) target_q[7 + 7 + j] = angle(rng);  // arm 2
    forwardKinematics(model, data, target_q);
    const Eigen::Isometry3d X = toolPose(model, data, 1);
    // Start near the target posture (the posture is reachable by construction).
    VecX start = target_q;
    for (int j = 0; j < 7; ++j) start[14 + j] += 0.3 * (j % 2 ? 1 : -1);
    const IkResult r = solveArmIk(model, data, 1, X, start, planningBounds(model));
    ASSERT_TRUE(r.converged);
    VecX solved = q;
    solved.tail(model.nj) = r.joints;
    forwardKinematics(model, data, solved);
    const Eigen::Isometry3d Y = toolPose(model, data, 1);
    EXPECT_LT((Y.translation() - X.translation()).norm(), 1e-9);
    EXPECT_LT((Y.linear() - X.linear()).norm(), 1e-9);
    // Only arm 2's joints moved.
    EXPECT_EQ((r.joints.head(7) - q.segment(7, 7)).norm(), 0.0);
    EXPECT_EQ((r.joints.tail(7) - q.tail(7)).norm(), 0.0);
  }
}

TEST(InverseKinematics, AllArmsWithTheBasePlacedByTheCenterOfMass) {
  const Model& model = robot();
  Data data(model);
  BaseMotionData base(model);
  const RobotState start = loadStateFile(model, SRW_DATA_DIR "/states/paper_initial.yaml");
  const CaptureTarget target = loadCaptureTarget(model, SRW_DATA_DIR "/targets/capture_reference.yaml");
  BasePlacement placement{baseRotation(start.q), systemCenterOfMass(model, base, start.q)};
  std::vector<std::optional<Eigen::Isometry3d>> goals(3);
  for (const Handle& h : target.handles) goals[h.arm] = target.graspPose(h);
  const IkResult r = solveRobotIk(model, data, base, placement, goals, start.q.tail(model.nj), planningBounds(model));
  ASSERT_TRUE(r.converged);
  const VecX q = configurationWithCenterOfMass(model, base, placement.R_IB, placement.c_I, r.joints);
  forwardKinematics(model, data, q);
  EXPECT_LT((centerOfMass(model, data) - placement.c_I).norm(), 1e-12);  // the base recoiled
  EXPECT_GT((q.head<3>() - start.q.head<3>()).norm(), 0.01);
  for (const Handle& h : target.handles) {
    const Eigen::Isometry3d X = toolPose(model, data, h.arm);
    EXPECT_LT((X.translation() - target.graspPose(h).translation()).norm(), 1e-9);
    EXPECT_LT((X.linear() - target.graspPose(h).linear()).norm(), 1e-9);
  }
  // The self-motion search keeps every tool on its goal and never lowers the score.
  auto score = [&](const VecX& joints) { return -std::abs(joints[6]); };  // arm 1's last joint near zero
  const IkResult better = searchSelfMotion(model, data, base, placement, goals, r, 0, planningBounds(model), score);
  EXPECT_GE(score(better.joints), score(r.joints));
  const VecX q2 = configurationWithCenterOfMass(model, base, placement.R_IB, placement.c_I, better.joints);
  forwardKinematics(model, data, q2);
  for (const Handle& h : target.handles)
    EXPECT_LT((toolPose(model, data, h.arm).translation() - target.graspPose(h).translation()).norm(), 1e-8);
}

TEST(SamplingPlanner, FindsAPathWhereTheStraightLineCollides) {
  const Model& model = robot();
  Data data(model);
  BaseMotionData base(model);
  const RobotState start = loadStateFile(model, SRW_DATA_DIR "/states/paper_initial.yaml");
  const CaptureTarget target = loadCaptureTarget(model, SRW_TEST_DATA_DIR "/planning/target_detour.yaml");
  const CollisionModel cm(model, {targetWorldObject(target.geometry)});
  BasePlacement placement{baseRotation(start.q), systemCenterOfMass(model, base, start.q)};
  std::vector<std::optional<Eigen::Isometry3d>> goals(3);
  goals[0] = target.preGraspPose(target.handles[0]);
  const IkResult goal = solveRobotIk(model, data, base, placement, goals, VecX::Zero(model.nj), planningBounds(model));
  ASSERT_TRUE(goal.converged);

  const double margin = 0.02;
  CollisionChecker checker(cm, placement.R_IB, placement.c_I, margin, 1e-3);
  ASSERT_TRUE(checker.isValid(start.q.tail(model.nj)));
  ASSERT_TRUE(checker.isValid(goal.joints));
  ASSERT_FALSE(checker.isMotionValid(start.q.tail(model.nj), goal.joints)) << "the straight line must collide";

  SamplingPlannerOptions options;
  options.seed = 7;
  options.time_budget = testing::wallTimeBudget(20.0);
  const SamplingPlanResult r = planJointPath(checker, planningBounds(model), start.q.tail(model.nj), goal.joints, options);
  ASSERT_TRUE(r.solved);
  ASSERT_GE(r.waypoints.size(), 3u);
  EXPECT_EQ(r.waypoints.front(), start.q.tail(model.nj));
  EXPECT_EQ(r.waypoints.back(), goal.joints);
  // Every segment, checked directly with the collision library at the base
  // pose the centre of mass gives.
  CollisionData cd(cm);
  MotionCheckOptions motion;
  motion.margin = margin;
  for (std::size_t i = 0; i + 1 < r.waypoints.size(); ++i) {
    const VecX a = configurationWithCenterOfMass(model, base, placement.R_IB, placement.c_I, r.waypoints[i]);
    const VecX b = configurationWithCenterOfMass(model, base, placement.R_IB, placement.c_I, r.waypoints[i + 1]);
    EXPECT_EQ(checkMotion(cm, cd, a, b, motion).status, MotionStatus::Free) << "segment " << i;
  }
  // Same seed, same path.
  const SamplingPlanResult again = planJointPath(checker, planningBounds(model), start.q.tail(model.nj), goal.joints, options);
  ASSERT_EQ(again.waypoints.size(), r.waypoints.size());
  for (std::size_t i = 0; i < r.waypoints.size(); ++i) EXPECT_EQ(again.waypoints[i], r.waypoints[i]);
}

}  // namespace
}  // namespace srw
