#pragma once
/// @file
/// Inverse kinematics of the tools (tool frame: core's toolPose) by damped
/// least squares with Levenberg-Marquardt damping, for one arm with the base
/// pose given, and for several arms at once with the base placed by
/// momentum conservation (the system centre of mass stays put, the
/// attitude is given; core/base_motion.hpp), plus a search along one arm's
/// self-motion (its 7th degree of freedom) for a better posture.
///
/// Error of a pose: e = [p_des - p; log(R_des R^T)] in I (position [m],
/// rotation vector [rad]); the step solves
///   (J_w J_w^T + lambda 1) y = W e,  dq = J_w^T y,  J_w = W J_arm,
/// W = diag(1, 1, 1, l, l, l) with the orientation length l [m/rad], J_arm
/// the tool Jacobian's columns of the arm's joints. A step that does not
/// reduce |W e| is retried with 4x the damping; accepted steps divide it by 3.
/// Joint limits clamp every step.
#include <functional>
#include <optional>
#include <vector>

#include "core/model.hpp"
#include "core/base_motion.hpp"

namespace srw {

struct IkOptions {
  int max_iterations = 100;
  double position_tolerance = 1e-10;  ///< [m]
  double angle_tolerance = 1e-10;     ///< [rad]
  double orientation_length = 1.0;    ///< weight of the rotation error [m/rad]
  double initial_damping = 1e-4;      ///< [m^2]
  bool position_only = false;         ///< ignore the orientation (reach distance)
};

struct IkResult {
  VecX joints;                  ///< whole-robot joint vector (size nj)
  double position_error = 0.0;  ///< worst arm [m]
  double angle_error = 0.0;     ///< worst arm [rad]
  int iterations = 0;
  bool converged = false;
};

/// Joint bounds of the planning space (size nj each).
struct JointBounds {
  VecX lower, upper;
  VecX clamp(const VecX& joints) const { return joints.cwiseMax(lower).cwiseMin(upper); }
};

/// Position and rotation-vector error of the tool of `arm` at configuration
/// q (size nq) from `X_IT_desired`; needs no prior kinematics. [m; rad]
Vec6 toolPoseError(const Model& model, Data& data, int arm, const Eigen::Isometry3d& X_IT_desired,
                   const ConstVectorRef& q);

/// One arm, base pose as in q (size nq). Only that arm's joints change.
IkResult solveArmIk(const Model& model, Data& data, int arm, const Eigen::Isometry3d& X_IT_desired,
                    const VecX& q, const JointBounds& bounds, const IkOptions& options = {});

/// Where the base is: attitude R_IB and the system centre of mass c_I.
struct BasePlacement {
  Mat3 R_IB = Mat3::Identity();
  Vec3 c_I = Vec3::Zero();
};

/// Several arms (goals[a] set for the arms to place; the others keep their
/// joints) with the base placed by the centre of mass: alternates the arms'
/// solves with re-placing the base until the base moves less than 1e-12 m.
IkResult solveRobotIk(const Model& model, Data& data, BaseMotionData& base_data, const BasePlacement& base,
                      const std::vector<std::optional<Eigen::Isometry3d>>& goals, const VecX& joints_init,
                      const JointBounds& bounds, const IkOptions& options = {});

/// Walks arm `arm`'s self-motion (the null space of its 6 x 7 tool Jacobian,
/// re-projected onto its goal after each step of `step` rad, the base held
/// where the solution put it) up to `steps` steps each way from a solution,
/// and returns the visited posture with the highest score, re-solved with the
/// base re-placed (the start when none is better or the re-solve fails).
/// Stops a direction at a joint bound or when the projection fails.
IkResult searchSelfMotion(const Model& model, Data& data, BaseMotionData& base_data, const BasePlacement& base,
                          const std::vector<std::optional<Eigen::Isometry3d>>& goals, const IkResult& solution,
                          int arm, const JointBounds& bounds, const std::function<double(const VecX&)>& score,
                          double step = 0.12, int steps = 12, const IkOptions& options = {});

/// Yoshikawa's manipulability sqrt(det(J J^T)) of an arm's 6 x 7 tool
/// Jacobian at q (size nq), with the rotation rows scaled by the
/// orientation length [m^3 per rad^3 ...; a relative measure].
double manipulability(const Model& model, Data& data, int arm, const ConstVectorRef& q, double orientation_length = 1.0);

}  // namespace srw
