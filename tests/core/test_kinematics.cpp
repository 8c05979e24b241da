// Kinematics beyond what the MuJoCo cross-check covers: the point Jacobian
// against the tool Jacobian at the tool point and against finite
// differences of forward kinematics for body-fixed points.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "core/kinematics.hpp"
#include "core/robot_file.hpp"
#include "tests/support/random_state.hpp"

namespace srw {
namespace {

Model referenceRobot() { return loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml"); }

TEST(PointJacobian, AtTheToolPointItIsCoresToolJacobian) {
  const Model model = referenceRobot();
  Data data(model);
  std::mt19937 rng(51);
  for (int trial = 0; trial < 20; ++trial) {
    forwardKinematics(model, data, testing::randomConfiguration(model, rng));
    for (int arm = 0; arm < 3; ++arm) {
      const int last = model.arms[arm].bodies.back();
      const Vec3 p_IT = toolPose(model, data, arm).translation();
      const MatX J_tool = toolJacobian(model, data, arm);
      EXPECT_LT((pointJacobian(model, data, last, p_IT) - J_tool.topRows<3>()).norm(), 1e-12);
    }
  }
}

TEST(PointJacobian, MatchesFiniteDifferencesOfABodyFixedPoint) {
  const Model model = referenceRobot();
  Data data(model);
  std::mt19937 rng(52);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const VecX q = testing::randomConfiguration(model, rng);
    const VecX u = testing::randomSpeeds(model, rng);
    VecX q_dot(model.nq);
    configurationRate(model, q, u, q_dot);
    const int body = 1 + static_cast<int>((trial * 7) % (model.bodies.size() - 1));
    const Vec3 p_L(unit(rng), unit(rng), unit(rng));  // a point fixed in the body
    forwardKinematics(model, data, q);
    const Vec3 velocity = pointJacobian(model, data, body, data.p_IL[body] + data.R_IL[body] * p_L) * u;
    auto position = [&](double t) {
      forwardKinematics(model, data, q + t * q_dot);
      return Vec3(data.p_IL[body] + data.R_IL[body] * p_L);
    };
    const Vec3 finite_difference = (position(h) - position(-h)) / (2 * h);
    EXPECT_LT((finite_difference - velocity).norm(), 1e-7 * (1.0 + velocity.norm()));
  }
}

TEST(PointJacobian, ABodyOutsideTheModelIsMisuse) {
  const Model model = referenceRobot();
  Data data(model);
  forwardKinematics(model, data, neutralConfiguration(model));
  EXPECT_THROW(pointJacobian(model, data, -1, Vec3::Zero()), std::out_of_range);
  EXPECT_THROW(pointJacobian(model, data, static_cast<int>(model.bodies.size()), Vec3::Zero()), std::out_of_range);
}

}  // namespace
}  // namespace srw
