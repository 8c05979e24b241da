#pragma once
/// @file
/// The cooperative detumble controller: after the capture, the three arms
/// bring the target to rest relative to the base and the base's attitude
/// back to its set-point, within the joint and base torque limits, without
/// squeezing the target.
///
/// The law (evaluated at each control instant from the measured state):
///  1. Target wrench. The target's twist relative to the base, at its centre
///     of mass, in I: v_rel = v_Cm - (v_B + w_B x (p_Cm - p_B)),
///     w_rel = w_T - w_B. The wrench the target needs to come to rest
///     relative to the base, with its gyroscopic term compensated:
///       W = -[m k_v v_rel; I_I k_w w_rel] + [0; w_T x I_I w_T]   (about Cm, in I),
///     so that, were the wrench realised, v_rel and w_rel decay at the rates
///     k_v, k_w (1/s) apart from the base's own acceleration.
///  2. Distribution over the grasps with the grasp matrix G
///     (core/closed_chain.hpp): f = G^+ W + (1 - G^+ G) f_squeeze, the
///     minimum-norm wrenches that give W plus a chosen internal part, a
///     squeeze of `squeeze_force` N per grasp pointing from each grasp to
///     the centre of mass (0: none), projected onto G's null space so that
///     it does not change W.
///  3. Joint torques: tau_i = J_i^T (f_i + Lambda_i a_i) (J_i: arm i's
///     columns of its tool Jacobian; Lambda_i = (J_i M_i^-1 J_i^T)^-1 the
///     arm's operational-space inertia at the tool, M_i its joint-space
///     inertia; a_i the target's commanded relative acceleration
///     [-k_v v_rel; -k_w w_rel] carried rigidly to the grasp point): the
///     torques that make the tool exert f_i while the arm itself follows
///     the target. Plus the tree's velocity-product terms at the joints and
///     a damping of each arm's self-motion in the dynamically consistent
///     null space, -(1 - J_i^T Jbar_i^T) d_self q_dot_i with
///     Jbar_i = M_i^-1 J_i^T Lambda_i, which exerts no wrench at the tool.
///  4. Base torque: the paper's law on the base attitude (reference-robot
///     digest), with the control model's mass matrix replaced by the locked
///     captured system's: e = rpy_d - rpy, e_dot = -E^-1 w_B, s = e_dot + K e,
///     Tc = E^T I_lock E (K e_dot + Lambda s), T_B = E^-T Tc, with I_lock the
///     inertia of robot plus target, frozen rigid, about their centre of
///     mass, in base axes. Under the paper's own assumptions (the system a
///     rigid body, nonlinear terms neglected, the inertia frozen over an
///     update) this gives V = 1/2 s^T K s, V_dot = -s^T K Lambda s <= 0, the
///     paper's result. What changed: the inertia (the captured system's) and
///     the joints, which are no longer tracked but act through step 1; that
///     their coupling leaves the loop stable is claimed from the tests (a
///     seeded battery of tumbles), not proved.
///  5. Saturation: the joint torques are scaled down together by one factor
///     when any exceeds its limit, and the base torque likewise; a common
///     factor keeps the direction of the commanded grasp wrenches, so the
///     commanded internal part shrinks with them and stays bounded.
#include <vector>

#include "core/closed_chain.hpp"

namespace srw {

struct DetumbleGains {
  double k_linear = 0.5;    ///< k_v [1/s]
  double k_angular = 0.5;   ///< k_w [1/s]
  Vec3 K = Vec3::Constant(0.5);       ///< base attitude law K (diagonal) [1/s]
  Vec3 Lambda = Vec3::Constant(1.0);  ///< base attitude law Lambda (diagonal) [1/s]
  double self_motion_damping = 5.0;   ///< d_self [N m s/rad]
  double squeeze_force = 0.0;         ///< [N] per grasp
};

struct DetumbleLimits {
  double joint_torque = 50.0;  ///< [N m], every joint; <= 0: none
  Vec3 base_torque = Vec3::Constant(100.0);  ///< [N m] about the base axes; <= 0: none
};

/// What the law commanded at one instant.
struct DetumbleCommand {
  VecX Q;                 ///< generalised force for the closed chain (size model.nv)
  Vec6 target_wrench;     ///< W as commanded (before saturation)
  VecX grasp_wrenches;    ///< f (6 per weld) as commanded, after saturation
  double joint_scale = 1.0;  ///< saturation factor applied to the joint torques
  double base_scale = 1.0;   ///< same for the base torque
  Vec3 attitude_error = Vec3::Zero();  ///< e = rpy_d - rpy [rad]
};

/// Evaluates the law at (q, u) (closed-chain coordinates) for the base
/// attitude set-point rpy_d [rad]. data is scratch (kinematics).
DetumbleCommand cooperativeDetumble(const ClosedChainModel& model, ClosedChainData& data, const ConstVectorRef& q,
                                    const ConstVectorRef& u, const Vec3& rpy_setpoint, const DetumbleGains& gains,
                                    const DetumbleLimits& limits);

/// Inertia of robot plus target frozen rigid, about their common centre of
/// mass, in base axes [kg m^2]. Needs data.robot's massMatrix current at q.
Mat3 lockedInertia(const ClosedChainModel& model, const ClosedChainData& data, const ConstVectorRef& q);

/// The target's twist relative to the base at its centre of mass, in I:
/// [v_rel; w_rel]. Needs data.robot's forward kinematics current at q.
Vec6 targetRelativeTwist(const ClosedChainModel& model, const ClosedChainData& data, const ConstVectorRef& q,
                         const ConstVectorRef& u);

}  // namespace srw
