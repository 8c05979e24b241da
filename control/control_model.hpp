#pragma once
/// @file
/// The controller's model of the robot, `Mc(Theta) Theta_dd = Tc` (paper eqs.
/// 16-17): nonlinear (Coriolis, centripetal) terms neglected, the matrix
/// frozen over an update interval and recomputed from the measured state.
///
/// Construction. Write the full mass matrix (core/dynamics.hpp) in blocks for
/// u = [v_IB (t: translation); w_IB_B, joint rates (r: rotation and joints)]:
///   M = [[M_tt, M_tr], [M_rt, M_rr]].
/// With `nu = [w_IB_B; q_dot] = B Theta_dot`, `B = blockdiag(E(phi, theta), 1)`
/// (control_coordinates.hpp), the kinetic energy of the r-motion is
/// 1/2 Theta_dot^T (B^T M_rr B) Theta_dot, so the mass matrix *in the control
/// coordinates* is
///   Mc = B^T M_rr B                                   (Kind::Paper),
/// and Tc is conjugate to Theta (T_B = E^-T Tc_att, tau = Tc_joints). Mapping
/// through B, rather than using the block M_rr itself, keeps the exact
/// congruence between Theta_dd and the plant's accelerations that the
/// Lyapunov argument needs (the two differ by E, which is ~1 at the paper's
/// few-degree attitudes, so the difference is small there but not zero).
///
/// Kind::Paper is the paper's model: the base translation is neglected, i.e.
/// the base is treated as if it could not translate (v_IB = 0).
///
/// Kind::ZeroLinearMomentum accounts for the base translation: with no force
/// on the base (F_I = 0, the executor's plant), the translational equations
/// M_tt v_dot + M_tr nu_dot = -(nonlinear terms) eliminate v_dot, and the
/// effective inertia of the r-motion is the Schur complement
///   M_rr - M_rt M_tt^-1 M_tr        (the same matrix as for zero linear
/// momentum, where v_IB = -M_tt^-1 M_tr nu; core's baseEliminatedInertia,
/// core/free_floating.hpp), mapped through B like above.
/// Exact up to the neglected nonlinear terms; not the paper's.
///
/// Both depend on the joint angles and on roll and pitch only (M_rr is in
/// base axes; M_tt = m I, so the Schur term is rotation-invariant).
#include "core/model.hpp"

namespace srw {

enum class ControlModelKind {
  Paper,               ///< B^T M_rr B: base translation neglected (the paper's eqs. 16-17)
  ZeroLinearMomentum,  ///< B^T (M_rr - M_rt M_tt^-1 M_tr) B: base translation eliminated
};

/// Mc (size 3 + nj, symmetric positive definite) at configuration q into Mc.
/// Uses data as workspace (runs massMatrix). E, hence Mc, loses rank at pitch
/// +-90 deg; the executor stops before (AttitudeSingularity).
void controlMassMatrix(const Model& model, Data& data, const ConstVectorRef& q, ControlModelKind kind, MatX& Mc);

/// "paper" / "zero_linear_momentum".
const char* controlModelName(ControlModelKind kind);

}  // namespace srw
