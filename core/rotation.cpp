#include "core/rotation.hpp"

#include <cmath>

namespace srw {

Mat3 rotationFromRollPitchYaw(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy[2], Vec3::UnitZ()) * Eigen::AngleAxisd(rpy[1], Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy[0], Vec3::UnitX()))
      .toRotationMatrix();
}

Vec3 rollPitchYawFromRotation(const Mat3& R) {
  // R = Rz Ry Rx: R(2,0) = -sin(theta), R(2,1) = cos(theta) sin(phi), ...
  const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  // Yaw from what roll and pitch leave, R Rx(roll)^T Ry(pitch)^T = Rz(yaw):
  // near pitch = +-pi/2 roll is ill-conditioned (only roll -+ yaw is
  // determined) and yaw read off R directly would not make up for its error;
  // this way Rz Ry Rx reproduces R to round-off even at the singularity.
  const Mat3 R_yaw = R * Eigen::AngleAxisd(roll, Vec3::UnitX()).toRotationMatrix().transpose() *
                     Eigen::AngleAxisd(pitch, Vec3::UnitY()).toRotationMatrix().transpose();
  const double yaw = std::atan2(R_yaw(1, 0), R_yaw(0, 0));
  return Vec3(roll, pitch, yaw);
}

Eigen::Vector4d quaternionFromRotation(const Mat3& R) {
  Eigen::Quaterniond quat(R);
  quat.normalize();
  if (quat.w() < 0) quat.coeffs() *= -1.0;
  return Eigen::Vector4d(quat.w(), quat.x(), quat.y(), quat.z());
}

}  // namespace srw
