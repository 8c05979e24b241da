#pragma once
/// @file
/// Closed-chain dynamics: the robot tree (model.hpp) plus a free rigid body
/// (the captured target, free_body.hpp), with each closed grasp a rigid
/// six-dimensional weld between an arm's tool frame and a grasp frame G
/// fixed in the target.
///
/// Coordinates (sizes nq = robot.nq + 7, nv = robot.nv + 6):
///   q = [q_robot; p_ICm (3, target centre of mass in I); quat_IT (4, w x y z)]
///   u = [u_robot; v_ICm (3, in I); w_IT_T (3, in T)]
///   Q = [Q_robot; F_I (3, force at the target's centre of mass, in I);
///        T_T (3, torque on the target, in T)]
/// (the target enters exactly like the robot base: model.hpp).
///
/// Weld i between arm a's tool frame E and the grasp frame G_i:
///   position error  e_p = p_IE - p_IG   (m, in I)
///   rotation error  e_R = log(R_IE R_IG^T)  (rad, rotation vector in I)
/// stacked [e_p; e_R] per weld into e (size nc = 6 x welds). Their rate is
/// J u with J = [J_E, -J_G]: J_E the tool Jacobian (kinematics.hpp), J_G
/// the handle point's [v; w] in I. The constraint force on the system is
/// J^T lambda; -lambda_i = [f; n] is the wrench the tool of weld i exerts
/// on the target, force f at the grasp point, both in I ("grasp wrench").
///
/// Forward dynamics solve M u_dot = Q - Q_N + J^T lambda, J u_dot = -J_dot u
/// - (stabilisation). Two formulations:
///  - RangeSpace (default): u_dot = u_free + M^-1 J^T lambda with u_free the
///    open tree's accelerations and lambda from the Schur complement
///    S = J M^-1 J^T (nc x nc, the operational-space inverse inertia of the
///    welds). It reuses the tree's sparse factor M = U D U^T (dynamics.hpp):
///    S = Y^T D^-1 Y with Y = U^-1 J^T, whose columns for weld i stay zero
///    outside the base and arm i, so the extra cost is nc half-solves that
///    touch one arm each, the blocks of S, an nc x nc solve and one more
///    half-solve for M^-1 J^T lambda: much cheaper than the 51 x 51 KKT
///    matrix, and it gives lambda directly.
///  - NullSpace: a rank-revealing QR of J^T gives a basis Z of the motions
///    the welds allow (33 - rank columns, 15 for three regular grasps); the
///    reduced equations Z^T M Z nu_dot = Z^T (Q - Q_N - M u_p) with u_p the
///    minimum-norm particular solution. Independent of the Schur route; the
///    tests use it to check the default.
/// The 18 rows of three welds are independent away from singular arm
/// postures. When an arm is singular S loses rank (its pivoted LDLT, on S
/// scaled to unit diagonal, has a pivot below the tolerance): the Schur
/// solve then switches to the truncated pseudo-inverse of the scaled S and
/// the status says SingularGrasp; the null-space route drops the dependent
/// rows (its QR's rank). The motion is still the constrained one; lambda is
/// then the minimum-norm (scaled) split between the dependent rows, and a
/// constraint acceleration the singular arm cannot produce is dropped, not
/// answered with an unbounded force.
///
/// Drift. Forward dynamics hold the constraint accelerations at zero; the
/// positions and velocities would drift by integration error, so after each
/// integration step `projectClosedChainState` puts the state back on the
/// constraint manifold: Newton steps on e(q) = 0 with the M-weighted
/// minimum-norm correction dq = -M^-1 J^T S^-1 e (an internal displacement:
/// it keeps the system's centre of mass to first order), then the
/// velocities by the M-orthogonal projection u <- u - M^-1 J^T S^-1 J u,
/// which is an internal impulse and conserves linear and angular momentum
/// exactly. Optional Baumgarte terms (2 alpha e_dot + alpha^2 e) are
/// available but off by default; projection alone keeps the drift at
/// rounding level (1e-12 m) for any step size.
#include <vector>

#include "core/dynamics.hpp"
#include "core/free_body.hpp"
#include "core/model.hpp"

namespace srw {

/// One closed grasp: arm `arm`'s tool frame welded to the grasp frame
/// X_TG (pose of G in the target frame T).
struct GraspWeld {
  int arm = -1;
  Eigen::Isometry3d X_TG = Eigen::Isometry3d::Identity();
};

/// The robot, the target and the closed grasps. Immutable; holds a
/// reference to the robot model, which must outlive it. A grasp that closes
/// later is a new ClosedChainModel with one more weld (they are cheap).
struct ClosedChainModel {
  ClosedChainModel(const Model& robot, FreeBody target, std::vector<GraspWeld> welds);

  const Model& robot;
  FreeBody target;
  std::vector<GraspWeld> welds;
  int nq = 0;  ///< robot.nq + 7
  int nv = 0;  ///< robot.nv + 6
  int nc = 0;  ///< 6 x welds

  int targetConfigIndex() const { return robot.nq; }
  int targetVelocityIndex() const { return robot.nv; }
};

enum class ClosedChainMethod { RangeSpace, NullSpace };

/// Whether the welds' rows were independent at the last evaluation.
enum class GraspStatus { Regular, SingularGrasp };

struct ClosedChainOptions {
  ClosedChainMethod method = ClosedChainMethod::RangeSpace;
  /// Rows count as dependent when the Jacobi-scaled Schur complement's
  /// smallest LDLT pivot (or the QR's) falls below this times the largest.
  double singular_tolerance = 1e-10;
  double baumgarte_rate = 0.0;  ///< alpha [1/s]; 0: off (projection instead)
};

/// Workspace for the closed-chain algorithms (one per thread).
struct ClosedChainData {
  explicit ClosedChainData(const ClosedChainModel& model);

  Data robot;             ///< the tree's workspace (kinematics, M, factor)
  MatX J;                 ///< constraint Jacobian, nc x nv
  VecX bias;              ///< J_dot u (nc), the constraints' velocity-product acceleration
  VecX error;             ///< e(q) (nc), see the file comment
  MatX Minv_JT;           ///< M^-1 J^T, nv x nc (projection and impulse; not forward dynamics)
  MatX Y;                 ///< U^-1 J_robot^T, robot.nv x nc (RangeSpace forward dynamics)
  MatX S;                 ///< J M^-1 J^T, nc x nc
  VecX lambda;            ///< constraint force multipliers (nc)
  VecX u_dot;             ///< closed-chain accelerations (nv)
  GraspStatus status = GraspStatus::Regular;
  int rank = 0;           ///< numerical rank of the weld rows
  double smallest_pivot_ratio = 1.0;  ///< smallest / largest scaled pivot
};

/// Target state from the closed-chain configuration and speeds.
FreeBodyState targetState(const ClosedChainModel& model, const ConstVectorRef& q, const ConstVectorRef& u);
/// Writes a target state into q and u (their target segments).
void setTargetState(const ClosedChainModel& model, const FreeBodyState& state, Eigen::Ref<VecX> q,
                    Eigen::Ref<VecX> u);

/// The grasp frame of weld `weld` in I for the target state in q.
Eigen::Isometry3d graspFramePose(const ClosedChainModel& model, const ConstVectorRef& q, int weld);

/// Kinematics of the welds at (q, u): data.error, data.J and data.bias. Runs
/// the robot's forwardKinematics and Newton-Euler (nonlinearEffects), so
/// data.robot.Q_N is current too.
void weldKinematics(const ClosedChainModel& model, ClosedChainData& data, const ConstVectorRef& q,
                    const ConstVectorRef& u);

/// Constrained forward dynamics: data.u_dot, data.lambda, data.status (see
/// the file comment for the two methods).
const VecX& closedChainForwardDynamics(const ClosedChainModel& model, ClosedChainData& data,
                                       const ConstVectorRef& q, const ConstVectorRef& u, const ConstVectorRef& Q,
                                       const ClosedChainOptions& options = {});

/// The closed-chain mass matrix blockdiag(M_robot, m 1, I_Cm_T) (nv x nv).
MatX closedChainMassMatrix(const ClosedChainModel& model, ClosedChainData& data, const ConstVectorRef& q);

/// Grasp wrenches -lambda_i (6 per weld, [force at the grasp point; torque],
/// in I): what each tool exerts on the target at the last forward dynamics.
VecX graspWrenches(const ClosedChainModel& model, const ClosedChainData& data);

/// Configuration rate of the whole system (size nq) from u (size nv).
void closedChainConfigurationRate(const ClosedChainModel& model, const ConstVectorRef& q, const ConstVectorRef& u,
                                  Eigen::Ref<VecX> q_dot);

/// q displaced by the velocity-space step dq (size nv): base and target
/// rotate by exp(dq_angular) in their own axes, the rest adds.
void integrateConfiguration(const ClosedChainModel& model, Eigen::Ref<VecX> q, const ConstVectorRef& dq);

struct ProjectionResult {
  int iterations = 0;
  double position_error = 0.0;  ///< max |e_p| after projection [m]
  double rotation_error = 0.0;  ///< max |e_R| after projection [rad]
  GraspStatus status = GraspStatus::Regular;
};

/// Puts (q, u) back on the constraint manifold (file comment): quaternions
/// normalised, Newton iterations until |e| <= tolerance (at most
/// max_iterations), then the M-orthogonal velocity projection.
ProjectionResult projectClosedChainState(const ClosedChainModel& model, ClosedChainData& data, Eigen::Ref<VecX> q,
                                         Eigen::Ref<VecX> u, double tolerance = 1e-13, int max_iterations = 10);

/// Gives (q, u) the momentum `momentum` (linear, and angular about the
/// system's centre of mass, in I) by adding to u the rigid motion of the
/// whole system (every body the same twist about the centre of mass, joints
/// still: a motion every weld allows), the smallest change of u in the
/// kinetic-energy metric that does it. For after a projection that moved q
/// at fixed u by more than rounding (a grasp closing a millimetre gap),
/// which changes the momentum by O(|dq| |u|); the welds' own impulses and
/// velocity projection conserve it already.
void restoreMomentum(const ClosedChainModel& model, ClosedChainData& data, const ConstVectorRef& q,
                     Eigen::Ref<VecX> u, const Momentum& momentum);

/// Kinetic energy of robot and target [J].
double closedChainKineticEnergy(const ClosedChainModel& model, ClosedChainData& data, const ConstVectorRef& q,
                                const ConstVectorRef& u);

/// Linear momentum and angular momentum about the centre of mass of robot
/// plus target, in I (same struct as the robot's, dynamics.hpp).
Momentum closedChainMomentum(const ClosedChainModel& model, ClosedChainData& data, const ConstVectorRef& q,
                             const ConstVectorRef& u);

// ---------------------------------------------------------------------------
// Grasp matrix and the internal-force split.

/// Grasp matrix G (6 x 6k) for grasp points p_I (in I) and the target's
/// centre of mass p_ICm: the wrench about the centre of mass of the grasp
/// wrenches w = [f_1; n_1; ...] is G w, G_i = [[1, 0], [[p_i - p_ICm]x, 1]].
MatX graspMatrix(const std::vector<Vec3>& p_I_grasps, const Vec3& p_ICm);

/// Split of grasp wrenches into the part that moves the target
/// (G^+ G w, the minimum-norm wrenches giving the same net wrench) and the
/// internal, squeezing part ((1 - G^+ G) w, in the null space of G).
struct GraspWrenchSplit {
  VecX manipulating;
  VecX internal;
  Vec6 net;  ///< G w: [force; torque about the centre of mass], in I
};
GraspWrenchSplit splitGraspWrenches(const MatX& grasp_matrix, const ConstVectorRef& wrenches);

// ---------------------------------------------------------------------------
// The capture impulse.

/// Result of an impulsive constraint on a system with mass matrix M.
struct ImpulseResult {
  VecX delta_u;          ///< velocity jump
  VecX impulse;          ///< Lambda (J^T Lambda is the generalised impulse) [N s; N m s]
  double energy_lost = 0.0;  ///< [J], >= 0
  GraspStatus status = GraspStatus::Regular;
};

/// Perfectly inelastic rigid impact: M delta_u = J^T Lambda with
/// J (u + delta_u) = 0, so Lambda = -(J M^-1 J^T)^-1 J u and the energy lost
/// is 1/2 (J u)^T (J M^-1 J^T)^-1 (J u). Generic in (M, J): dense solves.
ImpulseResult rigidImpulse(const MatX& M, const MatX& J, const ConstVectorRef& u,
                           double singular_tolerance = 1e-10);

/// The capture impulse of the welds of `model` at (q, u), on the tree's
/// factor (same result as rigidImpulse with the closed-chain M and J when
/// the tools are on their handles). With a tool still off its handle the
/// tool's linear rows are taken at the grasp point (the tool's material
/// point there), so the impulse stays internal: momentum is unchanged.
/// u is overwritten with the post-capture speeds. impulse is per weld,
/// the tool's impulse on the target is -impulse_i (like lambda).
ImpulseResult captureImpulse(const ClosedChainModel& model, ClosedChainData& data, const ConstVectorRef& q,
                             Eigen::Ref<VecX> u, double singular_tolerance = 1e-10);

}  // namespace srw
