#pragma once
/// @file
/// The full nonlinear free-floating dynamics by Kane's method,
///   M(q) u_dot = Q - Q_N(q, u)        (paper eq. 15),
/// evaluated with the tree's recursive structure.
///
/// Kane's method here. The partial velocity of body k with respect to the
/// generalised speed u_r is the spatial vector S_r (joint r's motion subspace
/// about O, model.hpp) when r lies on the path from the root to k, and zero
/// otherwise; the base speeds have partial velocities B = diag(1, R_IB).
/// Kane's generalised inertia force for u_r is
///   F*_r = -sum_k S_r . (I_k A_k + V_k x* I_k V_k),
/// the sum running over the bodies outboard of r only. Accumulating the
/// bracket from the leaves inwards (f_parent += f_child) evaluates every F*_r
/// in O(n); this is the Newton-Euler recursion, and its u_dot-part gives
///   M_rs = sum_k S_r . I_k S_s = S_r . Ic_max(r,s) S_s
/// with Ic the composite inertia of a subtree (the composite-rigid-body
/// recursion). Generalised active forces: Q = [F_I, T_B, joint torques].
/// No term is neglected. Frames, units and orderings: see model.hpp.
#include "core/model.hpp"

namespace srw {

/// Mass matrix M(q) (nv x nv, symmetric positive definite) into data.M.
/// Runs forwardKinematics. Cost O(n d) for n bodies of tree depth d.
const MatX& massMatrix(const Model& model, Data& data, const ConstVectorRef& q);

/// Nonlinear term Q_N(q, u) (size nv) into data.Q_N: the generalised
/// inertia force at u_dot = 0 (centripetal, Coriolis, gyroscopic).
/// Runs forwardKinematics.
const VecX& nonlinearEffects(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& u);

/// Inverse dynamics: the generalised force Q = M u_dot + Q_N (size nv) that
/// produces u_dot, into data.tau. O(n). Runs forwardKinematics.
const VecX& inverseDynamics(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& u,
                            const ConstVectorRef& u_dot);

/// Forward dynamics: u_dot = M^-1 (Q - Q_N), into data.u_dot. M is factored
/// in the tree's sparsity (factorMassMatrix), never inverted. Runs
/// forwardKinematics, massMatrix and nonlinearEffects.
const VecX& forwardDynamics(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& u,
                            const ConstVectorRef& Q);

/// Factors data.M = U D U^T (U unit upper triangular, D diagonal) into
/// data.U and data.D_inverse: the square-root-free Cholesky factorisation
/// taken from the last index up (Featherstone's L^T D L with L = U^T), which
/// keeps the tree's sparsity: U(i, k) != 0 only when i is an ancestor of k,
/// so the arm-arm blocks stay zero and the cost is O(n d^2) for depth d
/// instead of O(n^3). Throws std::runtime_error if M is not positive
/// definite.
void factorMassMatrix(const Model& model, Data& data);

/// Solves M x = b with the factor from factorMassMatrix; b is overwritten.
void solveMassMatrix(const Model& model, const Data& data, Eigen::Ref<VecX> b);

/// The two halves of that solve, M^-1 = U^-T D^-1 U^-1: b <- U^-1 b and
/// b <- U^-T b. U^-1 keeps a right-hand side that is zero outside one arm
/// and the base zero on the other arms (its updates run toward the root),
/// which the closed-chain Schur complement J M^-1 J^T = Y^T D^-1 Y with
/// Y = U^-1 J^T exploits (core/closed_chain.hpp).
void solveUnitUpper(const Model& model, const Data& data, Eigen::Ref<VecX> b);
void solveUnitUpperTransposed(const Model& model, const Data& data, Eigen::Ref<VecX> b);

/// Kinetic energy 1/2 sum_k V_k . I_k V_k [J]. Runs forwardKinematics.
double kineticEnergy(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& u);

/// Momenta of the whole robot, components in I.
struct Momentum {
  Vec3 linear;          ///< [kg m/s]
  Vec3 angular_about_com;  ///< about the system centre of mass [kg m^2/s]
  Vec3 com;             ///< system centre of mass [m]
};
/// Linear momentum and angular momentum about the system centre of mass.
/// Runs forwardKinematics.
Momentum momentum(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& u);

}  // namespace srw
