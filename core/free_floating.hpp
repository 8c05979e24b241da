#pragma once
/// @file
/// The free-floating robot as a first-order system for the integrators:
/// the state y = [q (nq); u (nv)] (orderings: model.hpp) and
///   y_dot = [configurationRate(q, u); forwardDynamics(q, u, Q)].
#include "core/integrators.hpp"
#include "core/model.hpp"

namespace srw {

/// y = [q; u] from its parts.
VecX stackState(const ConstVectorRef& q, const ConstVectorRef& u);

/// State derivative under the generalised force Q (model.hpp: [F_I, T_B, tau]).
void stateDerivative(const Model& model, Data& data, const ConstVectorRef& y, const ConstVectorRef& Q,
                     Eigen::Ref<VecX> y_dot);

/// Puts the base quaternion of y back on the unit sphere.
void projectState(const Model& model, VecX& y);

/// Right-hand side for the integrators with Q held by reference (a
/// zero-order hold: change Q between integration calls). The model, data
/// and Q must outlive the returned function.
OdeRightHandSide freeFloatingRightHandSide(const Model& model, Data& data, const VecX& Q);

/// Generalised speeds u (size nv) of a robot with zero linear momentum whose
/// base turns at w_IB_B and whose joints move at q_dot: nu = [w_IB_B; q_dot]
/// (size nv - 3) and the base velocity that keeps the system centre of mass
/// at rest, v_IB = -P(q, [0; nu]) / m_total. Runs forwardKinematics.
VecX zeroLinearMomentumSpeeds(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& nu);

/// Inverse dynamics of the free-floating robot with no force on its base:
/// the base torque and joint torques [T_B (B); tau] (size nv - 3) that give
/// the base rotation and the joints the accelerations nu_dot = [w_IB_B_dot;
/// q_ddot] at speeds u (size nv), the base's translation following freely.
/// The force rows of M u_dot + Q_N = Q with F_I = 0 fix the base's linear
/// acceleration, v_dot = -(M_tr nu_dot + Q_N,t) / m_total (M_tt = m_total 1
/// for the base centre-of-mass velocity), and the remaining rows give the
/// torques: two recursive Newton-Euler passes, no mass matrix. [N m]
VecX zeroBaseForceInverseDynamics(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& u,
                                  const ConstVectorRef& nu_dot);

/// Projection hook for the integrators (normalises the quaternion).
StateProjection freeFloatingProjection(const Model& model);

}  // namespace srw
