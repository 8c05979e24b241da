#pragma once
/// @file
/// The robot description (immutable `Model`) and the workspace one evaluation
/// writes (`Data`), after Pinocchio's Model/Data split.
///
/// Conventions used everywhere in the workbench (documented once, here):
///
/// Frames. `I` is the inertial frame. `B` is the base frame: origin at the base
/// centre of mass, axes along the base principal axes. Every link frame has
/// its origin at its inboard joint (hinge). Names carry frames, Drake style:
/// `p_IL` = position of L's origin in I, `R_IL` = rotation taking L
/// components to I components.
///
/// Configuration `q` (size `nq = 7 + nj`):
///   `[p_IB (3, m), quat_IB (4: w, x, y, z; unit), joint angles (nj, rad)]`.
/// Generalised speeds `u` (size `nv = 6 + nj`):
///   `[v_IB (3, m/s: base centre-of-mass velocity, components in I),
///     w_IB_B (3, rad/s: base angular velocity, components in B),
///     joint rates (nj, rad/s)]`.
/// Generalised forces `Q` (size nv) are dual to `u`:
///   `[F_I (3, N: force at the base centre of mass, in I),
///     T_B (3, N m: torque on the base, in B), joint torques (nj, N m)]`.
/// Joints are numbered arm-major: arm 1 joints 1..m_1, then arm 2, and so on;
/// joint `k` of the whole robot has velocity index `6 + k`.
///
/// Spatial vectors are `[linear; angular]` (Pinocchio's order), with
/// components in I and the linear part taken at a reference point `O` fixed
/// in I that coincides with the base centre of mass at the instant of
/// evaluation.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace srw {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;
/// Read-only view of a vector or a segment of one, without a copy.
using ConstVectorRef = Eigen::Ref<const VecX>;

/// A collision primitive attached to a body, in that body's frame. The
/// dynamics ignore it; the collision library reads it.
struct CollisionShape {
  enum class Type { Capsule, Cylinder, Box, Sphere };
  Type type = Type::Sphere;
  double radius = 0.0;    ///< capsule, cylinder, sphere [m]
  Vec3 from = Vec3::Zero();  ///< capsule segment start [m]
  Vec3 to = Vec3::Zero();    ///< capsule segment end [m]
  Vec3 center = Vec3::Zero();  ///< cylinder, box, sphere centre [m]
  Vec3 axis = Vec3::UnitZ();   ///< cylinder axis (unit)
  double length = 0.0;         ///< cylinder length along its axis [m]
  Vec3 size = Vec3::Zero();    ///< box edge lengths along the body axes [m]
  Mat3 R_BodyShape = Mat3::Identity();  ///< box orientation in the body
};

/// Optional per-joint limits; an absent limit means none.
struct JointLimits {
  std::optional<double> position_min;  ///< [rad]
  std::optional<double> position_max;  ///< [rad]
  std::optional<double> rate;          ///< |q_dot| bound [rad/s]
  std::optional<double> torque;        ///< |tau| bound [N m]
};

/// One rigid body of the tree: the base (index 0) or a link.
struct Body {
  std::string name;  ///< unique, e.g. "base", "arm2/link5"
  int parent = -1;   ///< parent body index; -1 for the base
  int arm = -1;      ///< arm index; -1 for the base
  int joint = -1;    ///< joint index 0..nj-1 (velocity index 6 + joint); -1 for the base

  // Joint: the body frame L relative to its parent frame P is
  //   R_PL = R_PJ * Rot(axis_L, q),  p_PL = p_PJ.
  Vec3 p_PJ = Vec3::Zero();        ///< joint position in the parent frame [m]
  Mat3 R_PJ = Mat3::Identity();    ///< body axes relative to parent at q = 0
  bool R_PJ_is_identity = true;    ///< derived by Model::finalize (skips a product)
  int axis_coordinate = -1;        ///< 0/1/2 when axis_L = +-e_x/y/z exactly, else -1 (finalize)
  double axis_sign = 1.0;          ///< sign of that coordinate axis
  Vec3 axis_L = Vec3::UnitZ();     ///< unit joint axis (same in L and in J)
  JointLimits limits;

  double mass = 0.0;                  ///< [kg]
  Vec3 p_LCm = Vec3::Zero();          ///< centre of mass in the body frame [m]
  Mat3 I_Cm_L = Mat3::Zero();         ///< inertia about the centre of mass, body axes [kg m^2]

  std::vector<CollisionShape> collision;
};

/// A serial arm hanging off the base.
struct Arm {
  std::string name;
  std::vector<int> bodies;  ///< body indices from the mount outwards
  int first_joint = 0;      ///< joint index of its first joint
  Vec3 p_LTool = Vec3::Zero();  ///< tool point in the last link's frame [m]
  /// Pairs of this arm's link names the collision checker never tests.
  std::vector<std::pair<std::string, std::string>> allowed_collisions;
};

/// The robot description. Immutable after loading; share it freely across
/// threads. Built by `loadRobotFile` (or by hand followed by `finalize`).
struct Model {
  std::string name;
  std::string source;  ///< file it was loaded from, for messages
  std::vector<Body> bodies;  ///< bodies[0] is the base; parents precede children
  std::vector<Arm> arms;

  int nj = 0;  ///< number of joints
  int nq = 7;  ///< configuration size, 7 + nj
  int nv = 6;  ///< generalised-speed size, 6 + nj
  double total_mass = 0.0;  ///< [kg]

  /// Velocity index -> parent velocity index in the kinematic tree; the six
  /// base speeds form a chain at the root (-1 above index 0). Used by the
  /// sparse (no fill-in) factorisation of the mass matrix.
  std::vector<int> dof_parent;
  /// Velocity index -> first velocity index of its serial chain: the arm's
  /// first joint for a joint, 0 for a base speed. The ancestors of joint
  /// index k are then the contiguous ranges [chain_start, k) and [0, 6).
  std::vector<int> dof_chain_start;
  /// joint index -> body index
  std::vector<int> joint_body;

  /// Checks the tree's consistency and derives nj, nq, nv, total_mass,
  /// dof_parent and joint_body. Throws std::invalid_argument on misuse.
  void finalize();

  int jointVelocityIndex(int joint) const { return 6 + joint; }
  int jointConfigIndex(int joint) const { return 7 + joint; }
  /// Index of a body by its full name; -1 when absent.
  int bodyIndex(const std::string& name) const;
};

/// Workspace for one evaluation. Create one per thread with `Data(model)`,
/// and use it only with that model. Quantities are valid after the
/// algorithm that documents them has run; they are outputs: read them, copy
/// them, but do not write into them (massMatrix, for one, writes only the
/// structurally non-zero entries of M and relies on the zeros of the rest).
struct Data {
  explicit Data(const Model& model);

  // forwardKinematics
  std::vector<Mat3> R_IL;   ///< body orientation
  std::vector<Vec3> p_IL;   ///< body frame origin in I [m]
  std::vector<Vec3> p_ICm;  ///< body centre of mass in I [m]
  std::vector<Vec3> axis_I; ///< joint axis of each body, in I (base: unused)
  Matrix6X S;  ///< motion subspace of each joint (column = velocity index), about O

  // Spatial inertias about O, in I, stored compactly: mass, first moment
  // h = m (c - O), and rotational inertia about O.
  struct SpatialInertia {
    double mass = 0.0;
    Vec3 h = Vec3::Zero();
    Mat3 I_O = Mat3::Zero();
  };
  std::vector<SpatialInertia> inertia;    ///< of each body
  std::vector<SpatialInertia> composite;  ///< of each body's subtree (massMatrix)

  // Recursive Newton-Euler
  std::vector<Vec6> V;  ///< spatial velocity of each body [m/s; rad/s]
  std::vector<Vec6> A;  ///< spatial acceleration of each body
  std::vector<Vec6> f;  ///< subtree spatial force about O [N; N m]

  MatX M;        ///< mass matrix, nv x nv (massMatrix)
  VecX Q_N;      ///< nonlinear (Coriolis, centripetal) term (nonlinearEffects)
  VecX tau;      ///< output of inverseDynamics
  /// Factor of M = U D U^T (factorMassMatrix): U unit upper triangular
  /// with the tree's sparsity (its unit diagonal is implied; the stored
  /// diagonal holds D), D also kept as 1 / D. Entries below the diagonal
  /// are scratch.
  MatX U;
  VecX D_inverse;
  VecX u_dot;    ///< output of forwardDynamics
};

}  // namespace srw
