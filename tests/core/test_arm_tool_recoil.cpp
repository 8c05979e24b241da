// armToolWithRecoil (core/base_motion.hpp), one arm's tool with the base
// placed by the centre of mass and the other arms fixed, against the
// whole-robot path that shares none of its sums: configurationWithCenterOfMass
// (the per-arm BaseMotionData sums) then forward kinematics and toolPose
// (the model's tree); the Jacobian against central differences of that
// same whole-robot pose.
#include <gtest/gtest.h>

#include <random>

#include "core/base_motion.hpp"
#include "core/kinematics.hpp"
#include "core/rotation.hpp"
#include "tests/support/random_state.hpp"
#include "tests/support/reference_robot.hpp"

namespace srw {
namespace {

const Model& robot() { return testing::referenceRobot(); }

// The tool of `arm` in I with every arm at `joints` and the base where the
// centre of mass c_I and the attitude R_IB put it: the independent path.
Eigen::Isometry3d wholeRobotTool(const Model& model, int arm, const Mat3& R_IB, const Vec3& c_I, const VecX& joints) {
  BaseMotionData base(model);
  Data data(model);
  const VecX q = configurationWithCenterOfMass(model, base, R_IB, c_I, joints);
  forwardKinematics(model, data, q);
  return toolPose(model, data, arm);
}

Vec3 rotationVector(const Mat3& R) {
  const Eigen::AngleAxisd angle_axis(R);
  return angle_axis.angle() * angle_axis.axis();
}

struct Case {
  Mat3 R_IB;
  Vec3 c_I;
  VecX joints;
};

Case randomCase(const Model& model, std::mt19937& rng) {
  const VecX q = testing::randomConfiguration(model, rng);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  return {baseRotation(q), Vec3(u(rng), u(rng), u(rng)), q.tail(model.nj)};
}

TEST(ArmToolWithRecoil, PoseIsTheWholeRobotsWithTheBasePlacedByTheCentreOfMass) {
  const Model& model = robot();
  std::mt19937 rng(11);
  ArmChainKinematics chain;
  for (int trial = 0; trial < 20; ++trial) {
    const Case c = randomCase(model, rng);
    for (int arm = 0; arm < static_cast<int>(model.arms.size()); ++arm) {
      const Arm& a = model.arms[arm];
      const int n = static_cast<int>(a.bodies.size());
      const Vec3 S_rest = firstMomentWithoutArm(model, arm, c.joints);
      Eigen::Isometry3d X_IT;
      Matrix6X J_IT;
      armToolWithRecoil(model, arm, c.R_IB, c.c_I, S_rest, c.joints.segment(a.first_joint, n), chain, X_IT, J_IT);
      const Eigen::Isometry3d expected = wholeRobotTool(model, arm, c.R_IB, c.c_I, c.joints);
      EXPECT_LT((X_IT.translation() - expected.translation()).norm(), 1e-12) << "trial " << trial << " arm " << arm;
      EXPECT_LT((X_IT.linear() - expected.linear()).norm(), 1e-12) << "trial " << trial << " arm " << arm;
    }
  }
}

TEST(ArmToolWithRecoil, TheOtherArmsMoveTheBaseThroughTheirFirstMoment) {
  // The fixed part is not decoration: the other arms' posture moves the
  // tool through the base (by centimetres for the reference robot).
  const Model& model = robot();
  std::mt19937 rng(5);
  const Case c = randomCase(model, rng);
  const int arm = 0;
  const Arm& a = model.arms[arm];
  const int n = static_cast<int>(a.bodies.size());
  VecX others_moved = c.joints;
  for (int j = 0; j < model.nj; ++j)
    if (j < a.first_joint || j >= a.first_joint + n) others_moved[j] += 1.0;
  ArmChainKinematics chain;
  Eigen::Isometry3d X_IT;
  Matrix6X J_IT;
  armToolWithRecoil(model, arm, c.R_IB, c.c_I, firstMomentWithoutArm(model, arm, others_moved),
                    c.joints.segment(a.first_joint, n), chain, X_IT, J_IT);
  const Eigen::Isometry3d expected = wholeRobotTool(model, arm, c.R_IB, c.c_I, others_moved);
  const Eigen::Isometry3d unmoved = wholeRobotTool(model, arm, c.R_IB, c.c_I, c.joints);
  EXPECT_LT((X_IT.translation() - expected.translation()).norm(), 1e-12);
  EXPECT_GT((expected.translation() - unmoved.translation()).norm(), 1e-3);
}

TEST(ArmToolWithRecoil, JacobianIsTheCentralDifferenceOfTheWholeRobotsToolPose) {
  const Model& model = robot();
  std::mt19937 rng(3);
  const double h = 1e-6;
  ArmChainKinematics chain;
  for (int trial = 0; trial < 5; ++trial) {
    const Case c = randomCase(model, rng);
    for (int arm = 0; arm < static_cast<int>(model.arms.size()); ++arm) {
      const Arm& a = model.arms[arm];
      const int n = static_cast<int>(a.bodies.size());
      Eigen::Isometry3d X_IT;
      Matrix6X J_IT;
      armToolWithRecoil(model, arm, c.R_IB, c.c_I, firstMomentWithoutArm(model, arm, c.joints),
                        c.joints.segment(a.first_joint, n), chain, X_IT, J_IT);
      ASSERT_EQ(J_IT.cols(), n);
      double recoil = 0.0;  // how much of the linear rows the base's recoil is
      for (int i = 0; i < n; ++i) {
        VecX plus = c.joints, minus = c.joints;
        plus[a.first_joint + i] += h;
        minus[a.first_joint + i] -= h;
        const Eigen::Isometry3d X_plus = wholeRobotTool(model, arm, c.R_IB, c.c_I, plus);
        const Eigen::Isometry3d X_minus = wholeRobotTool(model, arm, c.R_IB, c.c_I, minus);
        Vec6 column;
        column.head<3>() = (X_plus.translation() - X_minus.translation()) / (2 * h);
        // w_IT: the rotation from the minus to the plus pose, in I.
        column.tail<3>() = rotationVector(X_plus.linear() * X_minus.linear().transpose()) / (2 * h);
        EXPECT_LT((J_IT.col(i) - column).norm(), 1e-7 * (1.0 + column.norm()))
            << "trial " << trial << " arm " << arm << " joint " << i << "\n" << J_IT.col(i).transpose() << "\n"
            << column.transpose();
        recoil = std::max(recoil, (c.R_IB * chain.J_S.col(i) / model.total_mass).norm());
      }
      // The recoil term is large enough that leaving it out would fail the
      // comparison above by orders of magnitude more than its tolerance.
      EXPECT_GT(recoil, 1e-4);
    }
  }
}

}  // namespace
}  // namespace srw
