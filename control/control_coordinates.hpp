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
/// Attitude kinematics: `w_IB_B = E(phi, theta) Theta_dot_att`, E, its
/// inverse, its derivative and the singularity at pitch = +-90 deg
/// (AttitudeSingularity, kAttitudeSingularityMarginDeg) are core's
/// (core/rotation.hpp), shared with planning and tuning.
///
/// Generalised forces. The power of the control torque `Tc` (conjugate to
/// Theta) must equal that of the actuators on the plant:
///   Tc . Theta_dot = T_B . w_IB_B + tau . q_dot = T_B . E Theta_dot_att + ...
/// hence `Tc_att = E^T T_B`, i.e. the base torque `T_B = E^-T Tc_att`; the
/// joint entries are the joint torques unchanged.
#include "core/model.hpp"
#include "core/rotation.hpp"

namespace srw {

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
