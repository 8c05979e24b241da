#pragma once
/// @file
/// Attitude parameterisations. Roll-pitch-yaw (phi, theta, psi) follow the
/// project convention R_IB = Rz(psi) Ry(theta) Rx(phi) (body to inertial).
/// Angles in radians.
///
/// Roll-pitch-yaw rates (exact, z-y-x). The base angular velocity in base
/// axes is `w_IB_B = E(phi, theta) [phi_dot, theta_dot, psi_dot]` with
///
///       | 1      0         -sin(theta)          |
///   E = | 0   cos(phi)   sin(phi) cos(theta)    |
///       | 0  -sin(phi)   cos(phi) cos(theta)    |
///
/// (w_I = psi_dot z + theta_dot Rz y + phi_dot Rz Ry x, then w_B = R_IB^T w_I;
/// so R_IB(rpy + h rpy_dot) = R_IB(rpy) Exp(h E rpy_dot) + O(h^2)). Only roll
/// and pitch enter. det E = cos(theta): singular at pitch = +-90 deg, where
/// the angles stop being coordinates (roll and yaw turn about the same axis).
/// E itself is defined everywhere; its inverse refuses pitches within
/// kAttitudeSingularityMarginDeg of +-90 deg by throwing AttitudeSingularity,
/// which callers that run (the executor) turn into a status. Linearised at
/// small angles, E ~ [[1, 0, -theta], [0, 1, phi], [0, -phi, 1]] (the paper
/// prints a third row [theta, 0, 1], a misprint: reference-robot digest).
#include <stdexcept>

#include "core/model.hpp"

namespace srw {

Mat3 rotationFromRollPitchYaw(const Vec3& rpy);
/// Inverse of rotationFromRollPitchYaw, with pitch in [-pi/2, pi/2].
Vec3 rollPitchYawFromRotation(const Mat3& R);
/// Unit quaternion [w, x, y, z] of a rotation matrix, with w >= 0.
Eigen::Vector4d quaternionFromRotation(const Mat3& R);

/// Thrown when the pitch angle is too close to +-90 deg for the roll-pitch-yaw
/// coordinates (E singular). The executor turns it into a status.
class AttitudeSingularity : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The documented singularity margin: a pitch within 5 deg of +-90 deg is
/// treated as singular. Why 5 deg: the angle-rate map E^-1 grows like
/// 1/cos(pitch) (11.5 at 85 deg) and its derivative like 1/cos^2 (131); at
/// 89.999 deg (the old limit, |cos| > 1e-6) one control period turned roll
/// and yaw by 107 deg and V by 38x: a run that is numerically meaningless,
/// then reported as completed.
constexpr double kAttitudeSingularityMarginDeg = 5.0;
/// |cos(pitch)| at or below this (sin of the margin) is treated as singular.
constexpr double kAttitudeSingularityCosine = 0.087155742747658166;  // sin(5 deg)

/// E(rpy): w_IB_B = E rpy_dot (file comment) [rad/s per rad/s]. Defined at
/// every attitude, singular (det = cos(pitch) = 0) at pitch +-90 deg.
Mat3 angularVelocityFromAngleRates(const Vec3& rpy);

/// dE/dt at rpy moving at rpy_dot, so that w_IB_B_dot = E rpy_ddot + E_dot
/// rpy_dot [1/s].
Mat3 angularVelocityFromAngleRatesDerivative(const Vec3& rpy, const Vec3& rpy_dot);

/// E(rpy)^-1 in closed form: rpy_dot = E^-1 w_IB_B. Throws AttitudeSingularity
/// (naming the pitch) when |cos(pitch)| <= kAttitudeSingularityCosine.
Mat3 angleRatesFromAngularVelocity(const Vec3& rpy);

}  // namespace srw
