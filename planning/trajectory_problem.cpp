#include "planning/trajectory_problem.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/kinematics.hpp"
#include "core/parallel.hpp"
#include "core/rotation.hpp"
#include "planning/so3.hpp"
#include "planning/trajectory_terms.hpp"

namespace srw {

const char* baseModeName(BaseMode mode) { return mode == BaseMode::Free ? "free" : "held"; }

// ------------------------------------------------------------------ transcription

TrajectoryTranscription::TrajectoryTranscription(TrajectoryProblemData data_in, TrajectoryProblemSettings settings_in)
    : data(std::move(data_in)), settings(std::move(settings_in)) {
  if (!data.model || !data.collision || !data.grasp_collision)
    throw std::invalid_argument("TrajectoryProblem: model and collision models are required");
  if (settings.control_points < 8) throw std::invalid_argument("TrajectoryProblem: needs >= 8 control points");
  if (settings.approach_intervals < 1 || settings.approach_intervals > settings.control_points - 5)
    throw std::invalid_argument("TrajectoryProblem: approach_intervals out of range");
  if (settings.subsamples < 1 || !(settings.duration > 0.0))
    throw std::invalid_argument("TrajectoryProblem: subsamples >= 1 and a positive duration are required");
  n = settings.control_points;
  nj = data.model->nj;
  grid = settings.subsamples * (n - 3);
  first_drift = (n - 5) * nj;
  nx = first_drift + (freeBase() ? 3 * grid : 0);
  pre_index = settings.subsamples * (n - 3 - settings.approach_intervals);
  dt = settings.duration / grid;
  if (settings.threads < 1) throw std::invalid_argument("TrajectoryProblem: threads >= 1 is required");

  // Categories that have pairs (in the full model). Base-world pairs (the
  // base cylinder and the target box) are left to the verification: their
  // distance comes from FCL's GJK, good to ~1e-3 m but not smooth enough to
  // differentiate, and it changes only by the base's small recoil.
  bool present[kPairCategoryCount] = {};
  for (const CollisionPair& p : data.collision->pairs()) present[static_cast<int>(p.category)] = true;
  for (int c = 0; c < kPairCategoryCount; ++c)
    if (present[c] && static_cast<PairCategory>(c) != PairCategory::BaseWorld)
      categories.push_back(static_cast<PairCategory>(c));

  const double T = settings.duration;
  for (int j = 0; j <= grid; ++j) grid_weights.push_back(CubicBSplinePath::weightsOf(T, n, j == grid ? T : j * dt));
  for (int j = 0; j < grid; ++j) mid_weights.push_back(CubicBSplinePath::weightsOf(T, n, (j + 0.5) * dt));
  for (double t : settings.extra_clearance_times) {
    if (!(t > 0.0 && t < T))
      throw std::invalid_argument("TrajectoryProblem: extra clearance times must be inside (0, duration)");
    extra_weights.push_back(CubicBSplinePath::weightsOf(T, n, t));
  }
}

int TrajectoryTranscription::block(int i) const {
  if (i <= 2) return -1;
  if (i >= n - 3) return n - 6;
  return i - 3;
}

int TrajectoryTranscription::extraInterval(int e) const {
  return std::clamp(static_cast<int>(std::floor(settings.extra_clearance_times[e] / dt)), 0, grid - 1);
}

MatX TrajectoryTranscription::controlPoints(const VecX& x) const {
  MatX P(n, nj);
  for (int i = 0; i < n; ++i) {
    const int b = block(i);
    if (b < 0)
      P.row(i) = data.start_joints.transpose();
    else
      P.row(i) = x.segment(b * nj, nj).transpose();
  }
  return P;
}

void TrajectoryTranscription::sample(const BSplineWeights& w, const MatX& P, VecX& q, VecX& qd, VecX* qdd) const {
  q.setZero(nj);
  qd.setZero(nj);
  if (qdd) qdd->setZero(nj);
  for (int k = 0; k < 4; ++k) {
    const auto row = P.row(w.first + k).transpose();
    q += w.value[k] * row;
    qd += w.rate[k] * row;
    if (qdd) *qdd += w.acceleration[k] * row;
  }
}

std::vector<int> TrajectoryTranscription::sampleColumns(const BSplineWeights& w,
                                                        const std::vector<int>& drift_points) const {
  std::vector<int> columns;
  std::vector<int> blocks;
  for (int k = 0; k < 4; ++k) {
    const int b = block(w.first + k);
    if (b >= 0 && std::find(blocks.begin(), blocks.end(), b) == blocks.end()) blocks.push_back(b);
  }
  std::sort(blocks.begin(), blocks.end());
  for (int b : blocks)
    for (int c = 0; c < nj; ++c) columns.push_back(b * nj + c);
  if (freeBase())
    for (int j : drift_points)
      if (j >= 1)
        for (int c = 0; c < 3; ++c) columns.push_back(driftColumn(j) + c);
  std::sort(columns.begin(), columns.end());
  return columns;
}

TrajectoryCache::TrajectoryCache(const Model& model, const CollisionModel& cm, int threads) {
  for (int t = 0; t < threads; ++t) workers_.push_back(std::make_unique<Worker>(model, cm));
}

// ------------------------------------------------------------------ set-up

TrajectoryProblem::TrajectoryProblem(TrajectoryProblemData data, TrajectoryProblemSettings settings)
    : t_(std::move(data), std::move(settings)) {
  cache_ = std::make_unique<TrajectoryCache>(*t_.data.model, *t_.data.collision, t_.settings.threads);
  // The terms, in the order of the cost terms and of the constraint rows.
  addCost(std::make_unique<SmoothnessCost>(t_));
  if (t_.freeBase()) {
    addCost(std::make_unique<FinalDriftCost>(t_));
    addCost(std::make_unique<BaseRateCost>(t_));
    addConstraint(std::make_unique<DriftDefects>(t_));
  } else {
    addCost(std::make_unique<BaseTorqueCost>(t_));
  }
  addConstraint(std::make_unique<GridClearance>(t_));
  grid_clearance_ = constraints_.back().get();
  if (!t_.data.goals.empty()) {
    addConstraint(std::make_unique<ToolPoseConstraint>(t_, ToolPoseConstraint::Frame::Grasp));
    addConstraint(std::make_unique<ToolPoseConstraint>(t_, ToolPoseConstraint::Frame::PreGrasp));
    addConstraint(std::make_unique<ApproachConstraint>(t_));
  }
  addConstraint(std::make_unique<RateLimits>(t_));
  if (!t_.settings.extra_clearance_times.empty()) {
    addConstraint(std::make_unique<ExtraClearance>(t_));
    extra_clearance_ = constraints_.back().get();
  }
}

TrajectoryProblem::~TrajectoryProblem() = default;

void TrajectoryProblem::addCost(std::unique_ptr<CostTerm> term) {
  if (!term) throw std::invalid_argument("TrajectoryProblem::addCost: no term");
  costs_.push_back(std::move(term));
  layOut();
}

void TrajectoryProblem::addConstraint(std::unique_ptr<ConstraintTerm> term) {
  if (!term) throw std::invalid_argument("TrajectoryProblem::addConstraint: no term");
  constraints_.push_back(std::move(term));
  layOut();
}

void TrajectoryProblem::layOut() {
  // Rows: each constraint term's block after the previous one's.
  terms_.clear();
  for (std::size_t k = 0; k < costs_.size(); ++k) terms_.push_back({costs_[k]->name(), true, static_cast<int>(k), 1});
  first_row_.clear();
  pointwise_.clear();
  int row = 0;
  for (std::size_t k = 0; k < constraints_.size(); ++k) {
    const ConstraintTerm& term = *constraints_[k];
    first_row_.push_back(row);
    terms_.push_back({term.name(), false, row, term.rows()});
    if (term.pointwise()) pointwise_.push_back(static_cast<int>(k));
    row += term.rows();
  }
  ng_ = row;

  row_columns_.assign(ng_, {});
  constexpr double inf = 1e19;  // Ipopt's "no bound"
  g_lower_.setZero(ng_);
  g_upper_.setZero(ng_);
  for (std::size_t k = 0; k < constraints_.size(); ++k) {
    const ConstraintTerm& term = *constraints_[k];
    std::vector<std::vector<int>> columns = term.rowColumns();
    if (static_cast<int>(columns.size()) != term.rows())
      throw std::logic_error("TrajectoryProblem: term " + term.name() + " gives a structure of the wrong size");
    std::move(columns.begin(), columns.end(), row_columns_.begin() + first_row_[k]);
    term.bounds(g_lower_.segment(first_row_[k], term.rows()), g_upper_.segment(first_row_[k], term.rows()));
  }

  // Variable bounds (the drift variables are free).
  x_lower_.setConstant(t_.nx, -inf);
  x_upper_.setConstant(t_.nx, inf);
  for (int b = 0; b < t_.n - 5; ++b) {
    x_lower_.segment(b * t_.nj, t_.nj) = t_.data.bounds.lower;
    x_upper_.segment(b * t_.nj, t_.nj) = t_.data.bounds.upper;
  }
  cost_scale_ = VecX::Ones(static_cast<int>(costs_.size()));
  cost_gradients_.resize(costs_.size());
}

CubicBSplinePath TrajectoryProblem::path(const VecX& x) const {
  return CubicBSplinePath(t_.settings.duration, controlPoints(x));
}

std::vector<double> TrajectoryProblem::gridTimes() const {
  std::vector<double> times;
  for (int j = 0; j <= t_.grid; ++j) times.push_back(t_.settings.duration * j / t_.grid);
  return times;
}

VecX TrajectoryProblem::initialGuess(const JointPath& reference) {
  // Least squares on the grid for the interior points, with a small
  // second-difference regulariser (well posed for any sampling).
  const int interior = t_.n - 6;
  const VecX goal = reference.position(t_.settings.duration);
  MatX B = MatX::Zero(t_.grid + 1, interior);
  MatX Y(t_.grid + 1, t_.nj);
  for (int j = 0; j <= t_.grid; ++j) {
    const BSplineWeights& w = t_.grid_weights[j];
    VecX fixed = VecX::Zero(t_.nj);
    for (int k = 0; k < 4; ++k) {
      const int i = w.first + k;
      if (i <= 2)
        fixed += w.value[k] * t_.data.start_joints;
      else if (i >= t_.n - 3)
        fixed += w.value[k] * goal;
      else
        B(j, i - 3) += w.value[k];
    }
    Y.row(j) = (reference.position(t_.settings.duration * j / t_.grid) - fixed).transpose();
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
  VecX x = VecX::Zero(t_.nx);
  for (int b = 0; b < interior; ++b) x.segment(b * t_.nj, t_.nj) = interior_points.row(b).transpose();
  x.segment(interior * t_.nj, t_.nj) = goal;
  x.head(t_.first_drift) = x.head(t_.first_drift).cwiseMax(x_lower_.head(t_.first_drift)).cwiseMin(x_upper_.head(t_.first_drift));
  return withConsistentDrift(x);
}

VecX TrajectoryProblem::withConsistentDrift(const VecX& x) {
  VecX out = x;
  if (!t_.freeBase()) return out;
  const Model& model = *t_.data.model;
  const MatX P = controlPoints(x);
  const double dt = t_.settings.duration / t_.grid;
  Vec3 phi = Vec3::Zero();
  for (int j = 0; j < t_.grid; ++j) {
    const BSplineWeights& w = t_.mid_weights[j];
    VecX q = VecX::Zero(t_.nj), qd = VecX::Zero(t_.nj);
    for (int k = 0; k < 4; ++k) {
      q += w.value[k] * P.row(w.first + k).transpose();
      qd += w.rate[k] * P.row(w.first + k).transpose();
    }
    BaseMotionData& base = cache_->worker(0).base;
    computeBaseMotion(model, base, q);
    phi = so3::log(so3::exp(phi) * so3::exp(freeBaseAngularVelocity(base, qd) * dt));
    out.segment<3>(t_.first_drift + 3 * j) = phi;
  }
  return out;
}

void TrajectoryProblem::normaliseCosts(const VecX& x) {
  cost_scale_.setOnes();
  ProblemEvaluation e;
  evaluate(x, e, false);
  for (std::size_t k = 0; k < costs_.size(); ++k) {
    if (!costs_[k]->normalised()) continue;
    const double raw = e.cost_terms[k] / std::max(costs_[k]->weight(), 1e-300);
    cost_scale_[k] = 1.0 / std::max(raw, 1e-12);
  }
}

int TrajectoryProblem::firstRow(const ConstraintTerm* term) const {
  const auto it = std::find_if(constraints_.begin(), constraints_.end(),
                               [&](const auto& candidate) { return candidate.get() == term; });
  return first_row_[it - constraints_.begin()];
}

void TrajectoryProblem::relaxClearanceBounds(const VecX& x, double floor, const JointPath* reference) {
  ProblemEvaluation e;
  evaluate(x, e, false);
  const int first = firstRow(grid_clearance_);
  if (reference) {
    // The same rows at the reference's joints from the pre-grasp on (x's
    // drift): the cache evaluate(x) filled, those joints replaced.
    ProblemEvaluation at_reference;
    at_reference.g = e.g;
    TrajectoryCache& cache = *cache_;
    const ConstraintRows rows(at_reference, first, grid_clearance_->rows());
    for (int j = t_.pre_index; j <= t_.grid; ++j) {
      cache.q[j] = reference->position(t_.settings.duration * j / t_.grid);
      grid_clearance_->evaluateAt(j, cache.worker(0), cache, rows);
    }
    e.g = e.g.cwiseMin(at_reference.g);
  }
  const auto relax = [&](const ConstraintTerm* term) {
    const int begin = firstRow(term);
    for (int r = begin; r < begin + term->rows(); ++r)
      if (e.g[r] < g_lower_[r]) g_lower_[r] = std::max(floor, e.g[r]);
  };
  relax(grid_clearance_);
  if (extra_clearance_) relax(extra_clearance_);
}

std::vector<Mat3> TrajectoryProblem::baseAttitudes(const VecX& x) {
  std::vector<Mat3> R{t_.data.R_IB0};
  for (int j = 1; j <= t_.grid; ++j)
    R.push_back(t_.freeBase() ? Mat3(t_.data.R_IB0 * so3::exp(x.segment<3>(t_.first_drift + 3 * (j - 1))))
                                                      : t_.data.R_IB0);
  return R;
}

// ------------------------------------------------------------------ evaluation

void TrajectoryProblem::fillCache(const VecX& x, bool derivatives) {
  TrajectoryCache& cache = *cache_;
  const Model& model = *t_.data.model;
  const int grid = t_.grid;
  cache.derivatives = derivatives;
  cache.P = controlPoints(x);
  cache.q.resize(grid + 1);
  cache.qd.resize(grid + 1);
  cache.qdd.resize(grid + 1);
  for (int j = 0; j <= grid; ++j) t_.sample(t_.grid_weights[j], cache.P, cache.q[j], cache.qd[j], &cache.qdd[j]);
  cache.phi.assign(grid + 1, Vec3::Zero());
  if (!t_.freeBase()) return;
  for (int j = 1; j <= grid; ++j) cache.phi[j] = x.segment<3>(t_.driftColumn(j));
  // The base's angular velocity at the midpoints (the drift defects and the
  // base-rate cost), and its derivatives: d/dq by differences, so the most
  // expensive part of the free base, done once here for both.
  cache.qm.resize(grid);
  cache.qdm.resize(grid);
  cache.w.resize(grid);
  cache.dw_dq.resize(grid);
  cache.dw_dqd.resize(grid);
  parallelFor(grid, cache.threads(), [&](int j, int worker) {
    BaseMotionData& base = cache.worker(worker).base;
    t_.sample(t_.mid_weights[j], cache.P, cache.qm[j], cache.qdm[j], nullptr);
    computeBaseMotion(model, base, cache.qm[j]);
    cache.w[j] = freeBaseAngularVelocity(base, cache.qdm[j]);
    if (!derivatives) return;
    cache.dw_dqd[j] = -base.G;
    const VecX& qdm = cache.qdm[j];
    cache.dw_dq[j] = jointDerivative(model, base, cache.qm[j], t_.settings.finite_difference_step,
                                     [&] { return freeBaseAngularVelocity(base, qdm); });
  });
}

void TrajectoryProblem::evaluate(const VecX& x, ProblemEvaluation& out, bool derivatives) {
  fillCache(x, derivatives);
  const TrajectoryCache& cache = *cache_;
  const int cost_count = static_cast<int>(costs_.size());
  out.cost_terms.setZero(cost_count);
  out.g.setZero(ng_);
  if (derivatives) {
    out.cost_term_gradients.setZero(cost_count, t_.nx);
    out.jacobian.setZero(ng_, t_.nx);
  }

  // Costs: the weighted, normalised sum.
  for (int k = 0; k < cost_count; ++k) {
    const CostTerm& term = *costs_[k];
    Eigen::RowVectorXd& gradient = cost_gradients_[k];
    if (derivatives) gradient.setZero(t_.nx);
    const double value = term.value(cache, derivatives ? &gradient : nullptr);
    const double weight = cost_scale_[k] * term.weight();
    out.cost_terms[k] = weight * value;
    if (derivatives) out.cost_term_gradients.row(k) = weight * gradient;
  }
  out.cost = out.cost_terms.sum();
  if (derivatives) out.cost_gradient = out.cost_term_gradients.colwise().sum().transpose();

  // Constraints: each term's whole-term part, then one parallel loop over
  // the grid points for every term with rows there (each writes only its
  // own rows, so the order of the points and the threads does not matter).
  std::vector<ConstraintRows> rows;
  rows.reserve(constraints_.size());
  for (std::size_t k = 0; k < constraints_.size(); ++k) {
    rows.emplace_back(out, first_row_[k], constraints_[k]->rows());
    constraints_[k]->evaluate(cache, rows.back());
  }
  parallelFor(t_.grid, cache.threads(), [&](int index, int worker_index) {
    TrajectoryCache::Worker& worker = cache.worker(worker_index);
    const int j = t_.grid - index;  // the end first: it has the most rows
    for (int k : pointwise_) constraints_[k]->evaluateAt(j, worker, cache, rows[k]);
  });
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
    const int first = term.index;  // the cost term's index, or the first constraint row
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
