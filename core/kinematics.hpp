#pragma once
/// @file
/// Forward kinematics, tool poses and tool Jacobians, system centre of mass.
/// Frames and vector orderings: see model.hpp.
#include "core/model.hpp"

namespace srw {

/// Rotation base -> inertial from the quaternion stored in q[3..6] (w, x, y, z).
/// The quaternion is normalised on the fly; a zero quaternion throws.
Mat3 baseRotation(const ConstVectorRef& q);

/// One joint's rotation: R_IL = R_IJ Rot(axis_L, angle) for `body`'s joint,
/// with R_IJ the orientation of its joint frame (the parent's orientation
/// times R_PJ), and the joint axis in the same frame as R_IJ's columns.
/// A coordinate axis (Model::finalize) turns two columns only.
void rotateAboutJoint(const Body& body, const Mat3& R_IJ, double angle, Mat3& R_IL, Vec3& axis_I);

/// Computes every body's pose (R_IL, p_IL), centre of mass p_ICm, joint axis
/// in I and the joint motion subspaces S (about O = base centre of mass):
///   S_j = [ (o_j - O) x a_j ; a_j ]  for joint j with axis a_j through o_j.
/// Also each body's spatial inertia about O. Cost O(number of bodies).
void forwardKinematics(const Model& model, Data& data, const ConstVectorRef& q);

/// Pose of arm `arm`'s tool frame in I (needs forwardKinematics): the last
/// link's frame translated to the tool point.
Eigen::Isometry3d toolPose(const Model& model, const Data& data, int arm);

/// Jacobian of arm `arm`'s tool frame (needs forwardKinematics), 6 x nv:
///   [v_IT (tool point velocity in I); w_IT (tool angular velocity in I)] = J u.
/// Columns follow u (base speeds, then joints arm-major); only the base and
/// the arm's own joints are non-zero.
MatX toolJacobian(const Model& model, const Data& data, int arm);

/// Point Jacobian, 3 x nv: the velocity in I of the point of body `body`
/// that is now at p_I (needs forwardKinematics) is J u. From the joint motion
/// subspaces about O (the base centre of mass):
///   J.col(c) = S_c.linear + S_c.angular x (p_I - O)
/// for the base columns and the joints on the body's path to the base; zero
/// elsewhere. The collision checker's distance gradients are built from it.
Eigen::Matrix<double, 3, Eigen::Dynamic> pointJacobian(const Model& model, const Data& data, int body,
                                                       const Vec3& p_I);

/// Centre of mass of the whole robot in I (needs forwardKinematics) [m].
Vec3 centerOfMass(const Model& model, const Data& data);

/// Configuration rate q_dot (size nq) from speeds u (size nv):
/// p_dot = v_IB, quat_dot = 1/2 quat (x) [0, w_IB_B], joint angle rates.
void configurationRate(const Model& model, const ConstVectorRef& q, const ConstVectorRef& u, Eigen::Ref<VecX> q_dot);

/// Returns q with its quaternion normalised (q[3..6] / |q[3..6]|).
void normalizeConfiguration(const Model& model, Eigen::Ref<VecX> q);

/// The neutral configuration: base at the origin, identity attitude, all
/// joints at zero.
VecX neutralConfiguration(const Model& model);

}  // namespace srw
