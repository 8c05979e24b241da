// The roll-pitch-yaw rate matrix E (core/rotation.hpp) against the rotation
// it differentiates: w_IB_B = E rpy_dot in base axes (checked through
// R(rpy + h rpy_dot) = R(rpy) Exp(h w) + O(h^2)), its closed-form inverse,
// its time derivative against central differences along a path, the
// singularity margin, and the small-angle limit (with the paper's misprint).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/rotation.hpp"

namespace srw {
namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3 vee(const Mat3& W) { return Vec3(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) / 2.0; }

Mat3 exp3(const Vec3& w) {
  const double angle = w.norm();
  return angle == 0.0 ? Mat3::Identity() : Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

// Rotation vector of R (Eigen's axis-angle, independent of the code under test).
Vec3 log3(const Mat3& R) {
  const Eigen::AngleAxisd a(R);
  return a.angle() * a.axis();
}

Vec3 randomAngles(std::mt19937& rng, double max_pitch = 1.4) {
  std::uniform_real_distribution<double> angle(-kPi, kPi), pitch(-max_pitch, max_pitch);
  return Vec3(angle(rng), pitch(rng), angle(rng));
}

// w_IB_B = vee(R^T R_dot) with R_dot by central differences along the rates.
TEST(AttitudeRates, MatchTheDerivativeOfTheRotation) {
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

// The frame of w: a step h along rpy_dot is R(rpy) Exp(h w) with w in base
// axes, to second order in h (the error quarters when h halves); read as
// inertial (Exp(h w) R) it is wrong at first order.
TEST(AttitudeRates, AreBaseFrameRatesToSecondOrder) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> rate(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec3 rpy = randomAngles(rng);
    const Vec3 rpy_dot(rate(rng), rate(rng), rate(rng));
    const Vec3 w_B = angularVelocityFromAngleRates(rpy) * rpy_dot;
    const Mat3 R = rotationFromRollPitchYaw(rpy);
    const auto error = [&](double h) {
      return log3((R * exp3(h * w_B)).transpose() * rotationFromRollPitchYaw(rpy + h * rpy_dot)).norm();
    };
    const double h = 1e-3;
    const double e1 = error(h), e2 = error(h / 2);
    EXPECT_LT(e1, 10.0 * h * h * (1.0 + rpy_dot.squaredNorm())) << "trial " << trial;
    if (e1 > 1e-9) {
      EXPECT_NEAR(e1 / e2, 4.0, 0.2) << "trial " << trial;
    }
    const double inertial_error =
        log3((exp3(h * w_B) * R).transpose() * rotationFromRollPitchYaw(rpy + h * rpy_dot)).norm();
    const Vec3 w_I = R * w_B;
    if ((w_I - w_B).norm() > 0.1) {
      EXPECT_GT(inertial_error, 0.01 * h * (w_I - w_B).norm()) << "trial " << trial;
    }
  }
}

TEST(AttitudeRates, InverseIsTheInverse) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 rpy = randomAngles(rng);
    const Mat3 E = angularVelocityFromAngleRates(rpy);
    const Mat3 E_inverse = angleRatesFromAngularVelocity(rpy);
    EXPECT_LT((E_inverse * E - Mat3::Identity()).norm(), 1e-9 / std::cos(rpy[1]));
    EXPECT_LT((E * E_inverse - Mat3::Identity()).norm(), 1e-9 / std::cos(rpy[1]));
  }
}

// dE/dt along a smooth path rpy(t) against central differences of E, and the
// angular acceleration w_dot = E rpy_ddot + E_dot rpy_dot against central
// differences of w(t) = E(rpy(t)) rpy_dot(t).
TEST(AttitudeRates, DerivativeMatchesCentralDifferencesAlongAPath) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec3 a = randomAngles(rng, 1.0), b(unit(rng), unit(rng), unit(rng)), c(unit(rng), unit(rng), unit(rng));
    const auto rpy = [&](double t) -> Vec3 { return a + b * std::sin(t) + c * t * t; };
    const auto rpy_dot = [&](double t) -> Vec3 { return b * std::cos(t) + 2.0 * c * t; };
    const auto rpy_ddot = [&](double t) -> Vec3 { return -b * std::sin(t) + 2.0 * c; };
    const auto w = [&](double t) -> Vec3 { return angularVelocityFromAngleRates(rpy(t)) * rpy_dot(t); };
    for (double t : {0.0, 0.3, 0.7}) {
      const double h = 1e-5;
      const Mat3 E_dot_difference =
          (angularVelocityFromAngleRates(rpy(t + h)) - angularVelocityFromAngleRates(rpy(t - h))) / (2 * h);
      const Mat3 E_dot = angularVelocityFromAngleRatesDerivative(rpy(t), rpy_dot(t));
      EXPECT_LT((E_dot - E_dot_difference).norm(), 1e-8) << "trial " << trial << " t " << t;
      const Vec3 w_dot = angularVelocityFromAngleRates(rpy(t)) * rpy_ddot(t) + E_dot * rpy_dot(t);
      EXPECT_LT((w_dot - (w(t + h) - w(t - h)) / (2 * h)).norm(), 1e-8) << "trial " << trial << " t " << t;
    }
  }
}

TEST(AttitudeRates, SingularAtPitchNinetyDegrees) {
  EXPECT_THROW(angleRatesFromAngularVelocity(Vec3(0.1, kPi / 2, 0.2)), AttitudeSingularity);
  EXPECT_THROW(angleRatesFromAngularVelocity(Vec3(0.1, -kPi / 2 + 1e-9, 0.2)), AttitudeSingularity);
  // The documented margin (issue 11: 89.999 deg passed and the run was
  // meaningless): singular within 5 deg of +-90 deg, regular just outside.
  const double margin = kAttitudeSingularityMarginDeg * kPi / 180.0;
  EXPECT_NEAR(std::sin(margin), kAttitudeSingularityCosine, 1e-16);
  EXPECT_THROW(angleRatesFromAngularVelocity(Vec3(0.1, kPi / 2 - 1e-3, 0.2)), AttitudeSingularity);
  EXPECT_THROW(angleRatesFromAngularVelocity(Vec3(0.1, 89.999 * kPi / 180, 0.2)), AttitudeSingularity);
  EXPECT_THROW(angleRatesFromAngularVelocity(Vec3(0.1, -kPi / 2 + margin * 0.999, 0.2)), AttitudeSingularity);
  EXPECT_NO_THROW(angleRatesFromAngularVelocity(Vec3(0.1, kPi / 2 - margin * 1.001, 0.2)));
  EXPECT_NO_THROW(angleRatesFromAngularVelocity(Vec3(0.1, -kPi / 2 + margin * 1.001, 0.2)));
  // E itself is defined there and loses rank: det E = cos(pitch).
  EXPECT_NEAR(angularVelocityFromAngleRates(Vec3(0.3, 0.4, 0.5)).determinant(), std::cos(0.4), 1e-14);
  EXPECT_NEAR(angularVelocityFromAngleRates(Vec3(0.3, kPi / 2, 0.5)).determinant(), 0.0, 1e-15);
}

// At small angles E -> [[1, 0, -theta], [0, 1, phi], [0, -phi, 1]] (the
// digest's correction); the paper's printed third row [theta, 0, 1] is not
// the linearisation.
TEST(AttitudeRates, SmallAngleLimitIsTheCorrectedLinearisation) {
  const double phi = 2e-4, theta = 3e-4, psi = 2e-4;
  const Mat3 E = angularVelocityFromAngleRates(Vec3(phi, theta, psi));
  Mat3 corrected, printed;
  corrected << 1, 0, -theta, 0, 1, phi, 0, -phi, 1;
  printed << 1, 0, -theta, 0, 1, phi, theta, 0, 1;
  EXPECT_LT((E - corrected).cwiseAbs().maxCoeff(), 1e-7);  // second order in the angles
  EXPECT_GT((E - printed).cwiseAbs().maxCoeff(), 1e-4);    // first order: a different matrix
}

}  // namespace
}  // namespace srw
