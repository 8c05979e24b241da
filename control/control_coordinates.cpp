#include "control/control_coordinates.hpp"

#include <cmath>

#include "core/kinematics.hpp"
#include "core/rotation.hpp"

namespace srw {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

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

void controlCoordinates(const Model& model, const ConstVectorRef& q, Eigen::Ref<VecX> theta) {
  theta.head<3>() = rollPitchYawFromRotation(baseRotation(q));
  theta.tail(model.nj) = q.tail(model.nj);
}

void controlState(const Model& model, const ConstVectorRef& q, const ConstVectorRef& u, Eigen::Ref<VecX> theta,
                  Eigen::Ref<VecX> theta_dot) {
  controlCoordinates(model, q, theta);
  theta_dot.head<3>() = angleRatesFromAngularVelocity(theta.head<3>()) * u.segment<3>(3);
  theta_dot.tail(model.nj) = u.tail(model.nj);
}

void plantStateFromControlState(const Model& model, const ConstVectorRef& theta, const ConstVectorRef& theta_dot,
                                const Vec3& p_IB, const Vec3& v_IB, Eigen::Ref<VecX> q, Eigen::Ref<VecX> u) {
  const Vec3 rpy = theta.head<3>();
  q.head<3>() = p_IB;
  q.segment<4>(3) = quaternionFromRotation(rotationFromRollPitchYaw(rpy));
  q.tail(model.nj) = theta.tail(model.nj);
  u.head<3>() = v_IB;
  u.segment<3>(3) = angularVelocityFromAngleRates(rpy) * theta_dot.head<3>();
  u.tail(model.nj) = theta_dot.tail(model.nj);
}

double wrappedAngleDifference(double a, double b) {
  double difference = std::remainder(a - b, 2.0 * kPi);
  if (difference <= -kPi) difference += 2.0 * kPi;
  return difference;
}

}  // namespace srw
