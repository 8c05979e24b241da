// The controller's coordinates: the round trip through the plant state and
// the generalised-force map T_B = E^-T Tc_att (E itself, its inverse,
// derivative and singularity: tests/core/test_attitude_rates.cpp).
#include <gtest/gtest.h>

#include <random>

#include "control/control_coordinates.hpp"
#include "control/tracking_law.hpp"
#include "core/kinematics.hpp"
#include "core/robot_file.hpp"
#include "core/rotation.hpp"
#include "tests/support/random_state.hpp"

namespace srw {
namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3 randomAngles(std::mt19937& rng, double max_pitch = 1.4) {
  std::uniform_real_distribution<double> angle(-kPi, kPi), pitch(-max_pitch, max_pitch);
  return Vec3(angle(rng), pitch(rng), angle(rng));
}

TEST(ControlState, RoundTripsThroughThePlantState) {
  const Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  std::mt19937 rng(3);
  const int n = 3 + model.nj;
  for (int trial = 0; trial < 20; ++trial) {
    VecX theta = VecX::Random(n);
    theta.head<3>() = randomAngles(rng);
    const VecX theta_dot = VecX::Random(n);
    VecX q(model.nq), u(model.nv), theta_back(n), theta_dot_back(n);
    plantStateFromControlState(model, theta, theta_dot, Vec3(1, 2, 3), Vec3(0.1, 0.2, 0.3), q, u);
    controlState(model, q, u, theta_back, theta_dot_back);
    EXPECT_LT((theta_back - theta).norm(), 1e-12);
    EXPECT_LT((theta_dot_back - theta_dot).norm(), 1e-10);
    EXPECT_EQ(q.head<3>(), Vec3(1, 2, 3));
    EXPECT_EQ(u.head<3>(), Vec3(0.1, 0.2, 0.3));
  }
}

// The power of Tc on Theta_dot equals the actuators' power on the plant:
// Tc . Theta_dot = T_B . w_IB_B + tau . q_dot, and the map inverts.
TEST(ActuatorMap, PreservesPower) {
  std::mt19937 rng(4);
  const int n = 3 + 21;
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 rpy = randomAngles(rng);
    const VecX Tc = 100.0 * VecX::Random(n);
    const VecX theta_dot = VecX::Random(n);
    VecX actuator(n), Tc_back(n);
    actuatorTorquesFromControlTorque(rpy, Tc, actuator);
    const Vec3 w_B = angularVelocityFromAngleRates(rpy) * theta_dot.head<3>();
    const double plant_power = actuator.head<3>().dot(w_B) + actuator.tail(n - 3).dot(theta_dot.tail(n - 3));
    EXPECT_NEAR(Tc.dot(theta_dot), plant_power, 1e-9 * (1.0 + std::abs(plant_power)) / std::cos(rpy[1]));
    controlTorqueFromActuatorTorques(rpy, actuator, Tc_back);
    EXPECT_LT((Tc_back - Tc).norm(), 1e-9 * Tc.norm() / std::cos(rpy[1]));
  }
}

TEST(AttitudeError, WrapsTheShortWayRound) {
  const double degree = kPi / 180.0;
  EXPECT_NEAR(wrappedAngleDifference(179 * degree, -179 * degree), -2 * degree, 1e-14);
  EXPECT_NEAR(wrappedAngleDifference(-179 * degree, 179 * degree), 2 * degree, 1e-14);
  EXPECT_NEAR(wrappedAngleDifference(0.3, 0.1), 0.2, 1e-15);
  EXPECT_NEAR(wrappedAngleDifference(kPi, -kPi), 0.0, 1e-15);
  EXPECT_GT(wrappedAngleDifference(kPi, 0.0), -kPi);  // the half-open interval (-pi, pi]
}

}  // namespace
}  // namespace srw
