#pragma once
/// @file
/// How the free-floating base answers the arms' motion, for a robot that
/// starts at rest (zero linear and angular momentum, no external force).
///
/// Centre of mass. With no external force and zero linear momentum the
/// system centre of mass c stays where it is, so the base position follows
/// from the attitude and the joints (a holonomic relation):
///   p_IB = c_I - R_IB c_B(q),
/// c_B(q) the system centre of mass relative to the base origin, base axes.
/// This holds in both base modes (the attitude controller applies a torque,
/// never a force).
///
/// Angular momentum. About the system centre of mass (the same about any
/// point when the linear momentum is zero), in base axes,
///   L_B = I_B(q) w_IB_B + A(q) q_dot,
/// with I_B the whole robot's rotational inertia about c and A the angular
/// momentum per joint rate with the base not rotating. Then:
/// - free base (no base torque): L = 0 for ever, so
///     w_IB_B = -I_B^-1 A q_dot = -G(q) q_dot
///   (the generalised-Jacobian relation; it equals -H_bb^-1 H_bm q_dot from
///   the base rows of the mass matrix, tested), and the attitude drifts by
///   the integral of it, which depends on the joint path only (not on its
///   timing);
/// - held base (w_IB = 0): the base torque the attitude controller must apply
///   is T_B = dL_B/dt = d/dt (A(q) q_dot) (no gravity: it scales as 1/s^2
///   when the motion is slowed by s).
///
/// The same relations from the full mass matrix (any tree, not only serial
/// arms off the base, and with the base speeds' linear part too) are in
/// free_floating.hpp (baseReactionMap, zeroMomentumSpeeds); these per-arm
/// sums are the fast path for the planner, whose finite differences
/// re-evaluate one arm at a time. The tests check one against the other.
///
/// Evaluation. All quantities of an arm depend on that arm's joints only
/// (sums over its bodies); the whole robot's follow by combining the arms'
/// sums. So a change of one arm's joints re-evaluates that arm alone
/// (`updateArm`), which keeps finite differences over all joints cheap.
/// Cost: O(bodies) with suffix sums along each arm. Base frame B at the
/// origin throughout (the relations are independent of the base pose).
#include <vector>

#include "core/model.hpp"

namespace srw {

/// Workspace of the base-motion relations (one per thread).
struct BaseMotionData {
  explicit BaseMotionData(const Model& model);

  /// Sums over one arm's bodies, base frame, base at the origin.
  struct ArmSums {
    double mass = 0.0;
    Vec3 first_moment = Vec3::Zero();   ///< sum m_k p_k [kg m]
    Mat3 second_moment = Mat3::Zero();  ///< sum I_k + m_k (|p_k|^2 1 - p_k p_k^T), about the base origin [kg m^2]
    Eigen::Matrix<double, 3, Eigen::Dynamic> H;  ///< angular momentum about the base origin per joint rate
    Eigen::Matrix<double, 3, Eigen::Dynamic> P;  ///< linear momentum per joint rate (base fixed)
  };
  std::vector<ArmSums> arm;

  // Whole robot (after combine), base axes.
  double mass = 0.0;
  Vec3 c_B = Vec3::Zero();   ///< system centre of mass relative to the base origin [m]
  Mat3 I_B = Mat3::Zero();   ///< rotational inertia about c [kg m^2]
  Eigen::Matrix<double, 3, Eigen::Dynamic> C;  ///< dc_B/dq, 3 x nj [m/rad]
  Eigen::Matrix<double, 3, Eigen::Dynamic> A;  ///< angular momentum about c per joint rate, 3 x nj
  Eigen::Matrix<double, 3, Eigen::Dynamic> G;  ///< I_B^-1 A: w_IB_B = -G q_dot for a free base

  // Scratch for one arm's kinematics.
  std::vector<Mat3> R;
  std::vector<Vec3> origin, axis, p_cm;
  std::vector<Mat3> inertia;
};

/// Re-evaluates arm `arm`'s sums at the joint angles `joints` (size nj, the
/// whole robot's joint vector; only that arm's entries are read). Call
/// `combine` afterwards.
void updateArm(const Model& model, BaseMotionData& data, int arm, const ConstVectorRef& joints);

/// Whole-robot quantities from the arms' sums (c_B, I_B, C, A, G).
void combine(const Model& model, BaseMotionData& data);

/// Every arm and combine: the relations at `joints` (size nj).
void computeBaseMotion(const Model& model, BaseMotionData& data, const ConstVectorRef& joints);

/// Free-base angular velocity w_IB_B = -G q_dot (after computeBaseMotion) [rad/s].
Vec3 freeBaseAngularVelocity(const BaseMotionData& data, const ConstVectorRef& joint_rates);

/// Held-base angular momentum L_B = A q_dot, base axes (after computeBaseMotion).
Vec3 heldBaseAngularMomentum(const BaseMotionData& data, const ConstVectorRef& joint_rates);

/// The configuration q (size nq) with the given joints and base attitude
/// whose system centre of mass is at c_I: p_IB = c_I - R_IB c_B(joints).
/// Runs computeBaseMotion.
VecX configurationWithCenterOfMass(const Model& model, BaseMotionData& data, const Mat3& R_IB, const Vec3& c_I,
                                   const ConstVectorRef& joints);

/// The system centre of mass of configuration q, in I, from the per-arm sums:
/// c_I = p_IB + R_IB c_B (runs computeBaseMotion). The same quantity as
/// free_floating.hpp's systemCenterOfMass(model, Data&, q) to round-off
/// (tested); the planner takes this one so that placing the base by c_I
/// (configurationWithCenterOfMass) uses the very sums c_I came from.
Vec3 systemCenterOfMass(const Model& model, BaseMotionData& data, const ConstVectorRef& q);

}  // namespace srw
