#pragma once
/// @file
/// The controller's coordinates and the attitude kinematics that link them to
/// the plant's state.
///
/// Control coordinates (size 3 + nj):
///   `Theta = [phi, theta, psi, joint angles arm-major]`,
/// with the base attitude as roll phi, pitch theta, yaw psi of
/// `R_IB = Rz(psi) Ry(theta) Rx(phi)` (core/rotation.hpp). The plant keeps its
/// quaternion; the angles are only the controller's coordinates, read from
/// it with `rollPitchYawFromRotation(baseRotation(q))`.
///
/// Attitude kinematics (exact, z-y-x): the base angular velocity in base axes
/// is `w_IB_B = E(phi, theta) [phi_dot, theta_dot, psi_dot]` with
///
///       | 1      0         -sin(theta)          |
///   E = | 0   cos(phi)   sin(phi) cos(theta)    |
///       | 0  -sin(phi)   cos(phi) cos(theta)    |
///
/// (w_I = psi_dot z + theta_dot Rz y + phi_dot Rz Ry x, then w_B = R_IB^T w_I).
/// det E = cos(theta): singular at pitch = +-90 deg, where the angles stop
/// being coordinates. Linearised at small angles,
/// E ~ [[1, 0, -theta], [0, 1, phi], [0, -phi, 1]]; the paper prints
/// T = [[1, 0, -theta], [0, 1, phi], [theta, 0, 1]], whose third row is a
/// misprint (reference-robot digest). The workbench uses the exact E.
///
/// Generalised forces. The power of the control torque `Tc` (conjugate to
/// Theta) must equal that of the actuators on the plant:
///   Tc . Theta_dot = T_B . w_IB_B + tau . q_dot = T_B . E Theta_dot_att + ...
/// hence `Tc_att = E^T T_B`, i.e. the base torque `T_B = E^-T Tc_att`; the
/// joint entries are the joint torques unchanged.
#include <stdexcept>

#include "core/model.hpp"

namespace srw {

/// Thrown when the pitch angle is too close to +-90 deg for the roll-pitch-yaw
/// coordinates (E singular). The executor turns it into a status.
class AttitudeSingularity : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The documented singularity margin: a pitch within 5 deg of +-90 deg ends
/// a run with the status attitude_singular. Why 5 deg: the angle-rate map
/// E^-1 grows like 1/cos(pitch) (11.5 at 85 deg) and its derivative like
/// 1/cos^2 (131); at 89.999 deg (the old limit, |cos| > 1e-6) one control
/// period turned roll and yaw by 107 deg and V by 38x: a run that is
/// numerically meaningless, then reported as completed.
constexpr double kAttitudeSingularityMarginDeg = 5.0;
/// |cos(pitch)| at or below this (sin of the margin) is treated as singular.
constexpr double kAttitudeSingularityCosine = 0.087155742747658166;  // sin(5 deg)

/// E(rpy) with w_IB_B = E rpy_dot (see the file comment). Only roll and pitch
/// enter.
Mat3 angularVelocityFromAngleRates(const Vec3& rpy);

/// dE/dt at rpy moving at rpy_dot, so that w_IB_B_dot = E rpy_ddot + E_dot
/// rpy_dot.
Mat3 angularVelocityFromAngleRatesDerivative(const Vec3& rpy, const Vec3& rpy_dot);

/// E(rpy)^-1: rpy_dot = E^-1 w_IB_B. Throws AttitudeSingularity near pitch
/// = +-90 deg.
Mat3 angleRatesFromAngularVelocity(const Vec3& rpy);

/// The control coordinates Theta (size 3 + nj) of a configuration q.
void controlCoordinates(const Model& model, const ConstVectorRef& q, Eigen::Ref<VecX> theta);

/// Theta and Theta_dot from the plant state (q, u): Theta_dot = [E^-1 w_IB_B,
/// joint rates]. Throws AttitudeSingularity near pitch = +-90 deg.
void controlState(const Model& model, const ConstVectorRef& q, const ConstVectorRef& u, Eigen::Ref<VecX> theta,
                  Eigen::Ref<VecX> theta_dot);

/// A plant configuration q and speeds u with the given control coordinates
/// and rates, base at `p_IB` moving with `v_IB` (inertial).
void plantStateFromControlState(const Model& model, const ConstVectorRef& theta, const ConstVectorRef& theta_dot,
                                const Vec3& p_IB, const Vec3& v_IB, Eigen::Ref<VecX> q, Eigen::Ref<VecX> u);

/// Angle difference a - b wrapped into (-pi, pi] (attitude errors: roll and
/// yaw wrap around; joints do not, their angles are not periodic to a
/// controller that must not take the long way round through a cable wrap).
double wrappedAngleDifference(double a, double b);

}  // namespace srw
