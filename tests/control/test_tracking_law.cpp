// The tracking law's algebra, its gain validation and the actuator limits.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <limits>
#include <random>

#include "control/tracking_law.hpp"

namespace srw {
namespace {

MatX randomSpd(int n, std::mt19937& rng, double shift) {
  std::normal_distribution<double> gauss;
  MatX A(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) A(r, c) = gauss(rng);
  return A * A.transpose() + shift * MatX::Identity(n, n);
}

TrackingReference randomReference(int n) {
  return TrackingReference{0.3 * VecX::Random(n), VecX::Random(n), VecX::Random(n)};
}

// If the plant is the control model (Theta_dd = Mc^-1 Tc), the law makes
// e_dd + K e_dot + Lambda s = 0, i.e. s_dot = -Lambda s: the property the
// Lyapunov argument rests on. The paper's printed K e (instead of K e_dot)
// would not.
TEST(TrackingLaw, OnTheControlModelTheSlidingVariableDecaysAtLambda) {
  std::mt19937 rng(21);
  const int n = 24;
  for (int trial = 0; trial < 20; ++trial) {
    const MatX Mc = randomSpd(n, rng, 1.0);
    TrackingGains gains{randomSpd(n, rng, 0.5), MatX::Identity(n, n)};
    if (trial % 2) gains.Lambda = gains.K;  // commuting full gains
    const VecX theta = 0.3 * VecX::Random(n), theta_dot = VecX::Random(n);
    const TrackingReference reference = randomReference(n);
    TrackingLawOutput out;
    evaluateTrackingLaw(gains, Mc, theta, theta_dot, reference, out);

    const VecX e = reference.position - theta, e_dot = reference.rate - theta_dot;
    ASSERT_LT((out.error - e).norm(), 1e-15);
    const VecX s = e_dot + gains.K * e;
    EXPECT_LT((out.s - s).norm(), 1e-12);
    EXPECT_NEAR(out.V, 0.5 * s.dot(gains.K * s), 1e-12 * (1.0 + out.V));

    const VecX theta_dd = Mc.llt().solve(out.Tc);
    const VecX e_dd = reference.acceleration - theta_dd;
    EXPECT_LT((e_dd + gains.K * e_dot + gains.Lambda * s).norm(), 1e-9 * (1.0 + out.Tc.norm()));
    // V_dot = s^T K s_dot = -s^T K Lambda s <= 0.
    EXPECT_LE(s.dot(gains.K * (e_dd + gains.K * e_dot)), 1e-9);

    // The misprinted law Mc (K e + s + Theta_d_dd) with Lambda = I misses it.
    const VecX misprint = Mc * (gains.K * e + s + reference.acceleration);
    const VecX e_dd_misprint = reference.acceleration - Mc.llt().solve(misprint);
    EXPECT_GT((e_dd_misprint + gains.K * e_dot + s).norm(), 1e-3);
  }
}

TEST(TrackingGains, AcceptsDiagonalAndCommutingFullGains) {
  std::mt19937 rng(22);
  const int n = 5;
  EXPECT_NO_THROW(validateGains(uniformGains(n, 2.0, 0.5), n));
  const MatX A = randomSpd(n, rng, 0.1);
  EXPECT_NO_THROW(validateGains(TrackingGains{A, A}, n));
  EXPECT_NO_THROW(validateGains(TrackingGains{A, MatX::Identity(n, n)}, n));
}

TEST(TrackingGains, RejectsWhatTheProofCannotUse) {
  const int n = 2;
  MatX asymmetric(2, 2), indefinite(2, 2), I = MatX::Identity(2, 2);
  asymmetric << 1, 0.1, 0, 1;
  indefinite << 1, 2, 2, 1;
  EXPECT_THROW(validateGains(TrackingGains{asymmetric, I}, n), std::invalid_argument);
  EXPECT_THROW(validateGains(TrackingGains{indefinite, I}, n), std::invalid_argument);
  EXPECT_THROW(validateGains(TrackingGains{I, -I}, n), std::invalid_argument);
  EXPECT_THROW(validateGains(TrackingGains{I, I}, 3), std::invalid_argument);  // wrong size
  MatX nan_gain = I;
  nan_gain(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(validateGains(TrackingGains{nan_gain, I}, n), std::invalid_argument);
  // Both symmetric positive definite, but K Lambda + Lambda K indefinite:
  // V = 1/2 s^T K s could grow (K Lambda = [[1, .5], [50, 100]]).
  MatX K(2, 2), Lambda(2, 2);
  K << 1, 0, 0, 100;
  Lambda << 1, 0.5, 0.5, 1;
  ASSERT_EQ(Eigen::LLT<MatX>(Lambda).info(), Eigen::Success);
  EXPECT_THROW(validateGains(TrackingGains{K, Lambda}, n), std::invalid_argument);
}

TEST(ActuatorLimits, SaturatePerAxisThenLimitTheRate) {
  ActuatorLimits limits = unlimitedActuators(4);
  limits.torque << 100, 50, 0, 10;
  const double infinity = std::numeric_limits<double>::infinity();
  limits.rate << infinity, infinity, infinity, 20;  // 20 N m/s on the last one
  VecX commanded(4), previous = VecX::Zero(4), applied(4);
  commanded << 250, -49, 3, -30;
  applyActuatorLimits(limits, commanded, previous, 0.1, applied);
  EXPECT_EQ(applied[0], 100.0);
  EXPECT_EQ(applied[1], -49.0);
  EXPECT_EQ(applied[2], 0.0);             // an absent actuator
  EXPECT_DOUBLE_EQ(applied[3], -2.0);     // 20 N m/s for 0.1 s
  // Many periods later the rate-limited entry reaches the saturation bound
  // and stays there, never beyond.
  for (int k = 0; k < 20; ++k) {
    previous = applied;
    applyActuatorLimits(limits, commanded, previous, 0.1, applied);
    EXPECT_LE(std::abs(applied[3] - previous[3]), 2.0 + 1e-12);
    EXPECT_GE(applied[3], -10.0);
  }
  EXPECT_DOUBLE_EQ(applied[3], -10.0);
  EXPECT_TRUE(limits.hasRateLimits());
  EXPECT_FALSE(unlimitedActuators(3).hasTorqueLimits());
}

}  // namespace
}  // namespace srw
