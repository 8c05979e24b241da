#include "planning/trajectory_terms.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "core/kinematics.hpp"
#include "core/parallel.hpp"
#include "planning/so3.hpp"

namespace srw {

namespace {

constexpr double kNoPair = 10.0;  // value of a clearance row whose category found no pair [m]
constexpr double kInfinity = 1e19;  // Ipopt's "no bound"

// ---- base pose and sensitivities at a sample

struct BasePose {
  VecX q_full;
  Mat3 R;        // R_IB
  MatX dp_dq;    // d p_IB / d joints (3 x nj)
  Mat3 dp_deps;  // d p_IB / d eps (right increment of the attitude)
};

BasePose basePoseAt(const TrajectoryTranscription& t, BaseMotionData& base, const VecX& q, const Vec3& phi) {
  BasePose pose;
  pose.R = t.data.R_IB0 * so3::exp(phi);
  pose.q_full = configurationWithCenterOfMass(*t.data.model, base, pose.R, t.data.c_I, q);
  pose.dp_dq = -pose.R * base.C;
  pose.dp_deps = pose.R * so3::hat(base.c_B);
  return pose;
}

// ---- clearance: the rows of one instant (a grid point or an extra
// instant), its categories' minima at joints q and drift phi, where phi is
// sum_k weight_k phi_{j_k} over the grid points listed in `drift`.

struct DriftWeight {
  int grid_point;
  double weight;
};

void clearanceRowsAt(const TrajectoryTranscription& t, TrajectoryCache::Worker& worker, const CollisionModel& cm,
                     const VecX& q, const Vec3& phi, const BSplineWeights& weights, bool derivatives,
                     const ConstraintRows& out, int first_row, std::initializer_list<DriftWeight> drift) {
  const BasePose pose = basePoseAt(t, worker.base, q, phi);
  const ClearanceResult result = clearance(cm, worker.collision, pose.q_full);
  const int categories = static_cast<int>(t.categories.size());
  for (int c = 0; c < categories; ++c) {
    const int row = first_row + c;
    const PairDistance& pd = result.category(t.categories[c]);
    if (pd.pair < 0) {
      out.g()[row] = kNoPair;
      continue;
    }
    out.g()[row] = pd.distance;
    if (!derivatives) continue;
    const VecX g = distanceGradient(cm, worker.collision, pd);
    const Vec3 g_v = g.head<3>(), g_w = g.segment<3>(3);
    const MatX d_dq = g.tail(t.nj).transpose() + g_v.transpose() * pose.dp_dq;
    t.scatter(weights, &d_dq, nullptr, nullptr, out.jacobian().row(row));
    if (!t.freeBase()) continue;
    const Eigen::RowVector3d d_dphi = (g_w.transpose() + g_v.transpose() * pose.dp_deps) * so3::rightJacobian(phi);
    for (const DriftWeight& d : drift)
      if (d.grid_point >= 1) out.jacobian().block<1, 3>(row, t.driftColumn(d.grid_point)) += d.weight * d_dphi;
  }
}

bool baseDependent(PairCategory c) { return c == PairCategory::ArmWorld || c == PairCategory::BaseWorld; }

// ---- tool rows of grid point j: the frame error of every tool (6 rows per
// goal), or its approach error (5 rows per goal).

void toolRows(const TrajectoryTranscription& t, TrajectoryCache::Worker& worker, const TrajectoryCache& cache, int j,
              const ConstraintRows& out, int first_row, bool approach, bool pre) {
  const Model& model = *t.data.model;
  const BasePose pose = basePoseAt(t, worker.base, cache.q[j], cache.phi[j]);
  forwardKinematics(model, worker.kinematics, pose.q_full);
  for (std::size_t g = 0; g < t.data.goals.size(); ++g) {
    const ArmGoal& goal = t.data.goals[g];
    const Eigen::Isometry3d X_IT = toolPose(model, worker.kinematics, goal.arm);
    const Eigen::Isometry3d& X_des = (pre && !approach) ? goal.X_IPre : goal.X_IG;
    const Vec3 e_R = so3::log(X_des.linear() * X_IT.linear().transpose());
    const int row = first_row + static_cast<int>(g) * (approach ? 5 : 6);
    if (approach) {
      const Vec3 offset = X_IT.translation() - goal.X_IG.translation();
      out.g()[row] = goal.X_IG.linear().col(0).dot(offset);
      out.g()[row + 1] = goal.X_IG.linear().col(1).dot(offset);
      out.g().segment<3>(row + 2) = e_R;
    } else {
      out.g().segment<3>(row) = X_des.translation() - X_IT.translation();
      out.g().segment<3>(row + 3) = e_R;
    }
    if (!cache.derivatives) continue;
    const MatX J = toolJacobian(model, worker.kinematics, goal.arm);
    // [dp_T; dtheta_T] per joint and per eps, the base following.
    const MatX d_dq = J.rightCols(t.nj) + J.leftCols<3>() * pose.dp_dq;
    const Eigen::Matrix<double, 6, 3> d_deps = J.middleCols<3>(3) + J.leftCols<3>() * pose.dp_deps;
    const Mat3 dR = -so3::rightJacobianInverse(e_R);
    Eigen::Matrix<double, 6, 6> select = Eigen::Matrix<double, 6, 6>::Zero();  // error rows from [dp; dtheta]
    int rows = 6;
    if (approach) {
      select.block<1, 3>(0, 0) = goal.X_IG.linear().col(0).transpose();
      select.block<1, 3>(1, 0) = goal.X_IG.linear().col(1).transpose();
      select.block<3, 3>(2, 3) = dR;
      rows = 5;
    } else {
      select.block<3, 3>(0, 0) = -Mat3::Identity();
      select.block<3, 3>(3, 3) = dR;
    }
    const MatX e_dq = select.topRows(rows) * d_dq;
    const MatX e_deps = select.topRows(rows) * d_deps;
    // Row Jacobian from the sensitivities to the joints and to the
    // attitude's right increment eps at j (eps = J_r(phi_j) dphi_j).
    for (int r = 0; r < rows; ++r) {
      const MatX dq = e_dq.row(r);
      const Eigen::RowVector3d d_deps_r = e_deps.row(r);
      t.scatter(t.grid_weights[j], &dq, nullptr, nullptr, out.jacobian().row(row + r));
      if (t.freeBase() && j >= 1)
        out.jacobian().block<1, 3>(row + r, t.driftColumn(j)) += d_deps_r * so3::rightJacobian(cache.phi[j]);
    }
  }
}

}  // namespace

// ------------------------------------------------------------------ costs

SmoothnessCost::SmoothnessCost(const TrajectoryTranscription& t) : CostTerm("smoothness"), t_(t) {
  // Q_ab = integral of B_a'' B_b'' (B'' piecewise linear, so two-point
  // Gauss per interval is exact).
  const int n = t_.n;
  const double T = t_.settings.duration;
  Q_.setZero(n, n);
  const double h = T / (n - 3);
  for (int i = 0; i < n - 3; ++i)
    for (double xi : {-1.0 / std::sqrt(3.0), 1.0 / std::sqrt(3.0)}) {
      const double s = (i + 0.5 + 0.5 * xi) * h;
      const BSplineWeights w = CubicBSplinePath::weightsOf(T, n, s);
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) Q_(w.first + a, w.first + b) += 0.5 * h * w.acceleration[a] * w.acceleration[b];
    }
}

double SmoothnessCost::value(const TrajectoryCache& cache, Eigen::RowVectorXd* gradient) const {
  const MatX& P = cache.P;
  const MatX QP = Q_ * P;
  if (gradient)
    for (int i = 0; i < t_.n; ++i) {
      const int b = t_.block(i);
      if (b >= 0) gradient->segment(b * t_.nj, t_.nj) += 2.0 * QP.row(i);
    }
  return (P.cwiseProduct(QP)).sum();
}

double FinalDriftCost::value(const TrajectoryCache& cache, Eigen::RowVectorXd* gradient) const {
  const double s2 = t_.settings.drift_scale * t_.settings.drift_scale;
  const Vec3& phi = cache.phi[t_.grid];
  if (gradient) gradient->segment<3>(t_.driftColumn(t_.grid)) = (2.0 / s2) * phi.transpose();
  return phi.squaredNorm() / s2;
}

double BaseRateCost::value(const TrajectoryCache& cache, Eigen::RowVectorXd* gradient) const {
  const double dt = t_.dt;
  double value = 0.0;
  for (int j = 0; j < t_.grid; ++j) {
    value += cache.w[j].squaredNorm() * dt;
    if (!gradient) continue;
    const Eigen::RowVectorXd cost_dq = 2.0 * dt * cache.w[j].transpose() * cache.dw_dq[j];
    const Eigen::RowVectorXd cost_dqd = 2.0 * dt * cache.w[j].transpose() * cache.dw_dqd[j];
    const MatX gq = cost_dq, gqd = cost_dqd;
    t_.scatter(t_.mid_weights[j], &gq, &gqd, nullptr, *gradient);
  }
  return value;
}

double BaseTorqueCost::value(const TrajectoryCache& cache, Eigen::RowVectorXd* gradient) const {
  const Model& model = *t_.data.model;
  const int grid = t_.grid;
  const double dt = t_.dt;
  // L at grid points; T_B ~ (L_{j+1} - L_j) / dt.
  std::vector<Vec3> L(grid + 1);
  parallelFor(grid + 1, cache.threads(), [&](int j, int worker) {
    BaseMotionData& base = cache.worker(worker).base;
    computeBaseMotion(model, base, cache.q[j]);
    L[j] = heldBaseAngularMomentum(base, cache.qd[j]);
  });
  double value = 0.0;
  for (int j = 0; j < grid; ++j) value += (L[j + 1] - L[j]).squaredNorm() / dt;
  if (!gradient) return value;
  // Per grid point, summed in order afterwards so that the gradient does
  // not depend on the thread count.
  std::vector<Eigen::RowVectorXd> cost_dq(grid + 1), cost_dqd(grid + 1);
  parallelFor(grid + 1, cache.threads(), [&](int j, int worker) {
    BaseMotionData& base = cache.worker(worker).base;
    Vec3 c = Vec3::Zero();  // d value / d L_j
    if (j > 0) c += 2.0 * (L[j] - L[j - 1]) / dt;
    if (j < grid) c -= 2.0 * (L[j + 1] - L[j]) / dt;
    computeBaseMotion(model, base, cache.q[j]);
    const VecX& qd = cache.qd[j];
    const MatX dL_dq = jointDerivative(model, base, cache.q[j], t_.settings.finite_difference_step,
                                       [&] { return heldBaseAngularMomentum(base, qd); });
    cost_dq[j] = c.transpose() * dL_dq;
    cost_dqd[j] = c.transpose() * base.A;
  });
  for (int j = 0; j <= grid; ++j) {
    const MatX gq = cost_dq[j], gqd = cost_dqd[j];
    t_.scatter(t_.grid_weights[j], &gq, &gqd, nullptr, *gradient);
  }
  return value;
}

// ------------------------------------------------------------------ constraints

std::vector<std::vector<int>> DriftDefects::rowColumns() const {
  std::vector<std::vector<int>> columns(rows());
  for (int j = 0; j < t_.grid; ++j)
    for (int c = 0; c < 3; ++c) columns[3 * j + c] = t_.sampleColumns(t_.mid_weights[j], {j, j + 1});
  return columns;
}

void DriftDefects::evaluateAt(int j_end, TrajectoryCache::Worker& worker, const TrajectoryCache& cache,
                              const ConstraintRows& out) const {
  (void)worker;
  const int j = j_end - 1;  // the interval [s_j, s_{j+1}], its midpoint j
  const double dt = t_.dt;
  const Vec3 a = cache.w[j] * dt;
  const Vec3 psi = so3::log(so3::exp(cache.phi[j]) * so3::exp(a));
  const int row = 3 * j;
  out.g().segment<3>(row) = cache.phi[j + 1] - psi;
  if (!cache.derivatives) return;
  const Mat3 Jr_psi_inverse = so3::rightJacobianInverse(psi);
  const Mat3 d_dw = -Jr_psi_inverse * so3::rightJacobian(a) * dt;
  const MatX dq = d_dw * cache.dw_dq[j], dqd = d_dw * cache.dw_dqd[j];
  t_.scatter(t_.mid_weights[j], &dq, &dqd, nullptr, out.jacobian().middleRows(row, 3));
  out.jacobian().block<3, 3>(row, t_.driftColumn(j + 1)) += Mat3::Identity();
  if (j >= 1)
    out.jacobian().block<3, 3>(row, t_.driftColumn(j)) -=
        Jr_psi_inverse * so3::exp(a).transpose() * so3::rightJacobian(cache.phi[j]);
}

void GridClearance::bounds(Eigen::Ref<VecX> lower, Eigen::Ref<VecX> upper) const {
  lower.setConstant(t_.settings.margin);
  upper.setConstant(kInfinity);
}

std::vector<std::vector<int>> GridClearance::rowColumns() const {
  std::vector<std::vector<int>> columns(rows());
  const std::size_t categories = t_.categories.size();
  for (int j = 1; j <= t_.grid; ++j)
    for (std::size_t c = 0; c < categories; ++c)
      columns[(j - 1) * categories + c] = t_.sampleColumns(
          t_.grid_weights[j], t_.freeBase() && baseDependent(t_.categories[c]) ? std::vector<int>{j} : std::vector<int>{});
  return columns;
}

void GridClearance::evaluateAt(int j, TrajectoryCache::Worker& worker, const TrajectoryCache& cache,
                               const ConstraintRows& out) const {
  const CollisionModel& cm = j > t_.pre_index ? *t_.data.grasp_collision : *t_.data.collision;
  clearanceRowsAt(t_, worker, cm, cache.q[j], cache.phi[j], t_.grid_weights[j], cache.derivatives, out,
                  (j - 1) * static_cast<int>(t_.categories.size()), {{j, 1.0}});
}

void ExtraClearance::bounds(Eigen::Ref<VecX> lower, Eigen::Ref<VecX> upper) const {
  lower.setConstant(t_.settings.margin);
  upper.setConstant(kInfinity);
}

std::vector<std::vector<int>> ExtraClearance::rowColumns() const {
  std::vector<std::vector<int>> columns(rows());
  const std::size_t categories = t_.categories.size();
  for (std::size_t e = 0; e < t_.settings.extra_clearance_times.size(); ++e) {
    const int j = t_.extraInterval(static_cast<int>(e));
    for (std::size_t c = 0; c < categories; ++c)
      columns[e * categories + c] =
          t_.sampleColumns(t_.extra_weights[e], t_.freeBase() && baseDependent(t_.categories[c])
                                                    ? std::vector<int>{j, j + 1}
                                                    : std::vector<int>{});
  }
  return columns;
}

void ExtraClearance::evaluate(const TrajectoryCache& cache, const ConstraintRows& out) const {
  const int extras = static_cast<int>(t_.settings.extra_clearance_times.size());
  const int categories = static_cast<int>(t_.categories.size());
  parallelFor(extras, cache.threads(), [&](int e, int worker) {
    const double time = t_.settings.extra_clearance_times[e];
    const int j = t_.extraInterval(e);
    const double s = std::clamp(time / t_.dt - j, 0.0, 1.0);
    VecX q, qd;
    t_.sample(t_.extra_weights[e], cache.P, q, qd, nullptr);
    const Vec3 phi = (1.0 - s) * cache.phi[j] + s * cache.phi[j + 1];
    const CollisionModel& cm = time > t_.preGraspTime() ? *t_.data.grasp_collision : *t_.data.collision;
    clearanceRowsAt(t_, cache.worker(worker), cm, q, phi, t_.extra_weights[e], cache.derivatives, out, e * categories,
                    {{j, 1.0 - s}, {j + 1, s}});
  });
}

std::vector<std::vector<int>> ToolPoseConstraint::rowColumns() const {
  const int j = gridPoint();
  return std::vector<std::vector<int>>(
      rows(), t_.sampleColumns(t_.grid_weights[j], t_.freeBase() ? std::vector<int>{j} : std::vector<int>{}));
}

void ToolPoseConstraint::evaluateAt(int j, TrajectoryCache::Worker& worker, const TrajectoryCache& cache,
                                    const ConstraintRows& out) const {
  if (j != gridPoint() || t_.data.goals.empty()) return;
  toolRows(t_, worker, cache, j, out, 0, false, frame_ == Frame::PreGrasp);
}

void ApproachConstraint::bounds(Eigen::Ref<VecX> lower, Eigen::Ref<VecX> upper) const {
  for (int r = 0; r < rows(); ++r) {
    const bool lateral = (r % 5) < 2;
    const double tolerance = lateral ? t_.settings.approach_tolerance : t_.settings.approach_angle_tolerance;
    lower[r] = -tolerance;
    upper[r] = tolerance;
  }
}

std::vector<std::vector<int>> ApproachConstraint::rowColumns() const {
  std::vector<std::vector<int>> columns;
  const int per_point = 5 * static_cast<int>(t_.data.goals.size());
  for (int j = t_.pre_index + 1; j < t_.grid; ++j)
    columns.insert(columns.end(), per_point,
                   t_.sampleColumns(t_.grid_weights[j], t_.freeBase() ? std::vector<int>{j} : std::vector<int>{}));
  return columns;
}

void ApproachConstraint::evaluateAt(int j, TrajectoryCache::Worker& worker, const TrajectoryCache& cache,
                                    const ConstraintRows& out) const {
  if (j <= t_.pre_index || j >= t_.grid || t_.data.goals.empty()) return;
  toolRows(t_, worker, cache, j, out, (j - t_.pre_index - 1) * 5 * static_cast<int>(t_.data.goals.size()), true,
           false);
}

double RateLimits::coefficient(int i) const {
  // Q_i = 3 (P_{i+1} - P_i) / (k_{i+4} - k_{i+1}) on the clamped knots.
  const int n = t_.n;
  const double T = t_.settings.duration;
  const double h = T / (n - 3);
  auto knot = [&](int k) { return k <= 3 ? 0.0 : (k >= n ? T : (k - 3) * h); };
  return 3.0 / (knot(i + 4) - knot(i + 1));
}

void RateLimits::bounds(Eigen::Ref<VecX> lower, Eigen::Ref<VecX> upper) const {
  for (int i = 2, r = 0; i <= t_.n - 4; ++i)
    for (int k = 0; k < t_.nj; ++k, ++r) {
      lower[r] = -t_.data.rate_limit[k];
      upper[r] = t_.data.rate_limit[k];
    }
}

std::vector<std::vector<int>> RateLimits::rowColumns() const {
  std::vector<std::vector<int>> columns(rows());
  for (int i = 2, r = 0; i <= t_.n - 4; ++i)
    for (int k = 0; k < t_.nj; ++k, ++r) {
      std::vector<int>& cols = columns[r];
      const int b0 = t_.block(i), b1 = t_.block(i + 1);
      if (b0 >= 0) cols.push_back(b0 * t_.nj + k);
      if (b1 >= 0 && b1 != b0) cols.push_back(b1 * t_.nj + k);
      std::sort(cols.begin(), cols.end());
    }
  return columns;
}

void RateLimits::evaluate(const TrajectoryCache& cache, const ConstraintRows& out) const {
  const MatX& P = cache.P;
  for (int i = 2, r = 0; i <= t_.n - 4; ++i) {
    const double c = coefficient(i);
    for (int k = 0; k < t_.nj; ++k, ++r) {
      out.g()[r] = c * (P(i + 1, k) - P(i, k));
      if (!cache.derivatives) continue;
      const int b0 = t_.block(i), b1 = t_.block(i + 1);
      if (b1 >= 0) out.jacobian()(r, b1 * t_.nj + k) += c;
      if (b0 >= 0) out.jacobian()(r, b0 * t_.nj + k) -= c;
    }
  }
}

}  // namespace srw
