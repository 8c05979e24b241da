#pragma once
/// @file
/// The paper's Lyapunov tracking law (section 2), with its misprint corrected
/// and generalised by Lambda (reference-robot digest):
///
///   e = Theta_d - Theta,   s = e_dot + K e,
///   Tc = Mc (K e_dot + Lambda s + Theta_d_dd),
///   V = 1/2 s^T K s.
///
/// On the control model itself (Mc Theta_dd = Tc, unsaturated) this gives
/// Theta_dd = K e_dot + Lambda s + Theta_d_dd, so
///   s_dot = e_dd + K e_dot = -Lambda s,   V_dot = -s^T K Lambda s <= 0,
/// and the error obeys e_dd + (K + Lambda) e_dot + Lambda K e = 0 (for
/// diagonal or commuting gains: Lambda K = K Lambda). The paper's law is
/// Lambda = I: poles at -1 and at the eigenvalues of -K, so convergence is
/// never faster than e^-t whatever K is. The paper prints K e instead of
/// K e_dot in Tc; only K e_dot gives its own V_dot.
///
/// Gains: K and Lambda symmetric positive definite. For V to decrease for
/// every s the symmetric part of K Lambda must be positive definite too
/// (automatic for diagonal gains); `validateGains` checks all three.
///
/// Actuators: Theta's first three entries are roll, pitch, yaw, so Tc's first
/// three are generalised forces conjugate to those angles. The base torque
/// that does the same work is T_B = E^-T Tc_att (control_coordinates.hpp).
/// Limits act on what the actuators produce: [T_B (3, base axes); joint
/// torques], each its own magnitude bound, optionally with a rate bound.
#include "core/model.hpp"

namespace srw {

/// Gains of the law, both (3 + nj) x (3 + nj).
struct TrackingGains {
  MatX K;       ///< [1/s]
  MatX Lambda;  ///< [1/s]; identity is the paper's law
};

/// K = k I, Lambda = lambda I.
TrackingGains uniformGains(int size, double k, double lambda = 1.0);

/// Throws std::invalid_argument unless K and Lambda are size x size, finite,
/// symmetric (to 1e-12 relative), positive definite, and the symmetric part of
/// K Lambda is positive definite (V decreasing).
void validateGains(const TrackingGains& gains, int size);

/// The reference at one instant (Theta order).
struct TrackingReference {
  VecX position;      ///< Theta_d [rad]
  VecX rate;          ///< Theta_d_dot [rad/s]
  VecX acceleration;  ///< Theta_d_dd [rad/s^2]
};

/// Everything the law computes at one instant.
struct TrackingLawOutput {
  VecX error;       ///< e = Theta_d - Theta (attitude entries wrapped to (-pi, pi])
  VecX error_rate;  ///< e_dot
  VecX s;           ///< e_dot + K e
  VecX Tc;          ///< generalised control force conjugate to Theta
  double V = 0.0;   ///< 1/2 s^T K s
  VecX desired_acceleration;  ///< K e_dot + Lambda s + Theta_d_dd (Tc = Mc times this)
};

/// Evaluates the law with the (frozen) control mass matrix Mc.
void evaluateTrackingLaw(const TrackingGains& gains, const MatX& Mc, const ConstVectorRef& theta,
                         const ConstVectorRef& theta_dot, const TrackingReference& reference, TrackingLawOutput& out);

/// Actuator torques [T_B; tau] from Tc at attitude rpy: T_B = E^-T Tc_att.
/// Throws AttitudeSingularity near pitch +-90 deg.
void actuatorTorquesFromControlTorque(const Vec3& rpy, const ConstVectorRef& Tc, Eigen::Ref<VecX> actuator);

/// Tc from actuator torques: Tc_att = E^T T_B (the inverse map).
void controlTorqueFromActuatorTorques(const Vec3& rpy, const ConstVectorRef& actuator, Eigen::Ref<VecX> Tc);

/// Per-actuator bounds (size 3 + nj; +infinity when unbounded).
struct ActuatorLimits {
  VecX torque;  ///< |T| bound [N m], >= 0 (0: that actuator is absent)
  VecX rate;    ///< |dT/dt| bound [N m/s], > 0
  bool hasRateLimits() const;
  bool hasTorqueLimits() const;
};

/// Unbounded limits of the given size.
ActuatorLimits unlimitedActuators(int size);

/// What reaches the plant after a control period dt [s]: the commanded
/// torque saturated per axis, then moved from `previous` by at most rate dt.
/// Both steps keep every entry within its torque bound.
void applyActuatorLimits(const ActuatorLimits& limits, const ConstVectorRef& commanded,
                         const ConstVectorRef& previous, double dt, Eigen::Ref<VecX> applied);

}  // namespace srw
