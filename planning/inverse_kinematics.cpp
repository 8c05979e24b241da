#include "planning/inverse_kinematics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <cmath>

#include "core/kinematics.hpp"

namespace srw {
namespace {

Vec3 rotationVector(const Mat3& R) {
  const Eigen::AngleAxisd angle_axis(R);
  return angle_axis.angle() * angle_axis.axis();
}

// Columns of the arm's joints of the tool Jacobian (6 x joints of the arm).
MatX armJacobian(const Model& model, const Data& data, int arm) {
  const Arm& a = model.arms[arm];
  const MatX J = toolJacobian(model, data, arm);
  return J.middleCols(6 + a.first_joint, static_cast<int>(a.bodies.size()));
}

double weightedNorm(const Vec6& e, const IkOptions& options) {
  if (options.position_only) return e.head<3>().norm();
  return std::sqrt(e.head<3>().squaredNorm() + std::pow(options.orientation_length, 2) * e.tail<3>().squaredNorm());
}

}  // namespace

Vec6 toolPoseError(const Model& model, Data& data, int arm, const Eigen::Isometry3d& X_IT_desired,
                   const ConstVectorRef& q) {
  forwardKinematics(model, data, q);
  const Eigen::Isometry3d X_IT = toolPose(model, data, arm);
  Vec6 e;
  e.head<3>() = X_IT_desired.translation() - X_IT.translation();
  e.tail<3>() = rotationVector(X_IT_desired.linear() * X_IT.linear().transpose());
  return e;
}

namespace {

// One arm's tool pose and its 6 x (arm joints) Jacobian [v_T; w_T] with the
// base at (R_IB, p_IB), from the arm's bodies alone (the other arms do not
// matter): the same chain as core's forwardKinematics, a third of the work.
struct ArmTool {
  Eigen::Isometry3d X_IT;
  MatX J;
};

ArmTool armTool(const Model& model, int arm, const ConstVectorRef& q) {
  const Arm& a = model.arms[arm];
  const int n = static_cast<int>(a.bodies.size());
  Mat3 R = baseRotation(q);
  Vec3 p = q.head<3>();
  std::vector<Vec3> origin(n), axis(n);
  for (int i = 0; i < n; ++i) {
    const Body& body = model.bodies[a.bodies[i]];
    const Mat3 R_J = body.R_PJ_is_identity ? R : Mat3(R * body.R_PJ);
    p = p + R * body.p_PJ;
    axis[i] = R_J * body.axis_L;
    R = R_J * Eigen::AngleAxisd(q[7 + body.joint], body.axis_L).toRotationMatrix();
    origin[i] = p;
  }
  ArmTool tool;
  tool.X_IT.setIdentity();
  tool.X_IT.linear() = R;
  tool.X_IT.translation() = p + R * a.p_LTool;
  tool.J.resize(6, n);
  for (int i = 0; i < n; ++i) {
    tool.J.col(i).head<3>() = axis[i].cross(tool.X_IT.translation() - origin[i]);
    tool.J.col(i).tail<3>() = axis[i];
  }
  return tool;
}

Vec6 poseError(const Eigen::Isometry3d& X_desired, const Eigen::Isometry3d& X) {
  Vec6 e;
  e.head<3>() = X_desired.translation() - X.translation();
  e.tail<3>() = rotationVector(X_desired.linear() * X.linear().transpose());
  return e;
}

}  // namespace

IkResult solveArmIk(const Model& model, Data&, int arm, const Eigen::Isometry3d& X_IT_desired,
                    const VecX& q_init, const JointBounds& bounds, const IkOptions& options) {
  const Arm& a = model.arms[arm];
  const int first = a.first_joint;
  const int n = static_cast<int>(a.bodies.size());
  const int rows = options.position_only ? 3 : 6;
  VecX q = q_init;
  q.tail(model.nj) = bounds.clamp(q.tail(model.nj));
  ArmTool tool = armTool(model, arm, q);
  Vec6 e = poseError(X_IT_desired, tool.X_IT);
  double norm = weightedNorm(e, options);
  double damping = options.initial_damping;
  IkResult result;
  auto done = [&](const Vec6& error) {
    return error.head<3>().norm() <= options.position_tolerance &&
           (options.position_only || error.tail<3>().norm() <= options.angle_tolerance);
  };
  for (; result.iterations < options.max_iterations && !done(e); ++result.iterations) {
    MatX J = tool.J.topRows(rows);
    VecX e_w = e.head(rows);
    if (!options.position_only) {
      J.bottomRows<3>() *= options.orientation_length;
      e_w.tail<3>() *= options.orientation_length;
    }
    const MatX JJt = J * J.transpose();
    bool improved = false;
    for (int attempt = 0; attempt < 12 && !improved; ++attempt) {
      const VecX y = (JJt + damping * MatX::Identity(rows, rows)).llt().solve(e_w);
      VecX q_try = q;
      q_try.segment(7 + first, n) += J.transpose() * y;
      q_try.tail(model.nj) = bounds.clamp(q_try.tail(model.nj));
      ArmTool tool_try = armTool(model, arm, q_try);
      const Vec6 e_try = poseError(X_IT_desired, tool_try.X_IT);
      const double norm_try = weightedNorm(e_try, options);
      if (norm_try < norm) {
        q = q_try;
        tool = std::move(tool_try);
        e = e_try;
        norm = norm_try;
        damping = std::max(damping / 3.0, 1e-12);
        improved = true;
      } else {
        damping *= 4.0;
      }
    }
    if (!improved) break;  // a local minimum of the error (e.g. out of reach)
  }
  result.joints = q.tail(model.nj);
  result.position_error = e.head<3>().norm();
  result.angle_error = options.position_only ? 0.0 : e.tail<3>().norm();
  result.converged = done(e);
  return result;
}

IkResult solveRobotIk(const Model& model, Data& data, BaseMotionData& base_data, const BasePlacement& base,
                      const std::vector<std::optional<Eigen::Isometry3d>>& goals, const VecX& joints_init,
                      const JointBounds& bounds, const IkOptions& options) {
  VecX joints = bounds.clamp(joints_init);
  VecX q = configurationWithCenterOfMass(model, base_data, base.R_IB, base.c_I, joints);
  IkResult result;
  // The base moves by ~2 % of an arm's motion per arm (mass ratio), so the
  // alternation contracts by about that factor per pass.
  for (int pass = 0; pass < 30; ++pass) {
    for (std::size_t arm = 0; arm < goals.size(); ++arm) {
      if (!goals[arm]) continue;
      const IkResult r = solveArmIk(model, data, static_cast<int>(arm), *goals[arm], q, bounds, options);
      result.iterations += r.iterations;
      q.tail(model.nj) = r.joints;
    }
    const VecX q_new = configurationWithCenterOfMass(model, base_data, base.R_IB, base.c_I, q.tail(model.nj));
    const double moved = (q_new.head<3>() - q.head<3>()).norm();
    q = q_new;
    if (moved < 1e-12) break;
  }
  result.joints = q.tail(model.nj);
  result.converged = true;
  for (std::size_t arm = 0; arm < goals.size(); ++arm) {
    if (!goals[arm]) continue;
    const Vec6 e = toolPoseError(model, data, static_cast<int>(arm), *goals[arm], q);
    result.position_error = std::max(result.position_error, e.head<3>().norm());
    if (!options.position_only) result.angle_error = std::max(result.angle_error, e.tail<3>().norm());
  }
  // Tolerances of the final check are those of one arm's solve, relaxed
  // tenfold: the base re-placement after the last solve moves the tools by
  // its (tiny) last correction.
  result.converged = result.position_error <= 10 * options.position_tolerance + 1e-12 &&
                     (options.position_only || result.angle_error <= 10 * options.angle_tolerance + 1e-12);
  return result;
}

IkResult searchSelfMotion(const Model& model, Data& data, BaseMotionData& base_data, const BasePlacement& base,
                          const std::vector<std::optional<Eigen::Isometry3d>>& goals, const IkResult& solution,
                          int arm, const JointBounds& bounds, const std::function<double(const VecX&)>& score,
                          double step, int steps, const IkOptions& options) {
  const Arm& a = model.arms[arm];
  const int first = a.first_joint;
  const int n = static_cast<int>(a.bodies.size());
  if (!goals[arm]) return solution;
  // The walk holds the base where the solution put it (one arm's self-motion
  // moves the centre of mass by a little); the chosen posture is then
  // re-solved with the base re-placed, every arm at once.
  const VecX q_base = configurationWithCenterOfMass(model, base_data, base.R_IB, base.c_I, solution.joints);
  VecX best = solution.joints;
  double best_score = score(best);
  for (int direction : {+1, -1}) {
    VecX q = q_base;
    VecX previous_null = VecX::Zero(n);
    for (int k = 0; k < steps; ++k) {
      forwardKinematics(model, data, q);
      const MatX J = armJacobian(model, data, arm);
      Eigen::JacobiSVD<MatX> svd(J, Eigen::ComputeFullV);
      VecX null = svd.matrixV().col(n - 1);
      // Keep walking the same way along the self-motion manifold.
      if (k == 0) {
        null *= direction;
      } else if (null.dot(previous_null) < 0.0) {
        null = -null;
      }
      previous_null = null;
      VecX stepped = q;
      stepped.segment(7 + first, n) += step * null;
      const auto joints = stepped.tail(model.nj);
      if ((joints.array() < bounds.lower.array()).any() || (joints.array() > bounds.upper.array()).any()) break;
      const IkResult projected = solveArmIk(model, data, arm, *goals[arm], stepped, bounds, options);
      if (!projected.converged) break;
      q.tail(model.nj) = projected.joints;
      const double s = score(projected.joints);
      if (s > best_score) {
        best_score = s;
        best = projected.joints;
      }
    }
  }
  if (best == solution.joints) return solution;
  const IkResult result = solveRobotIk(model, data, base_data, base, goals, best, bounds, options);
  return result.converged ? result : solution;
}

double manipulability(const Model& model, Data& data, int arm, const ConstVectorRef& q, double orientation_length) {
  forwardKinematics(model, data, q);
  MatX J = armJacobian(model, data, arm);
  J.bottomRows<3>() *= orientation_length;
  return std::sqrt(std::max((J * J.transpose()).determinant(), 0.0));
}

}  // namespace srw
