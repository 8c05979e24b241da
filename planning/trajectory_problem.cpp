#include "planning/trajectory_problem.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <stdexcept>

#include "core/kinematics.hpp"
#include "core/parallel.hpp"
#include "core/rotation.hpp"
#include "planning/so3.hpp"

namespace srw {

const char* baseModeName(BaseMode mode) { return mode == BaseMode::Free ? "free" : "held"; }

// What one evaluation writes: the samples (shared, filled before the
// parallel loops) and one kinematics / collision / base-motion workspace per
// thread (the grid points are independent given the samples).
struct TrajectoryProblem::Workspace {
  struct Worker {
    Worker(const Model& model, const CollisionModel& cm) : kinematics(model), collision(cm), base(model) {}
    Data kinematics;
    CollisionData collision;
    BaseMotionData base;
  };
  Workspace(const Model& model, const CollisionModel& cm, int threads) {
    for (int t = 0; t < threads; ++t) workers.push_back(std::make_unique<Worker>(model, cm));
  }
  std::vector<std::unique_ptr<Worker>> workers;
  std::vector<BSplineWeights> grid_weights, mid_weights, extra_weights;
  std::vector<VecX> q, qd, qdd;  // grid
  std::vector<VecX> qm, qdm;     // midpoints
  std::vector<Vec3> w;           // free-base angular velocity at midpoints
  std::vector<Vec3> phi;         // drift at grid points (phi_0 = 0)
  // Per midpoint (free) or grid point (held): the base-cost gradient with
  // respect to that sample's q and q_dot, summed in order afterwards so
  // the result does not depend on the thread count.
  std::vector<Eigen::RowVectorXd> cost_dq, cost_dqd;
};

namespace {

constexpr double kNoPair = 10.0;  // value of a clearance row whose category found no pair [m]

}  // namespace

// ------------------------------------------------------------------ set-up

TrajectoryProblem::TrajectoryProblem(TrajectoryProblemData data, TrajectoryProblemSettings settings)
    : data_(std::move(data)), settings_(settings) {
  if (!data_.model || !data_.collision || !data_.grasp_collision)
    throw std::invalid_argument("TrajectoryProblem: model and collision models are required");
  if (settings_.control_points < 8) throw std::invalid_argument("TrajectoryProblem: needs >= 8 control points");
  if (settings_.approach_intervals < 1 || settings_.approach_intervals > settings_.control_points - 5)
    throw std::invalid_argument("TrajectoryProblem: approach_intervals out of range");
  if (settings_.subsamples < 1 || !(settings_.duration > 0.0))
    throw std::invalid_argument("TrajectoryProblem: subsamples >= 1 and a positive duration are required");
  const Model& model = *data_.model;
  n_ = settings_.control_points;
  nj_ = model.nj;
  grid_ = settings_.subsamples * (n_ - 3);
  first_phi_ = (n_ - 5) * nj_;
  nx_ = first_phi_ + (settings_.base_mode == BaseMode::Free ? 3 * grid_ : 0);
  pre_index_ = settings_.subsamples * (n_ - 3 - settings_.approach_intervals);
  if (settings_.threads < 1) throw std::invalid_argument("TrajectoryProblem: threads >= 1 is required");
  work_ = std::make_unique<Workspace>(model, *data_.collision, settings_.threads);

  // Categories that have pairs (in the full model). Base-world pairs (the
  // base cylinder and the target box) are left to the verification: their
  // distance comes from FCL's GJK, good to ~1e-3 m but not smooth enough to
  // differentiate, and it changes only by the base's small recoil.
  bool present[kPairCategoryCount] = {};
  for (const CollisionPair& p : data_.collision->pairs()) present[static_cast<int>(p.category)] = true;
  for (int c = 0; c < kPairCategoryCount; ++c)
    if (present[c] && static_cast<PairCategory>(c) != PairCategory::BaseWorld)
      categories_.push_back(static_cast<PairCategory>(c));

  // Smoothness: Q_ab = integral of B_a'' B_b'' (B'' piecewise linear, so
  // two-point Gauss per interval is exact).
  smoothness_.setZero(n_, n_);
  const double h = settings_.duration / (n_ - 3);
  for (int i = 0; i < n_ - 3; ++i)
    for (double xi : {-1.0 / std::sqrt(3.0), 1.0 / std::sqrt(3.0)}) {
      const double t = (i + 0.5 + 0.5 * xi) * h;
      const BSplineWeights w = CubicBSplinePath::weightsOf(settings_.duration, n_, t);
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b)
          smoothness_(w.first + a, w.first + b) += 0.5 * h * w.acceleration[a] * w.acceleration[b];
    }

  // Sample weights.
  const double dt = settings_.duration / grid_;
  for (int j = 0; j <= grid_; ++j)
    work_->grid_weights.push_back(CubicBSplinePath::weightsOf(settings_.duration, n_, j == grid_ ? settings_.duration : j * dt));
  for (int j = 0; j < grid_; ++j)
    work_->mid_weights.push_back(CubicBSplinePath::weightsOf(settings_.duration, n_, (j + 0.5) * dt));
  for (double t : settings_.extra_clearance_times) {
    if (!(t > 0.0 && t < settings_.duration))
      throw std::invalid_argument("TrajectoryProblem: extra clearance times must be inside (0, duration)");
    work_->extra_weights.push_back(CubicBSplinePath::weightsOf(settings_.duration, n_, t));
  }

  buildStructure();
  cost_scale_ = VecX::Ones(static_cast<int>(std::count_if(terms_.begin(), terms_.end(), [](const Term& t) { return t.cost; })));
}

TrajectoryProblem::~TrajectoryProblem() = default;

namespace {

// Variable block of control point i: interior points 3..n-4 are blocks
// 0..n-7, the goal (points n-3..n-1) is block n-6; the start points are fixed.
int blockOf(int i, int n) {
  if (i <= 2) return -1;
  if (i >= n - 3) return n - 6;
  return i - 3;
}

}  // namespace

void TrajectoryProblem::buildStructure() {
  const int goals = static_cast<int>(data_.goals.size());
  const bool free_base = settings_.base_mode == BaseMode::Free;
  terms_.clear();
  int cost_index = 0;
  terms_.push_back({"smoothness", true, cost_index++, 1});
  if (free_base) {
    terms_.push_back({"final_drift", true, cost_index++, 1});
    terms_.push_back({"base_rate", true, cost_index++, 1});
  } else {
    terms_.push_back({"base_torque", true, cost_index++, 1});
  }
  int row = 0;
  first_drift_ = row;
  rows_drift_ = free_base ? 3 * grid_ : 0;
  row += rows_drift_;
  first_clearance_ = row;
  rows_clearance_ = grid_ * static_cast<int>(categories_.size());
  row += rows_clearance_;
  first_grasp_ = row;
  rows_grasp_ = 6 * goals;
  row += rows_grasp_;
  first_pre_ = row;
  rows_pre_ = 6 * goals;
  row += rows_pre_;
  first_approach_ = row;
  rows_approach_ = 5 * goals * std::max(0, grid_ - pre_index_ - 1);
  row += rows_approach_;
  first_rate_ = row;
  rows_rate_ = (n_ - 5) * nj_;
  row += rows_rate_;
  first_extra_ = row;
  rows_extra_ = static_cast<int>(settings_.extra_clearance_times.size() * categories_.size());
  row += rows_extra_;
  ng_ = row;
  if (rows_drift_ > 0) terms_.push_back({"drift_defects", false, first_drift_, rows_drift_});
  terms_.push_back({"clearance", false, first_clearance_, rows_clearance_});
  if (rows_grasp_ > 0) terms_.push_back({"grasp", false, first_grasp_, rows_grasp_});
  if (rows_pre_ > 0) terms_.push_back({"pregrasp", false, first_pre_, rows_pre_});
  if (rows_approach_ > 0) terms_.push_back({"approach", false, first_approach_, rows_approach_});
  terms_.push_back({"rate_limits", false, first_rate_, rows_rate_});
  if (rows_extra_ > 0) terms_.push_back({"clearance_refined", false, first_extra_, rows_extra_});

  // Structure: a sample's rows depend on its four control points and, for
  // base-pose dependent rows of a free base, on the drift at that sample.
  row_columns_.assign(ng_, {});
  auto localColumns = [&](const BSplineWeights& w, std::vector<int> phi_indices) {
    std::vector<int> columns;
    std::vector<int> blocks;
    for (int k = 0; k < 4; ++k) {
      const int b = blockOf(w.first + k, n_);
      if (b >= 0 && std::find(blocks.begin(), blocks.end(), b) == blocks.end()) blocks.push_back(b);
    }
    std::sort(blocks.begin(), blocks.end());
    for (int b : blocks)
      for (int c = 0; c < nj_; ++c) columns.push_back(b * nj_ + c);
    for (int j : phi_indices)
      if (j >= 1)
        for (int c = 0; c < 3; ++c) columns.push_back(first_phi_ + 3 * (j - 1) + c);
    std::sort(columns.begin(), columns.end());
    return columns;
  };
  for (int j = 0; j < grid_; ++j)
    for (int c = 0; c < 3; ++c) row_columns_[first_drift_ + 3 * j + c] = localColumns(work_->mid_weights[j], {j, j + 1});
  for (int j = 1; j <= grid_; ++j)
    for (std::size_t c = 0; c < categories_.size(); ++c) {
      const bool base_dependent = categories_[c] == PairCategory::ArmWorld || categories_[c] == PairCategory::BaseWorld;
      row_columns_[first_clearance_ + (j - 1) * categories_.size() + c] =
          localColumns(work_->grid_weights[j], free_base && base_dependent ? std::vector<int>{j} : std::vector<int>{});
    }
  for (std::size_t e = 0; e < settings_.extra_clearance_times.size(); ++e) {
    const int j = extraInterval(static_cast<int>(e));
    for (std::size_t c = 0; c < categories_.size(); ++c) {
      const bool base_dependent = categories_[c] == PairCategory::ArmWorld || categories_[c] == PairCategory::BaseWorld;
      row_columns_[first_extra_ + e * categories_.size() + c] = localColumns(
          work_->extra_weights[e], free_base && base_dependent ? std::vector<int>{j, j + 1} : std::vector<int>{});
    }
  }
  const std::vector<int> none;
  auto toolColumns = [&](int j) { return localColumns(work_->grid_weights[j], free_base ? std::vector<int>{j} : none); };
  for (int r = 0; r < rows_grasp_; ++r) row_columns_[first_grasp_ + r] = toolColumns(grid_);
  for (int r = 0; r < rows_pre_; ++r) row_columns_[first_pre_ + r] = toolColumns(pre_index_);
  for (int j = pre_index_ + 1, r = 0; j < grid_; ++j)
    for (int k = 0; k < 5 * goals; ++k, ++r) row_columns_[first_approach_ + r] = toolColumns(j);
  for (int i = 2, r = 0; i <= n_ - 4; ++i)
    for (int k = 0; k < nj_; ++k, ++r) {
      std::vector<int>& cols = row_columns_[first_rate_ + r];
      const int b0 = blockOf(i, n_), b1 = blockOf(i + 1, n_);
      if (b0 >= 0) cols.push_back(b0 * nj_ + k);
      if (b1 >= 0 && b1 != b0) cols.push_back(b1 * nj_ + k);
      std::sort(cols.begin(), cols.end());
    }

  // Bounds (the drift variables are free).
  constexpr double inf = 1e19;  // Ipopt's "no bound"
  x_lower_.setConstant(nx_, -inf);
  x_upper_.setConstant(nx_, inf);
  for (int b = 0; b < n_ - 5; ++b) {
    x_lower_.segment(b * nj_, nj_) = data_.bounds.lower;
    x_upper_.segment(b * nj_, nj_) = data_.bounds.upper;
  }
  g_lower_.setZero(ng_);
  g_upper_.setZero(ng_);
  g_lower_.segment(first_clearance_, rows_clearance_).setConstant(settings_.margin);
  g_upper_.segment(first_clearance_, rows_clearance_).setConstant(inf);
  g_lower_.segment(first_extra_, rows_extra_).setConstant(settings_.margin);
  g_upper_.segment(first_extra_, rows_extra_).setConstant(inf);
  for (int r = 0; r < rows_approach_; ++r) {
    const bool lateral = (r % 5) < 2;
    const double tol = lateral ? settings_.approach_tolerance : settings_.approach_angle_tolerance;
    g_lower_[first_approach_ + r] = -tol;
    g_upper_[first_approach_ + r] = tol;
  }
  for (int i = 2, r = 0; i <= n_ - 4; ++i)
    for (int k = 0; k < nj_; ++k, ++r) {
      g_lower_[first_rate_ + r] = -data_.rate_limit[k];
      g_upper_[first_rate_ + r] = data_.rate_limit[k];
    }
}

// ------------------------------------------------------------------ helpers

double TrajectoryProblem::termWeight(const std::string& name) const {
  if (name == "smoothness") return settings_.weight_smoothness;
  if (name == "final_drift") return settings_.weight_drift;
  if (name == "base_rate") return settings_.weight_base_rate;
  if (name == "base_torque") return settings_.weight_base_torque;
  return 1.0;
}

int TrajectoryProblem::extraInterval(int e) const {
  const double dt = settings_.duration / grid_;
  return std::clamp(static_cast<int>(std::floor(settings_.extra_clearance_times[e] / dt)), 0, grid_ - 1);
}

double TrajectoryProblem::rateCoefficient(int i) const {
  // Q_i = 3 (P_{i+1} - P_i) / (k_{i+4} - k_{i+1}) on the clamped knots.
  const double h = settings_.duration / (n_ - 3);
  auto knot = [&](int k) { return k <= 3 ? 0.0 : (k >= n_ ? settings_.duration : (k - 3) * h); };
  return 3.0 / (knot(i + 4) - knot(i + 1));
}

MatX TrajectoryProblem::controlPoints(const VecX& x) const {
  MatX P(n_, nj_);
  for (int i = 0; i < n_; ++i) {
    const int b = blockOf(i, n_);
    if (b < 0)
      P.row(i) = data_.start_joints.transpose();
    else
      P.row(i) = x.segment(b * nj_, nj_).transpose();
  }
  return P;
}

CubicBSplinePath TrajectoryProblem::path(const VecX& x) const {
  return CubicBSplinePath(settings_.duration, controlPoints(x));
}

double TrajectoryProblem::preGraspTime() const { return settings_.duration * pre_index_ / grid_; }

std::vector<double> TrajectoryProblem::gridTimes() const {
  std::vector<double> times;
  for (int j = 0; j <= grid_; ++j) times.push_back(settings_.duration * j / grid_);
  return times;
}

VecX TrajectoryProblem::initialGuess(const JointPath& reference) {
  // Least squares on the grid for the interior points, with a small
  // second-difference regulariser (well posed for any sampling).
  const int interior = n_ - 6;
  const VecX goal = reference.position(settings_.duration);
  MatX B = MatX::Zero(grid_ + 1, interior);
  MatX Y(grid_ + 1, nj_);
  for (int j = 0; j <= grid_; ++j) {
    const BSplineWeights& w = work_->grid_weights[j];
    VecX fixed = VecX::Zero(nj_);
    for (int k = 0; k < 4; ++k) {
      const int i = w.first + k;
      if (i <= 2)
        fixed += w.value[k] * data_.start_joints;
      else if (i >= n_ - 3)
        fixed += w.value[k] * goal;
      else
        B(j, i - 3) += w.value[k];
    }
    Y.row(j) = (reference.position(settings_.duration * j / grid_) - fixed).transpose();
  }
  MatX normal = B.transpose() * B;
  MatX rhs = B.transpose() * Y;
  const double mu = 1e-6 * normal.trace() / std::max(1, interior);
  for (int i = 0; i + 2 < interior; ++i) {
    const int idx[3] = {i, i + 1, i + 2};
    const double c[3] = {1.0, -2.0, 1.0};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) normal(idx[a], idx[b]) += mu * c[a] * c[b];
  }
  const MatX interior_points = normal.ldlt().solve(rhs);
  VecX x = VecX::Zero(nx_);
  for (int b = 0; b < interior; ++b) x.segment(b * nj_, nj_) = interior_points.row(b).transpose();
  x.segment(interior * nj_, nj_) = goal;
  x.head(first_phi_) = x.head(first_phi_).cwiseMax(x_lower_.head(first_phi_)).cwiseMin(x_upper_.head(first_phi_));
  return withConsistentDrift(x);
}

VecX TrajectoryProblem::withConsistentDrift(const VecX& x) {
  VecX out = x;
  if (settings_.base_mode != BaseMode::Free) return out;
  const Model& model = *data_.model;
  const MatX P = controlPoints(x);
  const double dt = settings_.duration / grid_;
  Vec3 phi = Vec3::Zero();
  for (int j = 0; j < grid_; ++j) {
    const BSplineWeights& w = work_->mid_weights[j];
    VecX q = VecX::Zero(nj_), qd = VecX::Zero(nj_);
    for (int k = 0; k < 4; ++k) {
      q += w.value[k] * P.row(w.first + k).transpose();
      qd += w.rate[k] * P.row(w.first + k).transpose();
    }
    BaseMotionData& base = work_->workers.front()->base;
    computeBaseMotion(model, base, q);
    phi = so3::log(so3::exp(phi) * so3::exp(freeBaseAngularVelocity(base, qd) * dt));
    out.segment<3>(first_phi_ + 3 * j) = phi;
  }
  return out;
}

void TrajectoryProblem::normaliseCosts(const VecX& x) {
  cost_scale_.setOnes();
  ProblemEvaluation e;
  evaluate(x, e, false);
  for (const Term& term : terms_) {
    if (!term.cost || term.name == "final_drift") continue;
    const double raw = e.cost_terms[term.index] / std::max(termWeight(term.name), 1e-300);
    cost_scale_[term.index] = 1.0 / std::max(raw, 1e-12);
  }
}

void TrajectoryProblem::relaxClearanceBounds(const VecX& x, double floor) {
  ProblemEvaluation e;
  evaluate(x, e, false);
  for (int r = first_clearance_; r < first_clearance_ + rows_clearance_; ++r)
    if (e.g[r] < g_lower_[r]) g_lower_[r] = std::max(floor, e.g[r]);
}

std::vector<Mat3> TrajectoryProblem::baseAttitudes(const VecX& x) {
  std::vector<Mat3> R{data_.R_IB0};
  for (int j = 1; j <= grid_; ++j)
    R.push_back(settings_.base_mode == BaseMode::Free ? Mat3(data_.R_IB0 * so3::exp(x.segment<3>(first_phi_ + 3 * (j - 1))))
                                                      : data_.R_IB0);
  return R;
}

// ------------------------------------------------------------------ evaluation

void TrajectoryProblem::evaluate(const VecX& x, ProblemEvaluation& out, bool derivatives) {
  const Model& model = *data_.model;
  Workspace& ws = *work_;
  using Worker = Workspace::Worker;
  const int threads = settings_.threads;
  const bool free_base = settings_.base_mode == BaseMode::Free;
  const int cost_count = static_cast<int>(cost_scale_.size());
  const double T = settings_.duration;
  const double dt = T / grid_;
  const double fd = settings_.finite_difference_step;
  const MatX P = controlPoints(x);

  out.cost_terms.setZero(cost_count);
  out.g.setZero(ng_);
  if (derivatives) {
    out.cost_term_gradients.setZero(cost_count, nx_);
    out.jacobian.setZero(ng_, nx_);
  }

  // Adds a sample's sensitivity (w.r.t. its q, q_dot, q_ddot) to columns of x.
  auto scatter = [&](const BSplineWeights& w, const MatX* dq, const MatX* dqd, const MatX* dqdd, auto&& target) {
    for (int k = 0; k < 4; ++k) {
      const int b = blockOf(w.first + k, n_);
      if (b < 0) continue;
      auto block = target.middleCols(b * nj_, nj_);
      if (dq) block += w.value[k] * *dq;
      if (dqd) block += w.rate[k] * *dqd;
      if (dqdd) block += w.acceleration[k] * *dqdd;
    }
  };
  auto sample = [&](const BSplineWeights& w, VecX& q, VecX& qd, VecX* qdd) {
    q.setZero(nj_);
    qd.setZero(nj_);
    if (qdd) qdd->setZero(nj_);
    for (int k = 0; k < 4; ++k) {
      const auto row = P.row(w.first + k).transpose();
      q += w.value[k] * row;
      qd += w.rate[k] * row;
      if (qdd) *qdd += w.acceleration[k] * row;
    }
  };
  ws.q.resize(grid_ + 1);
  ws.qd.resize(grid_ + 1);
  ws.qdd.resize(grid_ + 1);
  for (int j = 0; j <= grid_; ++j) sample(ws.grid_weights[j], ws.q[j], ws.qd[j], &ws.qdd[j]);
  ws.phi.assign(grid_ + 1, Vec3::Zero());
  if (free_base)
    for (int j = 1; j <= grid_; ++j) ws.phi[j] = x.segment<3>(first_phi_ + 3 * (j - 1));
  auto phiColumn = [&](int j) { return first_phi_ + 3 * (j - 1); };

  // Derivative of a 3-vector function of the joints (base-motion sums
  // evaluated at q) by central differences, one arm re-evaluated at a time.
  auto jointDerivative = [&](BaseMotionData& base, const VecX& q, const auto& f) {
    MatX J(3, nj_);
    VecX q_step = q;
    for (std::size_t a = 0; a < model.arms.size(); ++a) {
      const Arm& arm = model.arms[a];
      for (std::size_t i = 0; i < arm.bodies.size(); ++i) {
        const int k = arm.first_joint + static_cast<int>(i);
        q_step[k] = q[k] + fd;
        updateArm(model, base, static_cast<int>(a), q_step);
        combine(model, base);
        const Vec3 plus = f();
        q_step[k] = q[k] - fd;
        updateArm(model, base, static_cast<int>(a), q_step);
        combine(model, base);
        const Vec3 minus = f();
        q_step[k] = q[k];
        J.col(k) = (plus - minus) / (2.0 * fd);
      }
      updateArm(model, base, static_cast<int>(a), q);
    }
    combine(model, base);
    return J;
  };
  const Eigen::RowVectorXd no_gradient = Eigen::RowVectorXd::Zero(nj_);

  // ---- free base: angular velocity at midpoints, drift defects (rows of
  // midpoint j are its own; its base-rate gradient is summed afterwards)
  Eigen::RowVectorXd base_rate_gradient = Eigen::RowVectorXd::Zero(derivatives ? nx_ : 0);
  double base_rate = 0.0;
  if (free_base) {
    ws.qm.resize(grid_);
    ws.qdm.resize(grid_);
    ws.w.resize(grid_);
    ws.cost_dq.assign(grid_, no_gradient);
    ws.cost_dqd.assign(grid_, no_gradient);
    parallelFor(grid_, threads, [&](int j, int worker) {
      BaseMotionData& base = ws.workers[worker]->base;
      sample(ws.mid_weights[j], ws.qm[j], ws.qdm[j], nullptr);
      computeBaseMotion(model, base, ws.qm[j]);
      ws.w[j] = freeBaseAngularVelocity(base, ws.qdm[j]);
      const Vec3 a = ws.w[j] * dt;
      const Vec3 psi = so3::log(so3::exp(ws.phi[j]) * so3::exp(a));
      const int row = first_drift_ + 3 * j;
      out.g.segment<3>(row) = ws.phi[j + 1] - psi;
      if (!derivatives) return;
      const MatX dw_dqd = -base.G;
      const VecX& qdm = ws.qdm[j];
      const MatX dw_dq = jointDerivative(base, ws.qm[j], [&] { return freeBaseAngularVelocity(base, qdm); });
      const Mat3 Jr_psi_inverse = so3::rightJacobianInverse(psi);
      const Mat3 d_dw = -Jr_psi_inverse * so3::rightJacobian(a) * dt;
      const MatX dq = d_dw * dw_dq, dqd = d_dw * dw_dqd;
      scatter(ws.mid_weights[j], &dq, &dqd, nullptr, out.jacobian.middleRows(row, 3));
      out.jacobian.block<3, 3>(row, phiColumn(j + 1)) += Mat3::Identity();
      if (j >= 1)
        out.jacobian.block<3, 3>(row, phiColumn(j)) -=
            Jr_psi_inverse * so3::exp(a).transpose() * so3::rightJacobian(ws.phi[j]);
      ws.cost_dq[j] = 2.0 * dt * ws.w[j].transpose() * dw_dq;
      ws.cost_dqd[j] = 2.0 * dt * ws.w[j].transpose() * dw_dqd;
    });
    for (int j = 0; j < grid_; ++j) {
      base_rate += ws.w[j].squaredNorm() * dt;
      if (!derivatives) continue;
      const MatX gq = ws.cost_dq[j], gqd = ws.cost_dqd[j];
      scatter(ws.mid_weights[j], &gq, &gqd, nullptr, base_rate_gradient);
    }
  }

  // ---- costs
  for (const Term& term : terms_) {
    if (!term.cost) continue;
    double value = 0.0;
    Eigen::RowVectorXd gradient = Eigen::RowVectorXd::Zero(derivatives ? nx_ : 0);
    if (term.name == "smoothness") {
      const MatX QP = smoothness_ * P;
      value = (P.cwiseProduct(QP)).sum();
      if (derivatives)
        for (int i = 0; i < n_; ++i) {
          const int b = blockOf(i, n_);
          if (b >= 0) gradient.segment(b * nj_, nj_) += 2.0 * QP.row(i);
        }
    } else if (term.name == "final_drift") {
      const double s2 = settings_.drift_scale * settings_.drift_scale;
      value = ws.phi[grid_].squaredNorm() / s2;
      if (derivatives) gradient.segment<3>(phiColumn(grid_)) = (2.0 / s2) * ws.phi[grid_].transpose();
    } else if (term.name == "base_rate") {
      value = base_rate;
      if (derivatives) gradient = base_rate_gradient;
    } else if (term.name == "base_torque") {
      // L at grid points; T_B ~ (L_{j+1} - L_j) / dt.
      std::vector<Vec3> L(grid_ + 1);
      parallelFor(grid_ + 1, threads, [&](int j, int worker) {
        BaseMotionData& base = ws.workers[worker]->base;
        computeBaseMotion(model, base, ws.q[j]);
        L[j] = heldBaseAngularMomentum(base, ws.qd[j]);
      });
      for (int j = 0; j < grid_; ++j) value += (L[j + 1] - L[j]).squaredNorm() / dt;
      if (derivatives) {
        ws.cost_dq.assign(grid_ + 1, no_gradient);
        ws.cost_dqd.assign(grid_ + 1, no_gradient);
        parallelFor(grid_ + 1, threads, [&](int j, int worker) {
          BaseMotionData& base = ws.workers[worker]->base;
          Vec3 c = Vec3::Zero();  // d value / d L_j
          if (j > 0) c += 2.0 * (L[j] - L[j - 1]) / dt;
          if (j < grid_) c -= 2.0 * (L[j + 1] - L[j]) / dt;
          computeBaseMotion(model, base, ws.q[j]);
          const VecX& qd = ws.qd[j];
          const MatX dL_dq = jointDerivative(base, ws.q[j], [&] { return heldBaseAngularMomentum(base, qd); });
          ws.cost_dq[j] = c.transpose() * dL_dq;
          ws.cost_dqd[j] = c.transpose() * base.A;
        });
        for (int j = 0; j <= grid_; ++j) {
          const MatX gq = ws.cost_dq[j], gqd = ws.cost_dqd[j];
          scatter(ws.grid_weights[j], &gq, &gqd, nullptr, gradient);
        }
      }
    }
    const double weight = cost_scale_[term.index] * termWeight(term.name);
    out.cost_terms[term.index] = weight * value;
    if (derivatives) out.cost_term_gradients.row(term.index) = weight * gradient;
  }
  out.cost = out.cost_terms.sum();
  if (derivatives) out.cost_gradient = out.cost_term_gradients.colwise().sum().transpose();

  // ---- base pose and sensitivities at a grid point
  struct BasePose {
    VecX q_full;
    Mat3 R;        // R_IB
    MatX dp_dq;    // d p_IB / d joints (3 x nj)
    Mat3 dp_deps;  // d p_IB / d eps (right increment of the attitude)
  };
  auto basePoseAt = [&](BaseMotionData& base, const VecX& q, const Vec3& phi) {
    BasePose pose;
    pose.R = data_.R_IB0 * so3::exp(phi);
    pose.q_full = configurationWithCenterOfMass(model, base, pose.R, data_.c_I, q);
    pose.dp_dq = -pose.R * base.C;
    pose.dp_deps = pose.R * so3::hat(base.c_B);
    return pose;
  };
  auto basePose = [&](BaseMotionData& base, int j) { return basePoseAt(base, ws.q[j], ws.phi[j]); };
  // Row Jacobian from sensitivities to the joints and to the attitude's
  // right increment eps at grid point j (eps = J_r(phi_j) dphi_j).
  auto addRow = [&](int row, int j, const Eigen::RowVectorXd& d_dq, const Eigen::RowVector3d& d_deps) {
    const MatX dq = d_dq;
    scatter(ws.grid_weights[j], &dq, nullptr, nullptr, out.jacobian.row(row));
    if (free_base && j >= 1) out.jacobian.block<1, 3>(row, phiColumn(j)) += d_deps * so3::rightJacobian(ws.phi[j]);
  };

  // ---- clearance: the rows of one instant (a grid point or an extra
  // instant), its categories' minima at joints q and drift phi, where phi
  // is sum_k weight_k phi_{j_k} over the grid points listed in `drift`.
  const int categories = static_cast<int>(categories_.size());
  struct DriftWeight {
    int grid_point;
    double weight;
  };
  auto clearanceRowsAt = [&](Worker& worker, const CollisionModel& cm, const VecX& q, const Vec3& phi,
                             const BSplineWeights& weights, int first_row, std::initializer_list<DriftWeight> drift) {
    const BasePose pose = basePoseAt(worker.base, q, phi);
    const ClearanceResult result = clearance(cm, worker.collision, pose.q_full);
    for (int c = 0; c < categories; ++c) {
      const int row = first_row + c;
      const PairDistance& pd = result.category(categories_[c]);
      if (pd.pair < 0) {
        out.g[row] = kNoPair;
        continue;
      }
      out.g[row] = pd.distance;
      if (!derivatives) continue;
      const VecX g = distanceGradient(cm, worker.collision, pd);
      const Vec3 g_v = g.head<3>(), g_w = g.segment<3>(3);
      const MatX d_dq = g.tail(nj_).transpose() + g_v.transpose() * pose.dp_dq;
      scatter(weights, &d_dq, nullptr, nullptr, out.jacobian.row(row));
      if (!free_base) continue;
      const Eigen::RowVector3d d_dphi = (g_w.transpose() + g_v.transpose() * pose.dp_deps) * so3::rightJacobian(phi);
      for (const DriftWeight& d : drift)
        if (d.grid_point >= 1) out.jacobian.block<1, 3>(row, phiColumn(d.grid_point)) += d.weight * d_dphi;
    }
  };
  auto clearanceRows = [&](Worker& worker, int j) {
    const CollisionModel& cm = j > pre_index_ ? *data_.grasp_collision : *data_.collision;
    clearanceRowsAt(worker, cm, ws.q[j], ws.phi[j], ws.grid_weights[j], first_clearance_ + (j - 1) * categories,
                    {{j, 1.0}});
  };

  // ---- tool terms (rows of grid point j are its own)
  auto toolRows = [&](Worker& worker, int j, int first_row, bool approach, bool pre) {
    const BasePose pose = basePose(worker.base, j);
    forwardKinematics(model, worker.kinematics, pose.q_full);
    for (std::size_t g = 0; g < data_.goals.size(); ++g) {
      const ArmGoal& goal = data_.goals[g];
      const Eigen::Isometry3d X_IT = toolPose(model, worker.kinematics, goal.arm);
      const Eigen::Isometry3d& X_des = (pre && !approach) ? goal.X_IPre : goal.X_IG;
      const Vec3 e_R = so3::log(X_des.linear() * X_IT.linear().transpose());
      const int row = first_row + static_cast<int>(g) * (approach ? 5 : 6);
      if (approach) {
        const Vec3 offset = X_IT.translation() - goal.X_IG.translation();
        out.g[row] = goal.X_IG.linear().col(0).dot(offset);
        out.g[row + 1] = goal.X_IG.linear().col(1).dot(offset);
        out.g.segment<3>(row + 2) = e_R;
      } else {
        out.g.segment<3>(row) = X_des.translation() - X_IT.translation();
        out.g.segment<3>(row + 3) = e_R;
      }
      if (!derivatives) continue;
      const MatX J = toolJacobian(model, worker.kinematics, goal.arm);
      // [dp_T; dtheta_T] per joint and per eps, the base following.
      const MatX d_dq = J.rightCols(nj_) + J.leftCols<3>() * pose.dp_dq;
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
      for (int r = 0; r < rows; ++r) addRow(row + r, j, e_dq.row(r), e_deps.row(r));
    }
  };
  const int goals = static_cast<int>(data_.goals.size());
  parallelFor(grid_, threads, [&](int index, int worker_index) {
    Worker& worker = *ws.workers[worker_index];
    const int j = grid_ - index;  // the end first: it has the most rows
    clearanceRows(worker, j);
    if (goals == 0) return;
    if (j == grid_) toolRows(worker, grid_, first_grasp_, false, false);
    if (j == pre_index_) toolRows(worker, pre_index_, first_pre_, false, true);
    if (j > pre_index_ && j < grid_) toolRows(worker, j, first_approach_ + (j - pre_index_ - 1) * 5 * goals, true, false);
  });

  // ---- clearance at the extra instants (the drift interpolated)
  const int extras = static_cast<int>(settings_.extra_clearance_times.size());
  parallelFor(extras, threads, [&](int e, int worker_index) {
    const double t = settings_.extra_clearance_times[e];
    const int j = extraInterval(e);
    const double s = std::clamp(t / dt - j, 0.0, 1.0);
    VecX q, qd;
    sample(ws.extra_weights[e], q, qd, nullptr);
    const Vec3 phi = (1.0 - s) * ws.phi[j] + s * ws.phi[j + 1];
    const CollisionModel& cm = t > preGraspTime() ? *data_.grasp_collision : *data_.collision;
    clearanceRowsAt(*ws.workers[worker_index], cm, q, phi, ws.extra_weights[e], first_extra_ + e * categories,
                    {{j, 1.0 - s}, {j + 1, s}});
  });

  // ---- rates (linear): the derivative's control points
  for (int i = 2, r = first_rate_; i <= n_ - 4; ++i) {
    const double c = rateCoefficient(i);
    for (int k = 0; k < nj_; ++k, ++r) {
      out.g[r] = c * (P(i + 1, k) - P(i, k));
      if (!derivatives) continue;
      const int b0 = blockOf(i, n_), b1 = blockOf(i + 1, n_);
      if (b1 >= 0) out.jacobian(r, b1 * nj_ + k) += c;
      if (b0 >= 0) out.jacobian(r, b0 * nj_ + k) -= c;
    }
  }
}

// ------------------------------------------------------------------ derivative check

DerivativeCheck checkDerivatives(DifferentiableProblem& problem, const VecX& x, double step) {
  const int nx = problem.variableCount();
  ProblemEvaluation analytic;
  problem.evaluate(x, analytic, true);
  const int costs = static_cast<int>(analytic.cost_terms.size());
  MatX numeric_costs(costs, nx);
  MatX numeric_jacobian(problem.constraintCount(), nx);
  ProblemEvaluation plus, minus;
  for (int c = 0; c < nx; ++c) {
    VecX xp = x, xm = x;
    xp[c] += step;
    xm[c] -= step;
    problem.evaluate(xp, plus, false);
    problem.evaluate(xm, minus, false);
    numeric_costs.col(c) = (plus.cost_terms - minus.cost_terms) / (2.0 * step);
    numeric_jacobian.col(c) = (plus.g - minus.g) / (2.0 * step);
  }
  DerivativeCheck check;
  const auto& structure = problem.rowColumns();
  for (const auto& term : problem.terms()) {
    DerivativeCheck::TermError error;
    error.name = term.name;
    const int first = term.cost ? term.index : term.index;
    for (int r = 0; r < term.rows; ++r) {
      const int row = first + r;
      std::vector<bool> in_structure(nx, term.cost);
      if (!term.cost)
        for (int c : structure[row]) in_structure[c] = true;
      for (int c = 0; c < nx; ++c) {
        const double num = term.cost ? numeric_costs(row, c) : numeric_jacobian(row, c);
        const double ana = term.cost ? analytic.cost_term_gradients(row, c) : analytic.jacobian(row, c);
        error.scale = std::max(error.scale, std::abs(num));
        const double diff = std::abs(num - ana);
        if (diff > error.max_abs_error) {
          error.max_abs_error = diff;
          error.row = row;
          error.column = c;
        }
        if (!in_structure[c] && std::abs(num) > 1e-7) error.outside_structure = true;
      }
    }
    check.worst_relative = std::max(check.worst_relative, error.max_abs_error / std::max(error.scale, 1e-8));
    check.terms.push_back(error);
  }
  return check;
}

}  // namespace srw
