#include "core/rotation.hpp"

#include <cmath>
#include <string>

namespace srw {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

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

Mat3 angularVelocityFromAngleRates(const Vec3& rpy) {
  const double sin_roll = std::sin(rpy[0]), cos_roll = std::cos(rpy[0]);
  const double sin_pitch = std::sin(rpy[1]), cos_pitch = std::cos(rpy[1]);
  Mat3 E;
  E << 1.0, 0.0, -sin_pitch,
       0.0, cos_roll, sin_roll * cos_pitch,
       0.0, -sin_roll, cos_roll * cos_pitch;
  return E;
}

Mat3 angularVelocityFromAngleRatesDerivative(const Vec3& rpy, const Vec3& rpy_dot) {
  const double sin_roll = std::sin(rpy[0]), cos_roll = std::cos(rpy[0]);
  const double sin_pitch = std::sin(rpy[1]), cos_pitch = std::cos(rpy[1]);
  const double roll_rate = rpy_dot[0], pitch_rate = rpy_dot[1];
  Mat3 E_dot;
  E_dot << 0.0, 0.0, -cos_pitch * pitch_rate,
           0.0, -sin_roll * roll_rate, cos_roll * cos_pitch * roll_rate - sin_roll * sin_pitch * pitch_rate,
           0.0, -cos_roll * roll_rate, -sin_roll * cos_pitch * roll_rate - cos_roll * sin_pitch * pitch_rate;
  return E_dot;
}

Mat3 angleRatesFromAngularVelocity(const Vec3& rpy) {
  const double sin_roll = std::sin(rpy[0]), cos_roll = std::cos(rpy[0]);
  const double sin_pitch = std::sin(rpy[1]), cos_pitch = std::cos(rpy[1]);
  if (!(std::abs(cos_pitch) > kAttitudeSingularityCosine))
    throw AttitudeSingularity("roll-pitch-yaw coordinates singular: pitch " + std::to_string(rpy[1] * 180.0 / kPi) +
                              " deg is within the singularity margin (" + std::to_string(kAttitudeSingularityMarginDeg) +
                              " deg) of +-90 deg");
  const double tan_pitch = sin_pitch / cos_pitch;
  Mat3 E_inverse;
  E_inverse << 1.0, sin_roll * tan_pitch, cos_roll * tan_pitch,
               0.0, cos_roll, -sin_roll,
               0.0, sin_roll / cos_pitch, cos_roll / cos_pitch;
  return E_inverse;
}

}  // namespace srw
