#pragma once
/// @file
/// Rotation-group helpers of the planner: exponential and logarithm of
/// rotation vectors, and the right Jacobian J_r with
///   Exp(theta + d) = Exp(theta) Exp(J_r(theta) d) + O(|d|^2).
#include <cmath>

#include "core/model.hpp"

namespace srw::so3 {

inline Mat3 hat(const Vec3& v) {
  Mat3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

inline Mat3 exp(const Vec3& theta) {
  const double angle = theta.norm();
  if (angle < 1e-12) return Mat3::Identity() + hat(theta);
  return Eigen::AngleAxisd(angle, theta / angle).toRotationMatrix();
}

inline Vec3 log(const Mat3& R) {
  const Eigen::AngleAxisd angle_axis(R);
  return angle_axis.angle() * angle_axis.axis();
}

/// J_r(theta) = 1 - (1 - cos a) / a^2 [theta]x + (a - sin a) / a^3 [theta]x^2, a = |theta|.
inline Mat3 rightJacobian(const Vec3& theta) {
  const double a = theta.norm();
  const Mat3 K = hat(theta);
  if (a < 1e-4) return Mat3::Identity() - 0.5 * K + K * K / 6.0;
  return Mat3::Identity() - (1.0 - std::cos(a)) / (a * a) * K + (a - std::sin(a)) / (a * a * a) * K * K;
}

/// J_r(theta)^-1 = 1 + 1/2 [theta]x + (1/a^2 - (1 + cos a) / (2 a sin a)) [theta]x^2.
inline Mat3 rightJacobianInverse(const Vec3& theta) {
  const double a = theta.norm();
  const Mat3 K = hat(theta);
  if (a < 1e-4) return Mat3::Identity() + 0.5 * K + K * K / 12.0;
  return Mat3::Identity() + 0.5 * K + (1.0 / (a * a) - (1.0 + std::cos(a)) / (2.0 * a * std::sin(a))) * K * K;
}

}  // namespace srw::so3
