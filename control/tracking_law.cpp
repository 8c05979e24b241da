#include "control/tracking_law.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "control/control_coordinates.hpp"

namespace srw {
namespace {

void checkSymmetricPositiveDefinite(const MatX& A, const char* name, int size) {
  if (A.rows() != size || A.cols() != size)
    throw std::invalid_argument(std::string(name) + ": expected " + std::to_string(size) + " x " +
                                std::to_string(size) + ", got " + std::to_string(A.rows()) + " x " +
                                std::to_string(A.cols()));
  if (!A.allFinite()) throw std::invalid_argument(std::string(name) + ": non-finite entries");
  const double scale = A.cwiseAbs().maxCoeff();
  if ((A - A.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale)
    throw std::invalid_argument(std::string(name) + ": must be symmetric");
  Eigen::LLT<MatX> llt(A);
  if (!(scale > 0.0) || llt.info() != Eigen::Success)
    throw std::invalid_argument(std::string(name) + ": must be positive definite");
}

}  // namespace

TrackingGains uniformGains(int size, double k, double lambda) {
  return TrackingGains{k * MatX::Identity(size, size), lambda * MatX::Identity(size, size)};
}

void validateGains(const TrackingGains& gains, int size) {
  checkSymmetricPositiveDefinite(gains.K, "K", size);
  checkSymmetricPositiveDefinite(gains.Lambda, "Lambda", size);
  const MatX product = gains.K * gains.Lambda;
  if (Eigen::LLT<MatX>(0.5 * (product + product.transpose())).info() != Eigen::Success)
    throw std::invalid_argument(
        "K, Lambda: the symmetric part of K Lambda must be positive definite, or V = 1/2 s^T K s can grow "
        "(V_dot = -s^T K Lambda s)");
}

void evaluateTrackingLaw(const TrackingGains& gains, const MatX& Mc, const ConstVectorRef& theta,
                         const ConstVectorRef& theta_dot, const TrackingReference& reference, TrackingLawOutput& out) {
  out.error = reference.position - theta;
  for (int i = 0; i < 3; ++i) out.error[i] = wrappedAngleDifference(reference.position[i], theta[i]);
  out.error_rate = reference.rate - theta_dot;
  out.s = out.error_rate;
  out.s.noalias() += gains.K * out.error;
  out.desired_acceleration = reference.acceleration;
  out.desired_acceleration.noalias() += gains.K * out.error_rate;
  out.desired_acceleration.noalias() += gains.Lambda * out.s;
  out.Tc.noalias() = Mc * out.desired_acceleration;
  out.V = 0.5 * out.s.dot(gains.K * out.s);
}

void actuatorTorquesFromControlTorque(const Vec3& rpy, const ConstVectorRef& Tc, Eigen::Ref<VecX> actuator) {
  // T_B = E^-T Tc_att
  actuator.head<3>() = angleRatesFromAngularVelocity(rpy).transpose() * Tc.head<3>();
  actuator.tail(Tc.size() - 3) = Tc.tail(Tc.size() - 3);
}

void controlTorqueFromActuatorTorques(const Vec3& rpy, const ConstVectorRef& actuator, Eigen::Ref<VecX> Tc) {
  Tc.head<3>() = angularVelocityFromAngleRates(rpy).transpose() * actuator.head<3>();
  Tc.tail(actuator.size() - 3) = actuator.tail(actuator.size() - 3);
}

bool ActuatorLimits::hasRateLimits() const {
  return (rate.array() < std::numeric_limits<double>::infinity()).any();
}

bool ActuatorLimits::hasTorqueLimits() const {
  return (torque.array() < std::numeric_limits<double>::infinity()).any();
}

ActuatorLimits unlimitedActuators(int size) {
  const double infinity = std::numeric_limits<double>::infinity();
  return ActuatorLimits{VecX::Constant(size, infinity), VecX::Constant(size, infinity)};
}

void applyActuatorLimits(const ActuatorLimits& limits, const ConstVectorRef& commanded,
                         const ConstVectorRef& previous, double dt, Eigen::Ref<VecX> applied) {
  for (Eigen::Index i = 0; i < commanded.size(); ++i) {
    const double bound = limits.torque[i];
    double value = std::clamp(commanded[i], -bound, bound);
    const double step = limits.rate[i] * dt;
    if (step < std::numeric_limits<double>::infinity())
      value = previous[i] + std::clamp(value - previous[i], -step, step);
    applied[i] = value;
  }
}

}  // namespace srw
