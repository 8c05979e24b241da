// The controller's coordinates: the exact z-y-x attitude kinematics E, its
// inverse and singularity, the generalised-force map T_B = E^-T Tc_att, and
// the paper's linearised matrix (with its misprint).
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

Vec3 vee(const Mat3& W) { return Vec3(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) / 2.0; }

Vec3 randomAngles(std::mt19937& rng, double max_pitch = 1.4) {
  std::uniform_real_distribution<double> angle(-kPi, kPi), pitch(-max_pitch, max_pitch);
  return Vec3(angle(rng), pitch(rng), angle(rng));
}

// w_IB_B = vee(R^T R_dot) with R_dot by central differences along the rates.
TEST(AttitudeKinematics, MatchesTheDerivativeOfTheRotation) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> rate(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 rpy = randomAngles(rng);
    const Vec3 rpy_dot(rate(rng), rate(rng), rate(rng));
    const double h = 1e-6;
    const Mat3 R = rotationFromRollPitchYaw(rpy);
    const Mat3 R_dot =
        (rotationFromRollPitchYaw(rpy + h * rpy_dot) - rotationFromRollPitchYaw(rpy - h * rpy_dot)) / (2 * h);
    const Vec3 w_B = vee(R.transpose() * R_dot);
    EXPECT_LT((angularVelocityFromAngleRates(rpy) * rpy_dot - w_B).norm(), 1e-8) << "trial " << trial;
  }
}

TEST(AttitudeKinematics, InverseIsTheInverse) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 rpy = randomAngles(rng);
    const Mat3 product = angleRatesFromAngularVelocity(rpy) * angularVelocityFromAngleRates(rpy);
    EXPECT_LT((product - Mat3::Identity()).norm(), 1e-9 / std::cos(rpy[1]));
  }
}

TEST(AttitudeKinematics, SingularAtPitchNinetyDegrees) {
  EXPECT_THROW(angleRatesFromAngularVelocity(Vec3(0.1, kPi / 2, 0.2)), AttitudeSingularity);
  EXPECT_THROW(angleRatesFromAngularVelocity(Vec3(0.1, -kPi / 2 + 1e-9, 0.2)), AttitudeSingularity);
  // The documented margin (issue 11: 89.999 deg passed and the run was
  // meaningless): singular within 5 deg of +-90 deg, regular just outside.
  const double margin = kAttitudeSingularityMarginDeg * kPi / 180.0;
  EXPECT_THROW(angleRatesFromAngularVelocity(Vec3(0.1, kPi / 2 - 1e-3, 0.2)), AttitudeSingularity);
  EXPECT_THROW(angleRatesFromAngularVelocity(Vec3(0.1, 89.999 * kPi / 180, 0.2)), AttitudeSingularity);
  EXPECT_THROW(angleRatesFromAngularVelocity(Vec3(0.1, -kPi / 2 + margin * 0.999, 0.2)), AttitudeSingularity);
  EXPECT_NO_THROW(angleRatesFromAngularVelocity(Vec3(0.1, kPi / 2 - margin * 1.001, 0.2)));
  EXPECT_NO_THROW(angleRatesFromAngularVelocity(Vec3(0.1, -kPi / 2 + margin * 1.001, 0.2)));
  EXPECT_NEAR(angularVelocityFromAngleRates(Vec3(0.3, 0.4, 0.5)).determinant(), std::cos(0.4), 1e-14);
}

// At small angles E -> [[1, 0, -theta], [0, 1, phi], [0, -phi, 1]] (the
// digest's correction); the paper's printed third row [theta, 0, 1] is not
// the linearisation.
TEST(AttitudeKinematics, SmallAngleLimitIsTheCorrectedLinearisation) {
  const double phi = 2e-4, theta = 3e-4, psi = 2e-4;
  const Mat3 E = angularVelocityFromAngleRates(Vec3(phi, theta, psi));
  Mat3 corrected, printed;
  corrected << 1, 0, -theta, 0, 1, phi, 0, -phi, 1;
  printed << 1, 0, -theta, 0, 1, phi, theta, 0, 1;
  EXPECT_LT((E - corrected).cwiseAbs().maxCoeff(), 1e-7);  // second order in the angles
  EXPECT_GT((E - printed).cwiseAbs().maxCoeff(), 1e-4);    // first order: a different matrix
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
