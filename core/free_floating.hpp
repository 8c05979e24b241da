#pragma once
/// @file
/// The free-floating robot: as a first-order system for the integrators,
/// and the base physics every layer shares (planning, control, tuning), here
/// once.
///
/// State. y = [q (nq); u (nv)] (orderings: model.hpp) and
///   y_dot = [configurationRate(q, u); forwardDynamics(q, u, Q)].
///
/// Base physics. Write the mass matrix in blocks for u = [u_b; q_dot], u_b =
/// [v_IB (I); w_IB_B (B)] the base speeds (6) and q_dot the joint rates (nj):
///   M = [[M_bb, M_bj], [M_jb, M_jj]],   M u_dot + Q_N = Q.
/// With the translation t = v_IB (3) and r = [w_IB_B; q_dot] (nv - 3) the
/// same blocks are M_tt = m_total 1, M_tr, M_rr. The momentum of the whole robot is
/// M_b u (its rows 0..2 the linear momentum, in I; rows 3..5 the angular
/// momentum about the base origin, in B), so
/// - zero momentum (no external force or torque, robot starting at rest):
///     u_b = J_bm q_dot,  J_bm = -M_bb^-1 M_bj (baseReactionMap);
/// - zero linear momentum with the base turning freely or under control:
///     v_IB = -M_tr r / m_total (zeroLinearMomentumSpeeds);
/// - the inertia the joints (or the joints and the base rotation) feel when
///   no force acts on the eliminated base speeds is the Schur complement
///     M_jj - M_jb M_bb^-1 M_bj     (baseEliminatedInertia, Base: the
///                                   generalised inertia matrix, Umetani &
///                                   Yoshida 1989),
///     M_rr - M_rt M_tt^-1 M_tr     (Translation),
///   both symmetric positive definite; they are the inverses of the
///   corresponding diagonal blocks of M^-1.
/// The system centre of mass is systemCenterOfMass; the per-arm fast path for
/// its Jacobian and the angular momentum map is base_motion.hpp.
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

/// The system centre of mass of configuration q, components in I [m]:
/// c_I = sum_k m_k p_ICm,k / m_total. Runs forwardKinematics (data.p_ICm).
Vec3 systemCenterOfMass(const Model& model, Data& data, const ConstVectorRef& q);

/// The base-reaction map J_bm = -M_bb^-1 M_bj (6 x nj): the base speeds
/// [v_IB (I, m/s); w_IB_B (B, rad/s)] per joint rate [rad/s] that keep the
/// robot's linear and angular momentum zero. Its angular rows are -G of
/// base_motion.hpp (the generalised Jacobian's base part). Runs massMatrix.
Eigen::Matrix<double, 6, Eigen::Dynamic> baseReactionMap(const Model& model, Data& data, const ConstVectorRef& q);

/// Generalised speeds u (size nv) of the robot at zero momentum (linear and
/// angular) whose joints move at joint_rates (size nj): u = [J_bm q_dot;
/// q_dot]. Runs massMatrix.
VecX zeroMomentumSpeeds(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& joint_rates);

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

/// Inverse dynamics of the free-floating robot with no force and no torque on
/// its base (a free base, e.g. reaction wheels off): the joint torques tau
/// (size nj, N m) that give the joints the accelerations joint_accelerations
/// (size nj) at speeds u (size nv), the base moving as the zero base wrench
/// makes it, u_b_dot = -M_bb^-1 (M_bj q_ddot + Q_N,b). Equals
/// H* q_ddot + c* with H* the base-eliminated inertia (Base). One mass
/// matrix (its 6 x 6 base block) and two recursive Newton-Euler passes.
VecX zeroBaseWrenchInverseDynamics(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& u,
                                   const ConstVectorRef& joint_accelerations);

/// Which base speeds baseEliminatedInertia eliminates.
enum class BaseElimination {
  Translation,  ///< v_IB: the inertia of r = [w_IB_B; q_dot] (size nv - 3) under zero base force
  Base,         ///< v_IB and w_IB_B: the inertia of q_dot (size nj) under zero base wrench
};

/// The base-eliminated inertia (file comment): M_rr - M_rt M_tt^-1 M_tr
/// (Translation) or M_jj - M_jb M_bb^-1 M_bj (Base), symmetric positive
/// definite [kg m^2 for rotations and joints], into inertia. Independent of
/// the base position, and of the base attitude for Translation's joint
/// block (M_tt = m 1). Runs massMatrix.
void baseEliminatedInertia(const Model& model, Data& data, const ConstVectorRef& q, BaseElimination eliminated,
                           MatX& inertia);

/// The Schur complement S_22 - S_21 S_11^-1 S_12 of a symmetric positive
/// definite matrix S split after its first `eliminated` rows and columns:
/// the inertia of the remaining coordinates when no generalised force acts
/// on the first ones (the control model's attitude, for one). Symmetrised
/// after round-off. Throws std::invalid_argument on a bad split and
/// std::runtime_error when S_11 is not positive definite.
MatX eliminateLeadingCoordinates(const MatX& S, int eliminated);

/// Projection hook for the integrators (normalises the quaternion).
StateProjection freeFloatingProjection(const Model& model);

}  // namespace srw
