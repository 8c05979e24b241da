#include "core/closed_chain.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/kinematics.hpp"

namespace srw {
namespace {

Mat3 skew(const Vec3& v) {
  Mat3 out;
  out << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return out;
}

Mat3 quaternionRotation(const ConstVectorRef& quat) {
  const Eigen::Quaterniond q(quat[0], quat[1], quat[2], quat[3]);
  const double norm = q.norm();
  if (!(norm > 0.0)) throw std::invalid_argument("closed chain: zero or NaN target quaternion");
  return Eigen::Quaterniond(q.coeffs() / norm).toRotationMatrix();
}

// Rotates the unit quaternion [w x y z] at `quat` by exp(omega) in its own axes.
void rotateQuaternion(Eigen::Ref<VecX> quat, const Vec3& omega) {
  const Eigen::Quaterniond q(quat[0], quat[1], quat[2], quat[3]);
  const double angle = omega.norm();
  const Eigen::Quaterniond step =
      angle == 0.0 ? Eigen::Quaterniond::Identity() : Eigen::Quaterniond(Eigen::AngleAxisd(angle, omega / angle));
  const Eigen::Quaterniond out = (q * step).normalized();
  quat[0] = out.w();
  quat[1] = out.x();
  quat[2] = out.y();
  quat[3] = out.z();
}

// Rotation vector of R (log map), robust near pi.
Vec3 rotationVector(const Mat3& R) {
  const Eigen::AngleAxisd axis_angle(R);
  return axis_angle.angle() * axis_angle.axis();
}

// The welds' kinematics from the robot's current forward kinematics and
// Newton-Euler pass (data.robot.V, .A at u_dot = 0).
void weldKinematicsFromRobot(const ClosedChainModel& model, ClosedChainData& data, const ConstVectorRef& q,
                             const ConstVectorRef& u) {
  const Model& robot = model.robot;
  const Data& rd = data.robot;
  const int t = model.targetVelocityIndex();
  const Mat3 R_IT = quaternionRotation(q.segment<4>(model.targetConfigIndex() + 3));
  const Vec3 p_ICm = q.segment<3>(model.targetConfigIndex());
  const Vec3 w_I = R_IT * u.segment<3>(t + 3);
  data.J.setZero();
  for (std::size_t i = 0; i < model.welds.size(); ++i) {
    const GraspWeld& weld = model.welds[i];
    const int row = 6 * static_cast<int>(i);
    const Arm& arm = robot.arms[weld.arm];
    const int last = arm.bodies.back();

    // Tool frame E: pose, Jacobian and velocity-product acceleration.
    const Vec3 p_IE = rd.p_IL[last] + rd.R_IL[last] * arm.p_LTool;
    const Vec3 r_OE = p_IE - rd.p_IL[0];
    auto fill = [&](int column) {
      const auto s = rd.S.col(column);
      data.J.block<3, 1>(row, column) = s.head<3>() + s.tail<3>().cross(r_OE);
      data.J.block<3, 1>(row + 3, column) = s.tail<3>();
    };
    for (int c = 0; c < 6; ++c) fill(c);
    for (int body : arm.bodies) fill(6 + robot.bodies[body].joint);
    // Classical acceleration of the tool point from the spatial
    // acceleration about O: a = A_lin + alpha x r + w x v (dynamics.hpp).
    const Vec6& V = rd.V[last];
    const Vec6& A = rd.A[last];
    const Vec3 v_E = V.head<3>() + V.tail<3>().cross(r_OE);
    Vec6 bias_E;
    bias_E.head<3>() = A.head<3>() + A.tail<3>().cross(r_OE) + V.tail<3>().cross(v_E);
    bias_E.tail<3>() = A.tail<3>();

    // Grasp frame G on the target.
    const Vec3 r_CmG = R_IT * (weld.X_TG.translation() - model.target.p_TCm);
    const Mat3 R_IG = R_IT * weld.X_TG.linear();
    data.J.block<3, 3>(row, t) = -Mat3::Identity();
    data.J.block<3, 3>(row, t + 3) = skew(r_CmG) * R_IT;  // -(-[r]x R_IT)
    data.J.block<3, 3>(row + 3, t + 3) = -R_IT;
    Vec6 bias_G;
    bias_G.head<3>() = w_I.cross(w_I.cross(r_CmG));
    bias_G.tail<3>().setZero();

    data.bias.segment<6>(row) = bias_E - bias_G;
    data.error.segment<3>(row) = p_IE - (p_ICm + r_CmG);
    data.error.segment<3>(row + 3) = rotationVector(rd.R_IL[last] * R_IG.transpose());
  }
}

// M^-1 J^T on the tree's factor and the target's block-diagonal inertia,
// then S = J M^-1 J^T. Needs the robot's factor current.
void schurComplement(const ClosedChainModel& model, ClosedChainData& data) {
  const int nr = model.robot.nv, t = model.targetVelocityIndex();
  const Mat3 I_inverse = model.target.I_Cm_T.inverse();
  for (int c = 0; c < model.nc; ++c) {
    data.Minv_JT.col(c).head(nr) = data.J.row(c).head(nr).transpose();
    solveMassMatrix(model.robot, data.robot, data.Minv_JT.col(c).head(nr));
    data.Minv_JT.col(c).segment<3>(t) = data.J.row(c).segment<3>(t).transpose() / model.target.mass;
    data.Minv_JT.col(c).segment<3>(t + 3) = I_inverse * data.J.row(c).segment<3>(t + 3).transpose();
  }
  // Weld i's rows of J touch only the base, arm i and the target: 19 of
  // the 33 columns, so S is formed block row by block row.
  for (std::size_t i = 0; i < model.welds.size(); ++i) {
    const int row = 6 * static_cast<int>(i);
    const Arm& arm = model.robot.arms[model.welds[i].arm];
    const int first = 6 + arm.first_joint, n = static_cast<int>(arm.bodies.size());
    auto S_rows = data.S.middleRows(row, 6);
    S_rows.noalias() = data.J.block(row, 0, 6, 6) * data.Minv_JT.topRows(6);
    S_rows.noalias() += data.J.block(row, first, 6, n) * data.Minv_JT.middleRows(first, n);
    S_rows.noalias() += data.J.block(row, t, 6, 6) * data.Minv_JT.middleRows(t, 6);
  }
}

// Jacobi-scaled pivoted LDLT of S, regularised when its pivots say the rows
// are dependent. Solves S x = b for the columns of b.
class SchurSolve {
 public:
  SchurSolve(const MatX& S, double tolerance) {
    scale_ = S.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    MatX scaled = scale_.asDiagonal() * S * scale_.asDiagonal();
    ldlt_.compute(scaled);
    const VecX pivots = ldlt_.vectorD().cwiseAbs();
    const double largest = pivots.size() ? pivots.maxCoeff() : 1.0;
    ratio_ = pivots.size() ? pivots.minCoeff() / largest : 1.0;
    rank_ = static_cast<int>((pivots.array() > tolerance * largest).count());
    if (ratio_ < tolerance) {
      // Dependent rows: the truncated pseudo-inverse (eigen-decomposition
      // of the scaled S), which drops the inconsistent part of b instead of
      // answering it with a huge multiplier along J's left null space.
      status_ = GraspStatus::SingularGrasp;
      const Eigen::SelfAdjointEigenSolver<MatX> eigen(scaled);
      const VecX& values = eigen.eigenvalues();
      const double top = values.cwiseAbs().maxCoeff();
      VecX inverse = VecX::Zero(values.size());
      rank_ = 0;
      for (int i = 0; i < values.size(); ++i)
        if (values[i] > tolerance * top) {
          inverse[i] = 1.0 / values[i];
          ++rank_;
        }
      pseudo_inverse_ = eigen.eigenvectors() * inverse.asDiagonal() * eigen.eigenvectors().transpose();
    }
  }
  VecX solve(const VecX& b) const {
    const VecX scaled = scale_.cwiseProduct(b);
    if (status_ == GraspStatus::SingularGrasp) return scale_.cwiseProduct(pseudo_inverse_ * scaled);
    return scale_.cwiseProduct(ldlt_.solve(scaled));
  }
  GraspStatus status() const { return status_; }
  int rank() const { return rank_; }
  double ratio() const { return ratio_; }

 private:
  VecX scale_;
  Eigen::LDLT<MatX> ldlt_;
  MatX pseudo_inverse_;
  GraspStatus status_ = GraspStatus::Regular;
  int rank_ = 0;
  double ratio_ = 1.0;
};

// Target part of Q_N: [0; w x I w] (its speeds are those of a base).
Vec6 targetNonlinear(const ClosedChainModel& model, const ConstVectorRef& u) {
  const Vec3 w = u.segment<3>(model.targetVelocityIndex() + 3);
  Vec6 out;
  out.head<3>().setZero();
  out.tail<3>() = w.cross(model.target.I_Cm_T * w);
  return out;
}

}  // namespace

ClosedChainModel::ClosedChainModel(const Model& robot_model, FreeBody target_body, std::vector<GraspWeld> grasp_welds)
    : robot(robot_model), target(std::move(target_body)), welds(std::move(grasp_welds)) {
  validateFreeBody(target);
  for (std::size_t i = 0; i < welds.size(); ++i) {
    const int arm = welds[i].arm;
    if (arm < 0 || arm >= static_cast<int>(robot.arms.size()))
      throw std::invalid_argument("ClosedChainModel: weld " + std::to_string(i) + " names no arm of the robot");
    for (std::size_t k = 0; k < i; ++k)
      if (welds[k].arm == arm)
        throw std::invalid_argument("ClosedChainModel: arm " + robot.arms[arm].name + " is welded twice");
  }
  nq = robot.nq + 7;
  nv = robot.nv + 6;
  nc = 6 * static_cast<int>(welds.size());
}

ClosedChainData::ClosedChainData(const ClosedChainModel& model)
    : robot(model.robot),
      J(MatX::Zero(model.nc, model.nv)),
      bias(VecX::Zero(model.nc)),
      error(VecX::Zero(model.nc)),
      Minv_JT(MatX::Zero(model.nv, model.nc)),
      Y(MatX::Zero(model.robot.nv, model.nc)),
      S(MatX::Zero(model.nc, model.nc)),
      lambda(VecX::Zero(model.nc)),
      u_dot(VecX::Zero(model.nv)),
      rank(model.nc) {}

FreeBodyState targetState(const ClosedChainModel& model, const ConstVectorRef& q, const ConstVectorRef& u) {
  FreeBodyState state;
  state.p_ICm = q.segment<3>(model.targetConfigIndex());
  state.R_IT = quaternionRotation(q.segment<4>(model.targetConfigIndex() + 3));
  state.v_ICm = u.segment<3>(model.targetVelocityIndex());
  state.w_IT_T = u.segment<3>(model.targetVelocityIndex() + 3);
  return state;
}

void setTargetState(const ClosedChainModel& model, const FreeBodyState& state, Eigen::Ref<VecX> q,
                    Eigen::Ref<VecX> u) {
  q.segment<3>(model.targetConfigIndex()) = state.p_ICm;
  Eigen::Quaterniond quat(state.R_IT);
  quat.normalize();
  if (quat.w() < 0.0) quat.coeffs() *= -1.0;
  q.segment<4>(model.targetConfigIndex() + 3) << quat.w(), quat.x(), quat.y(), quat.z();
  u.segment<3>(model.targetVelocityIndex()) = state.v_ICm;
  u.segment<3>(model.targetVelocityIndex() + 3) = state.w_IT_T;
}

Eigen::Isometry3d graspFramePose(const ClosedChainModel& model, const ConstVectorRef& q, int weld) {
  const FreeBodyState state = targetState(model, q, VecX::Zero(model.nv));
  return state.framePose(model.target) * model.welds.at(weld).X_TG;
}

void weldKinematics(const ClosedChainModel& model, ClosedChainData& data, const ConstVectorRef& q,
                    const ConstVectorRef& u) {
  nonlinearEffects(model.robot, data.robot, q.head(model.robot.nq), u.head(model.robot.nv));
  weldKinematicsFromRobot(model, data, q, u);
}

MatX closedChainMassMatrix(const ClosedChainModel& model, ClosedChainData& data, const ConstVectorRef& q) {
  MatX M = MatX::Zero(model.nv, model.nv);
  const int nr = model.robot.nv, t = model.targetVelocityIndex();
  M.topLeftCorner(nr, nr) = massMatrix(model.robot, data.robot, q.head(model.robot.nq));
  M.block<3, 3>(t, t) = model.target.mass * Mat3::Identity();
  M.block<3, 3>(t + 3, t + 3) = model.target.I_Cm_T;
  return M;
}

const VecX& closedChainForwardDynamics(const ClosedChainModel& model, ClosedChainData& data, const ConstVectorRef& q,
                                       const ConstVectorRef& u, const ConstVectorRef& Q,
                                       const ClosedChainOptions& options) {
  const Model& robot = model.robot;
  const int nr = robot.nv, t = model.targetVelocityIndex();
  if (q.size() != model.nq || u.size() != model.nv || Q.size() != model.nv)
    throw std::invalid_argument("closedChainForwardDynamics: q, u or Q has the wrong size");
  const Vec6 Q_N_target = targetNonlinear(model, u);
  const double alpha = options.baumgarte_rate;

  if (options.method == ClosedChainMethod::RangeSpace) {
    // The open tree's accelerations and factor, then the weld forces.
    data.u_dot.head(nr) = forwardDynamics(robot, data.robot, q.head(robot.nq), u.head(nr), Q.head(nr));
    data.u_dot.segment<3>(t) = Q.segment<3>(t) / model.target.mass;
    data.u_dot.segment<3>(t + 3) = model.target.I_Cm_T.ldlt().solve(Q.segment<3>(t + 3) - Q_N_target.tail<3>());
    if (model.nc == 0) return data.u_dot;
    weldKinematicsFromRobot(model, data, q, u);
    // S = J M^-1 J^T = Y^T D^-1 Y + J_t M_t^-1 J_t^T with Y = U^-1 J_r^T:
    // Y's columns of weld i are zero outside the base and arm i, so the
    // blocks of two welds meet only in the base rows.
    const VecX& D_inverse = data.robot.D_inverse;
    for (int c = 0; c < model.nc; ++c) {
      data.Y.col(c) = data.J.row(c).head(nr).transpose();
      solveUnitUpper(robot, data.robot, data.Y.col(c));
    }
    const MatX Y_base_scaled = D_inverse.head(6).asDiagonal() * data.Y.topRows(6);
    data.S.noalias() = data.Y.topRows(6).transpose() * Y_base_scaled;
    for (std::size_t i = 0; i < model.welds.size(); ++i) {
      const Arm& arm = robot.arms[model.welds[i].arm];
      const int first = 6 + arm.first_joint, n = static_cast<int>(arm.bodies.size()), c = 6 * static_cast<int>(i);
      const auto Y_arm = data.Y.block(first, c, n, 6);
      data.S.block(c, c, 6, 6).noalias() += Y_arm.transpose() * (D_inverse.segment(first, n).asDiagonal() * Y_arm);
    }
    const auto J_linear = data.J.middleCols(t, 3);
    const auto J_angular = data.J.middleCols(t + 3, 3);
    const Mat3 I_inverse = model.target.I_Cm_T.inverse();
    data.S.noalias() += (J_linear * J_linear.transpose()) / model.target.mass;
    data.S.noalias() += J_angular * (I_inverse * J_angular.transpose());

    VecX rhs = -(data.bias + data.J * data.u_dot);
    if (alpha != 0.0) rhs -= 2.0 * alpha * (data.J * u) + alpha * alpha * data.error;
    const SchurSolve solve(data.S, options.singular_tolerance);
    data.lambda = solve.solve(rhs);
    // u_dot += M^-1 J^T lambda = U^-T D^-1 (Y lambda) for the robot.
    VecX robot_step = data.Y * data.lambda;
    robot_step.array() *= D_inverse.array();
    solveUnitUpperTransposed(robot, data.robot, robot_step);
    data.u_dot.head(nr) += robot_step;
    data.u_dot.segment<3>(t) += J_linear.transpose() * data.lambda / model.target.mass;
    data.u_dot.segment<3>(t + 3) += I_inverse * (J_angular.transpose() * data.lambda);
    data.status = solve.status();
    data.rank = solve.rank();
    data.smallest_pivot_ratio = solve.ratio();
    return data.u_dot;
  }

  // Null space: dense, on the full closed-chain mass matrix.
  const MatX M = closedChainMassMatrix(model, data, q);
  nonlinearEffects(robot, data.robot, q.head(robot.nq), u.head(nr));
  VecX b(model.nv);
  b.head(nr) = Q.head(nr) - data.robot.Q_N;
  b.tail<6>() = Q.tail<6>() - Q_N_target;
  if (model.nc == 0) {
    data.u_dot = M.llt().solve(b);
    return data.u_dot;
  }
  weldKinematicsFromRobot(model, data, q, u);
  VecX gamma = data.bias;
  if (alpha != 0.0) gamma += 2.0 * alpha * (data.J * u) + alpha * alpha * data.error;
  Eigen::ColPivHouseholderQR<MatX> qr(data.J.transpose());
  qr.setThreshold(options.singular_tolerance);
  const int rank = static_cast<int>(qr.rank());
  const MatX Q_full = qr.householderQ();
  const MatX Z = Q_full.rightCols(model.nv - rank);
  const Eigen::CompleteOrthogonalDecomposition<MatX> J_cod(data.J);
  const VecX u_particular = J_cod.solve(-gamma);
  const MatX reduced = Z.transpose() * M * Z;
  const VecX nu_dot = reduced.llt().solve(Z.transpose() * (b - M * u_particular));
  data.u_dot = u_particular + Z * nu_dot;
  const Eigen::CompleteOrthogonalDecomposition<MatX> JT_cod(data.J.transpose());
  data.lambda = JT_cod.solve(M * data.u_dot - b);
  data.rank = rank;
  data.status = rank < model.nc ? GraspStatus::SingularGrasp : GraspStatus::Regular;
  const VecX diagonal = qr.matrixR().diagonal().cwiseAbs();
  data.smallest_pivot_ratio = diagonal.minCoeff() / diagonal.maxCoeff();
  return data.u_dot;
}

VecX graspWrenches(const ClosedChainModel&, const ClosedChainData& data) { return -data.lambda; }

void closedChainConfigurationRate(const ClosedChainModel& model, const ConstVectorRef& q, const ConstVectorRef& u,
                                  Eigen::Ref<VecX> q_dot) {
  const Model& robot = model.robot;
  configurationRate(robot, q.head(robot.nq), u.head(robot.nv), q_dot.head(robot.nq));
  const int c = model.targetConfigIndex(), t = model.targetVelocityIndex();
  q_dot.segment<3>(c) = u.segment<3>(t);
  const double w = q[c + 3], x = q[c + 4], y = q[c + 5], z = q[c + 6];
  const double wx = u[t + 3], wy = u[t + 4], wz = u[t + 5];
  q_dot[c + 3] = 0.5 * (-x * wx - y * wy - z * wz);
  q_dot[c + 4] = 0.5 * (w * wx + y * wz - z * wy);
  q_dot[c + 5] = 0.5 * (w * wy + z * wx - x * wz);
  q_dot[c + 6] = 0.5 * (w * wz + x * wy - y * wx);
}

void integrateConfiguration(const ClosedChainModel& model, Eigen::Ref<VecX> q, const ConstVectorRef& dq) {
  const Model& robot = model.robot;
  q.head<3>() += dq.head<3>();
  rotateQuaternion(q.segment<4>(3), dq.segment<3>(3));
  q.segment(7, robot.nj) += dq.segment(6, robot.nj);
  const int c = model.targetConfigIndex(), t = model.targetVelocityIndex();
  q.segment<3>(c) += dq.segment<3>(t);
  rotateQuaternion(q.segment<4>(c + 3), dq.segment<3>(t + 3));
}

ProjectionResult projectClosedChainState(const ClosedChainModel& model, ClosedChainData& data, Eigen::Ref<VecX> q,
                                         Eigen::Ref<VecX> u, double tolerance, int max_iterations) {
  const Model& robot = model.robot;
  ProjectionResult result;
  normalizeConfiguration(robot, q.head(robot.nq));
  q.segment<4>(model.targetConfigIndex() + 3).normalize();
  if (model.nc == 0) return result;
  const auto measure = [&] {
    result.position_error = result.rotation_error = 0.0;
    for (int i = 0; i < model.nc; i += 6) {
      result.position_error = std::max(result.position_error, data.error.segment<3>(i).norm());
      result.rotation_error = std::max(result.rotation_error, data.error.segment<3>(i + 3).norm());
    }
  };
  // The mass matrix hardly changes over a correction of integration-error
  // size: one factor at the start serves all Newton steps (a chord method).
  const auto refresh = [&] {
    massMatrix(robot, data.robot, q.head(robot.nq));
    factorMassMatrix(robot, data.robot);
    weldKinematicsFromRobot(model, data, q, u);
    schurComplement(model, data);
  };
  forwardKinematics(robot, data.robot, q.head(robot.nq));
  weldKinematicsFromRobot(model, data, q, u);
  measure();
  if (std::max(result.position_error, result.rotation_error) > tolerance) {
    refresh();
    for (; result.iterations < max_iterations; ++result.iterations) {
      const SchurSolve solve(data.S, 1e-10);
      if (solve.status() == GraspStatus::SingularGrasp) result.status = GraspStatus::SingularGrasp;
      const VecX dq = -(data.Minv_JT * solve.solve(data.error));
      integrateConfiguration(model, q, dq);
      forwardKinematics(robot, data.robot, q.head(robot.nq));
      // Only e(q) is needed here; M^-1 J^T and S stay those of the chord.
      weldKinematicsFromRobot(model, data, q, u);
      measure();
      if (std::max(result.position_error, result.rotation_error) <= tolerance) {
        ++result.iterations;
        break;
      }
    }
  }
  // Velocities: the M-orthogonal projection at the final configuration.
  refresh();
  const SchurSolve solve(data.S, 1e-10);
  if (solve.status() == GraspStatus::SingularGrasp) result.status = GraspStatus::SingularGrasp;
  u -= data.Minv_JT * solve.solve(data.J * u);
  return result;
}

double closedChainKineticEnergy(const ClosedChainModel& model, ClosedChainData& data, const ConstVectorRef& q,
                                const ConstVectorRef& u) {
  return kineticEnergy(model.robot, data.robot, q.head(model.robot.nq), u.head(model.robot.nv)) +
         kineticEnergy(model.target, targetState(model, q, u));
}

Momentum closedChainMomentum(const ClosedChainModel& model, ClosedChainData& data, const ConstVectorRef& q,
                             const ConstVectorRef& u) {
  const Momentum robot = momentum(model.robot, data.robot, q.head(model.robot.nq), u.head(model.robot.nv));
  const FreeBodyState target = targetState(model, q, u);
  const double m_robot = model.robot.total_mass, m_target = model.target.mass;
  Momentum total;
  total.com = (m_robot * robot.com + m_target * target.p_ICm) / (m_robot + m_target);
  const Vec3 p_target = m_target * target.v_ICm;
  total.linear = robot.linear + p_target;
  total.angular_about_com = robot.angular_about_com + (robot.com - total.com).cross(robot.linear) +
                            angularMomentum(model.target, target) + (target.p_ICm - total.com).cross(p_target);
  return total;
}

MatX graspMatrix(const std::vector<Vec3>& p_I_grasps, const Vec3& p_ICm) {
  MatX G = MatX::Zero(6, 6 * static_cast<int>(p_I_grasps.size()));
  for (std::size_t i = 0; i < p_I_grasps.size(); ++i) {
    const int c = 6 * static_cast<int>(i);
    G.block<3, 3>(0, c).setIdentity();
    G.block<3, 3>(3, c) = skew(p_I_grasps[i] - p_ICm);
    G.block<3, 3>(3, c + 3).setIdentity();
  }
  return G;
}

GraspWrenchSplit splitGraspWrenches(const MatX& grasp_matrix, const ConstVectorRef& wrenches) {
  GraspWrenchSplit split;
  split.net = grasp_matrix * wrenches;
  // G has full row rank whenever there is a grasp; G^+ = G^T (G G^T)^-1.
  const Eigen::Matrix<double, 6, 6> GGT = grasp_matrix * grasp_matrix.transpose();
  split.manipulating = grasp_matrix.transpose() * GGT.ldlt().solve(split.net);
  split.internal = wrenches - split.manipulating;
  return split;
}

ImpulseResult rigidImpulse(const MatX& M, const MatX& J, const ConstVectorRef& u, double singular_tolerance) {
  const Eigen::LLT<MatX> llt(M);
  if (llt.info() != Eigen::Success) throw std::invalid_argument("rigidImpulse: M is not positive definite");
  const MatX Minv_JT = llt.solve(J.transpose());
  const MatX S = J * Minv_JT;
  const SchurSolve solve(S, singular_tolerance);
  const VecX approach = J * u;
  ImpulseResult result;
  result.impulse = solve.solve(-approach);
  result.delta_u = Minv_JT * result.impulse;
  result.energy_lost = -0.5 * approach.dot(result.impulse);
  result.status = solve.status();
  return result;
}

ImpulseResult captureImpulse(const ClosedChainModel& model, ClosedChainData& data, const ConstVectorRef& q,
                             Eigen::Ref<VecX> u, double singular_tolerance) {
  const Model& robot = model.robot;
  ImpulseResult result;
  result.delta_u = VecX::Zero(model.nv);
  result.impulse = VecX::Zero(model.nc);
  if (model.nc == 0) return result;
  massMatrix(robot, data.robot, q.head(robot.nq));
  factorMassMatrix(robot, data.robot);
  nonlinearEffects(robot, data.robot, q.head(robot.nq), u.head(robot.nv));
  weldKinematicsFromRobot(model, data, q, u);
  // The tool's linear rows at the grasp point G (the tool's material point
  // there, v_E + w_E x (p_G - p_E)) rather than at its own point E: the
  // impulse pair then acts at one point and is internal even when the tool
  // is still a few millimetres off its handle. Identical when e_p = 0.
  const int nr = robot.nv;
  for (int row = 0; row < model.nc; row += 6) {
    const Mat3 offset = skew(-data.error.segment<3>(row));
    data.J.block(row, 0, 3, nr) -= offset * data.J.block(row + 3, 0, 3, nr);
  }
  schurComplement(model, data);
  const SchurSolve solve(data.S, singular_tolerance);
  const VecX approach = data.J * u;
  result.impulse = solve.solve(-approach);
  result.delta_u = data.Minv_JT * result.impulse;
  result.energy_lost = -0.5 * approach.dot(result.impulse);
  result.status = solve.status();
  u += result.delta_u;
  return result;
}

}  // namespace srw

namespace srw {

void restoreMomentum(const ClosedChainModel& model, ClosedChainData& data, const ConstVectorRef& q,
                     Eigen::Ref<VecX> u, const Momentum& momentum) {
  const Momentum now = closedChainMomentum(model, data, q, u);
  const Vec3 c = now.com;
  const Vec3 p_IB = q.head<3>();
  const Mat3 R_IB = quaternionRotation(q.segment<4>(3));
  const FreeBodyState target = targetState(model, q, u);
  const int t = model.targetVelocityIndex();
  // Speeds of the whole system turning rigidly with the twist xi = [v; w]
  // about c (v the velocity of the point c, w in I): the joints still.
  const auto rigid = [&](const Vec6& xi) {
    VecX du = VecX::Zero(model.nv);
    du.head<3>() = xi.head<3>() + xi.tail<3>().cross(p_IB - c);
    du.segment<3>(3) = R_IB.transpose() * xi.tail<3>();
    du.segment<3>(t) = xi.head<3>() + xi.tail<3>().cross(target.p_ICm - c);
    du.segment<3>(t + 3) = target.R_IT.transpose() * xi.tail<3>();
    return du;
  };
  // Momentum is linear in u at fixed q: its map over the rigid twists,
  // column by column ([m 1, 0; 0, I_c], up to rounding).
  Eigen::Matrix<double, 6, 6> H;
  for (int k = 0; k < 6; ++k) {
    const Momentum column = closedChainMomentum(model, data, q, rigid(Vec6::Unit(k)));
    H.col(k) << column.linear, column.angular_about_com;
  }
  Vec6 deficit;
  deficit << momentum.linear - now.linear, momentum.angular_about_com - now.angular_about_com;
  u += rigid(H.partialPivLu().solve(deficit));
}

}  // namespace srw
