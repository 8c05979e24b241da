#pragma once
/// @file
/// Attitude parameterisations. Roll-pitch-yaw (phi, theta, psi) follow the
/// project convention R_IB = Rz(psi) Ry(theta) Rx(phi) (body to inertial).
/// Angles in radians.
#include "core/model.hpp"

namespace srw {

Mat3 rotationFromRollPitchYaw(const Vec3& rpy);
/// Inverse of rotationFromRollPitchYaw, with pitch in [-pi/2, pi/2].
Vec3 rollPitchYawFromRotation(const Mat3& R);
/// Unit quaternion [w, x, y, z] of a rotation matrix, with w >= 0.
Eigen::Vector4d quaternionFromRotation(const Mat3& R);

}  // namespace srw
