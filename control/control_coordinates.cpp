#include "control/control_coordinates.hpp"

#include <cmath>

#include "core/kinematics.hpp"
#include "core/rotation.hpp"

namespace srw {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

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
