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
#include <Eigen/Geometry>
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

/// One arm's kinematics in base axes with the base origin at the origin
/// (workspace and intermediate result of armToolWithRecoil): the tool frame
/// X_BT, its Jacobian J_BT = [v; w] over the arm's joints (base fixed), and
/// the arm's first moment S_B = sum_k m_k p_cm,k [kg m] with dS_B/dq_arm.
struct ArmChainKinematics {
  Eigen::Isometry3d X_BT = Eigen::Isometry3d::Identity();
  Matrix6X J_BT;
  Vec3 S_B = Vec3::Zero();
  Eigen::Matrix<double, 3, Eigen::Dynamic> J_S;
};

/// ArmChainKinematics of arm `arm` at its own joints `arm_joints` (size:
/// the arm's joint count; at most 64).
void armChainKinematics(const Model& model, int arm, const ConstVectorRef& arm_joints, ArmChainKinematics& out);

/// The first moment of every body but arm `arm`'s, base axes, base origin at
/// the origin: m_0 p_cm,0 plus the other arms' S_B at `joints` (size nj;
/// arm `arm`'s entries are not read) [kg m]. The fixed part of
/// armToolWithRecoil's base placement.
Vec3 firstMomentWithoutArm(const Model& model, int arm, const ConstVectorRef& joints);

/// One arm's tool frame in I and its Jacobian over that arm's joints with
/// the base placed by the centre of mass, the other arms fixed.
///
/// Zero linear momentum keeps the system centre of mass at c_I; with the
/// base attitude R_IB held (the grasp-set search's assumption: the attitude
/// the start has) the base origin is
///   p_IB = c_I - R_IB (S_rest + S_B(q)) / m,
/// m the robot's total mass, S_rest = firstMomentWithoutArm (fixed) and
/// S_B(q) this arm's first moment. Then
///   X_IT = (R_IB R_BT, p_IB + R_IB p_BT),
///   J_IT = [R_IB (J_v - J_S / m); R_IB J_w],
/// the -J_S / m term being the base's recoil (the translation the arm's
/// own motion gives the base); the angular rows have none since the
/// attitude is held. Frames: I inertial, B base, T tool (link frame moved to
/// the tool point); units m, rad, and J_IT [m/rad; 1]. Equal to
/// configurationWithCenterOfMass followed by forward kinematics at the
/// whole joint vector (tested, and the Jacobian against central
/// differences). The hot loop of the grasp-set search: no allocation once
/// `chain` and `J_IT` have their sizes, O(arm bodies).
void armToolWithRecoil(const Model& model, int arm, const Mat3& R_IB, const Vec3& c_I, const Vec3& S_rest,
                       const ConstVectorRef& arm_joints, ArmChainKinematics& chain, Eigen::Isometry3d& X_IT,
                       Matrix6X& J_IT);

}  // namespace srw
