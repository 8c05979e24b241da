#pragma once
/// @file
/// The trajectory-optimisation problem of the capture (solved by Ipopt in
/// trajectory_optimizer.hpp), as a plain differentiable problem
///   minimise f(x) = sum of cost terms   s.t.  g_l <= g(x) <= g_u,  x_l <= x <= x_u,
/// so that one generic finite-difference check (checkDerivatives) covers
/// every cost and constraint term, Crocoddyl-style.
///
/// Terms. The problem is a sum of term objects (CostTerm, ConstraintTerm;
/// Crocoddyl's cost sum and constraint manager are the model), each with its
/// name, rows, bounds, structure, value and derivatives (and weight, for a
/// cost), all reading one TrajectoryCache filled once per evaluation. The
/// problem lays out the rows from the registered list in its order. Adding
/// one: see TrajectoryProblem. The built-in terms (trajectory_terms.hpp,
/// their names in brackets) are listed below.
///
/// Transcription. The joint trajectory is a clamped uniform cubic B-spline
/// (joint_path.hpp) of n control points over a fixed duration T; the joints
/// are fully actuated, so the spline itself is the motion (no dynamic
/// defects to close) and torques follow from inverse dynamics. Variables x:
/// the interior control points P_3..P_{n-4} and the goal configuration
/// q_goal = P_{n-3} = P_{n-2} = P_{n-1}; P_0 = P_1 = P_2 = the start. So the
/// motion starts and ends at rest with zero acceleration by construction
/// (the tool's zero final velocity), and the convex-hull property turns the
/// joint position bounds into bounds on x and the rate bounds into linear
/// constraints on control-point differences (sufficient for the whole curve).
/// Torque limits are met afterwards by time scaling: without gravity every
/// torque of a motion slowed by s scales by 1/s^2 exactly (the joint path,
/// hence clearance and drift, unchanged); see trajectory_optimizer.hpp.
///
/// Samples. A uniform grid s_j = j T / N, N = m (n - 3) (m sub-samples per
/// knot interval): clearance, tool and approach constraints at grid points,
/// the base's angular velocity at sub-interval midpoints.
///
/// Base. Position from the fixed system centre of mass (core/base_motion.hpp)
/// in both modes. Attitude:
/// - held: the start attitude R_0 throughout;
/// - free: R(s_j) = R_0 Exp(phi_j), with the drift phi_j (j = 1..N) further
///   variables (phi_0 = 0) tied by defect constraints, multiple-shooting
///   style,
///     phi_{j+1} = Log(Exp(phi_j) Exp(w_j h)),  w_j = -G(q) q_dot
///   at the midpoint of [s_j, s_{j+1}], h = T / N (the momentum relation,
///   integrated by the exponential midpoint rule). So every term that
///   depends on the base pose at s_j depends on phi_j and the local control
///   points only, and the Jacobian stays banded.
///
/// Cost terms (each but the final drift normalised by its value at the
/// initial guess, floored):
/// - smoothness [smoothness]: integral of |q_ddot|^2 (exact quadratic form);
/// - free: final drift |Log D_N|^2 / drift_scale^2 [final_drift] and the base
///   rate integral of |w|^2 [base_rate] (disturbance along the way);
/// - held: the integral of |T_B|^2 with T_B = dL/dt, L = A(q) q_dot (the base
///   torque holding needs), by differences of L between grid points
///   [base_torque].
/// Constraint terms, in the order of their rows:
/// - drift (free) [drift_defects]: the defects above;
/// - clearance [clearance]: per grid point and category (arm-arm, arm-self, arm-base,
///   arm-world, base-world: categories with pairs), the minimum signed
///   distance >= margin (after the pre-grasp the grasp model, which lets each
///   tool touch the target); gradient from the witness points
///   (collision/clearance.hpp) plus the base's motion;
/// - grasp [grasp]: every tool at its grasp frame at T (position and rotation
///   vector, equalities);
/// - pre-grasp [pregrasp]: every tool at its pre-grasp frame at the pre-grasp time;
/// - approach [approach]: between them, each tool within a tolerance of the approach
///   line (two lateral components) and of the grasp orientation;
/// - rates [rate_limits]: the derivative's control points 3 (P_{i+1} - P_i) /
///   (k_{i+4} - k_{i+1}) within the rate limits (linear; k the knots);
/// - clearance at the extra instants [clearance_refined], when there are any
///   (TrajectoryProblemSettings::extra_clearance_times).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "collision/clearance.hpp"
#include "core/base_motion.hpp"
#include "planning/inverse_kinematics.hpp"
#include "planning/joint_path.hpp"

namespace srw {

enum class BaseMode { Free, Held };
const char* baseModeName(BaseMode mode);  ///< "free", "held"

/// One arm's goal: its grasp and pre-grasp frames (tool frame, in I).
struct ArmGoal {
  int arm = -1;
  Eigen::Isometry3d X_IG = Eigen::Isometry3d::Identity();    ///< grasp
  Eigen::Isometry3d X_IPre = Eigen::Isometry3d::Identity();  ///< pre-grasp
};

struct TrajectoryProblemSettings {
  BaseMode base_mode = BaseMode::Free;
  double duration = 10.0;      ///< T [s]
  int control_points = 20;     ///< n >= 8
  int approach_intervals = 3;  ///< knot intervals after the pre-grasp (>= 1)
  int subsamples = 4;          ///< m: grid points per knot interval
  double margin = 0.02;        ///< [m]
  double approach_tolerance = 0.002;        ///< lateral [m]
  double approach_angle_tolerance = 0.005;  ///< per rotation-vector component [rad]
  double drift_scale = 1e-3;   ///< [rad]
  double weight_drift = 1.0;
  double weight_base_rate = 1.0;
  double weight_base_torque = 1.0;
  double weight_smoothness = 1.0;
  double finite_difference_step = 1e-6;  ///< [rad], for the momentum terms
  /// Further instants of the clearance rows, between grid points [s]: where
  /// a continuous check of an earlier solution found the motion closer than
  /// the grid saw (refinement). The free base's drift there is interpolated
  /// linearly between the neighbouring grid points' drift variables (the
  /// drift changes by ~1e-4 rad between them).
  std::vector<double> extra_clearance_times;
  /// Threads evaluating the grid points (each with its own workspace); the
  /// values and derivatives are the same for any count, bit for bit.
  int threads = 1;
};

/// Everything fixed about one capture's optimisation.
struct TrajectoryProblemData {
  const Model* model = nullptr;
  const CollisionModel* collision = nullptr;        ///< every pair checked
  const CollisionModel* grasp_collision = nullptr;  ///< tools may touch the target (after the pre-grasp)
  Mat3 R_IB0 = Mat3::Identity();  ///< start attitude
  Vec3 c_I = Vec3::Zero();        ///< system centre of mass
  VecX start_joints;
  std::vector<ArmGoal> goals;
  JointBounds bounds;
  VecX rate_limit;                ///< [rad/s], per joint
};

/// Values (and optionally derivatives) of the problem at x.
struct ProblemEvaluation {
  double cost = 0.0;
  VecX cost_terms;        ///< per cost term (sums to cost)
  VecX g;                 ///< constraints
  VecX cost_gradient;     ///< df/dx
  MatX cost_term_gradients;  ///< rows: per cost term
  MatX jacobian;          ///< dg/dx (dense; structure in rowColumns)
};

/// A differentiable NLP with named terms (what checkDerivatives needs).
class DifferentiableProblem {
 public:
  struct Term {
    std::string name;
    bool cost = false;  ///< a cost term (index `index` of cost_terms) or a block of constraint rows
    int index = 0;      ///< cost term index, or first constraint row
    int rows = 1;       ///< constraint rows (1 for costs)
  };
  virtual ~DifferentiableProblem() = default;
  virtual int variableCount() const = 0;
  virtual int constraintCount() const = 0;
  virtual const std::vector<Term>& terms() const = 0;
  virtual void evaluate(const VecX& x, ProblemEvaluation& out, bool derivatives) = 0;
  /// Columns that may be non-zero in each constraint row (the Jacobian's structure).
  virtual const std::vector<std::vector<int>>& rowColumns() const = 0;
};

/// Central finite differences of every term against its derivatives.
struct DerivativeCheck {
  struct TermError {
    std::string name;
    double max_abs_error = 0.0;  ///< max |analytic - numeric|
    double scale = 0.0;          ///< max |numeric| of the term (for a relative figure)
    int row = -1, column = -1;   ///< where the largest error is
    bool outside_structure = false;  ///< a numeric non-zero outside rowColumns
  };
  std::vector<TermError> terms;
  double worst_relative = 0.0;  ///< max over terms of error / max(scale, 1e-8)
};
DerivativeCheck checkDerivatives(DifferentiableProblem& problem, const VecX& x, double step = 1e-6);

/// Everything fixed about the transcription that the terms read: the data
/// and settings, the sizes, the spline's sample weights and the variable
/// layout. Built once by the problem; `TrajectoryProblem::transcription()`.
struct TrajectoryTranscription {
  TrajectoryTranscription(TrajectoryProblemData data, TrajectoryProblemSettings settings);

  TrajectoryProblemData data;
  TrajectoryProblemSettings settings;
  int n = 0;          ///< control points
  int nj = 0;         ///< joints
  int grid = 0;       ///< N: grid points s_0..s_N
  int pre_index = 0;  ///< the pre-grasp's grid point
  int first_drift = 0;  ///< first drift variable (free base); also the count of control variables
  int nx = 0;         ///< variables
  double dt = 0.0;    ///< T / N [s]
  std::vector<BSplineWeights> grid_weights;   ///< at s_j, j = 0..N
  std::vector<BSplineWeights> mid_weights;    ///< at (s_j + s_{j+1}) / 2, j = 0..N-1
  std::vector<BSplineWeights> extra_weights;  ///< at settings.extra_clearance_times
  /// Clearance categories with pairs in the full model (base-world left to
  /// the verification: see the constructor).
  std::vector<PairCategory> categories;

  bool freeBase() const { return settings.base_mode == BaseMode::Free; }
  double preGraspTime() const { return settings.duration * pre_index / grid; }
  /// Variable block of control point i (columns block * nj ...), -1 for the
  /// fixed start points: interior points 3..n-4 are blocks 0..n-7, the goal
  /// (points n-3..n-1) block n-6.
  int block(int i) const;
  /// First column of the drift phi_j (j = 1..N; phi_0 = 0 is no variable).
  int driftColumn(int j) const { return first_drift + 3 * (j - 1); }
  /// The grid interval [j, j + 1] holding extra instant e.
  int extraInterval(int e) const;
  MatX controlPoints(const VecX& x) const;
  /// q, q_dot (and q_ddot) of the spline with control points P at a sample.
  void sample(const BSplineWeights& w, const MatX& P, VecX& q, VecX& qd, VecX* qdd) const;
  /// Columns a row of one sample depends on: its four control points'
  /// blocks and the drift at the listed grid points (those >= 1), sorted.
  std::vector<int> sampleColumns(const BSplineWeights& w, const std::vector<int>& drift_points) const;
  /// Adds a sample's sensitivity (rows x nj, w.r.t. its q, q_dot, q_ddot;
  /// any may be null) to the control-point columns of `target` (rows x nx).
  template <typename Target>
  void scatter(const BSplineWeights& w, const MatX* dq, const MatX* dqd, const MatX* dqdd, Target&& target) const {
    for (int k = 0; k < 4; ++k) {
      const int b = block(w.first + k);
      if (b < 0) continue;
      auto columns = target.middleCols(b * nj, nj);
      if (dq) columns += w.value[k] * *dq;
      if (dqd) columns += w.rate[k] * *dqd;
      if (dqdd) columns += w.acceleration[k] * *dqdd;
    }
  }
};

/// What one evaluation computes once, before any term reads it (filled by
/// TrajectoryProblem::evaluate in this order): the control points, the
/// spline at the grid points, the drift there, and for a free base the
/// spline and the base's angular velocity at the midpoints (with its
/// derivatives, shared by the drift defects and the base-rate cost); plus
/// one kinematics / collision / base-motion workspace per thread.
struct TrajectoryCache {
  struct Worker {
    Worker(const Model& model, const CollisionModel& cm) : kinematics(model), collision(cm), base(model) {}
    Data kinematics;
    CollisionData collision;
    BaseMotionData base;
  };
  TrajectoryCache(const Model& model, const CollisionModel& cm, int threads);

  bool derivatives = false;  ///< this evaluation computes derivatives
  MatX P;                    ///< control points (n x nj)
  std::vector<VecX> q, qd, qdd;  ///< at the grid points
  std::vector<Vec3> phi;         ///< drift at the grid points (phi_0 = 0; held: all 0)
  std::vector<VecX> qm, qdm;     ///< at the midpoints (free base)
  std::vector<Vec3> w;           ///< w_j = -G(q) q_dot at the midpoints (free base)
  std::vector<MatX> dw_dq, dw_dqd;  ///< its derivatives (free base, with derivatives)
  /// The scratch space of thread t (parallelFor's worker index): mutable
  /// through a const cache, as the samples are not.
  Worker& worker(int t) const { return *workers_[t]; }
  int threads() const { return static_cast<int>(workers_.size()); }

 private:
  std::vector<std::unique_ptr<Worker>> workers_;
};

/// A cost term: its value at the cache (unweighted; the problem applies
/// weight() and the normalisation) and its gradient df/dx. Crocoddyl's
/// CostModelAbstract, summed by the problem as its CostModelSum does.
class CostTerm {
 public:
  explicit CostTerm(std::string name) : name_(std::move(name)) {}
  virtual ~CostTerm() = default;
  const std::string& name() const { return name_; }
  virtual double weight() const { return 1.0; }
  /// Scaled by normaliseCosts to 1 at the initial guess (the final drift is
  /// not: its drift_scale makes it absolute).
  virtual bool normalised() const { return true; }
  /// The value; with `gradient` (size nx, zero on entry) also df/dx there.
  virtual double value(const TrajectoryCache& cache, Eigen::RowVectorXd* gradient) const = 0;

 private:
  std::string name_;
};

/// A constraint term's rows of one evaluation, numbered from 0: its
/// segment of g and (with derivatives) its rows of the Jacobian. Terms
/// evaluated on several threads write disjoint rows.
class ConstraintRows {
 public:
  ConstraintRows(ProblemEvaluation& out, int first, int rows) : out_(&out), first_(first), rows_(rows) {}
  Eigen::VectorBlock<VecX> g() const { return out_->g.segment(first_, rows_); }
  Eigen::Block<MatX> jacobian() const { return out_->jacobian.middleRows(first_, rows_); }

 private:
  ProblemEvaluation* out_;
  int first_, rows_;
};

/// A constraint term: a block of rows with their bounds and structure, and
/// their values and Jacobian from the cache. Crocoddyl's
/// ConstraintModelAbstract, stacked by the problem as its
/// ConstraintModelManager does. A term evaluates in evaluate() (once, on
/// the caller's thread; it may run its own parallel loop over the cache's
/// workers) and/or in evaluateAt() (per grid point j = 1..N, called for
/// every point from the problem's one parallel loop over the grid, with
/// that thread's workspace).
class ConstraintTerm {
 public:
  explicit ConstraintTerm(std::string name) : name_(std::move(name)) {}
  virtual ~ConstraintTerm() = default;
  const std::string& name() const { return name_; }
  virtual int rows() const = 0;  ///< fixed once constructed
  /// Bounds of the rows (both zero on entry: an equality unless set).
  virtual void bounds(Eigen::Ref<VecX> lower, Eigen::Ref<VecX> upper) const {
    (void)lower;
    (void)upper;
  }
  /// Columns that may be non-zero in each row (rows() entries).
  virtual std::vector<std::vector<int>> rowColumns() const = 0;
  virtual void evaluate(const TrajectoryCache& cache, const ConstraintRows& out) const {
    (void)cache;
    (void)out;
  }
  /// Whether evaluateAt has work (the grid loop skips terms without).
  virtual bool pointwise() const { return false; }
  virtual void evaluateAt(int j, TrajectoryCache::Worker& worker, const TrajectoryCache& cache,
                          const ConstraintRows& out) const {
    (void)j;
    (void)worker;
    (void)cache;
    (void)out;
  }

 private:
  std::string name_;
};

/// The problem as a sum of term objects over one cache.
///
/// Adding a term (say a moving target's): one class deriving from CostTerm
/// or ConstraintTerm, constructed from the transcription (for the sizes,
/// the sample weights and the variable columns), and one line registering
/// it: in the constructor's list for a built-in term,
/// @code
///   addCost(std::make_unique<MovingTargetCost>(t_));
/// @endcode
/// or `problem.addCost(...)` / `problem.addConstraint(...)` from outside.
/// The row layout, the bounds, the structure and terms() follow from the
/// list, and the generic derivative check covers the term like every other
/// (tests/planning/test_trajectory_problem.cpp asserts that the terms it
/// checks are the registered ones, and registers a toy cost and constraint
/// from the test). What several terms need from one evaluation belongs in
/// TrajectoryCache, filled in fillCache().
class TrajectoryProblem : public DifferentiableProblem {
 public:
  TrajectoryProblem(TrajectoryProblemData data, TrajectoryProblemSettings settings);
  ~TrajectoryProblem() override;

  int variableCount() const override { return t_.nx; }
  /// The leading variables: the control points (the rest, free base, are
  /// the drift at the grid points).
  int controlVariableCount() const { return t_.first_drift; }
  int constraintCount() const override { return ng_; }
  const std::vector<Term>& terms() const override { return terms_; }
  void evaluate(const VecX& x, ProblemEvaluation& out, bool derivatives) override;
  const std::vector<std::vector<int>>& rowColumns() const override { return row_columns_; }

  /// Registers a term after those there are (a constraint's rows after the
  /// existing rows) and lays the problem out again: the constraint bounds
  /// and the cost normalisation start afresh, so register terms before
  /// normaliseCosts and relaxClearanceBounds.
  void addCost(std::unique_ptr<CostTerm> term);
  void addConstraint(std::unique_ptr<ConstraintTerm> term);
  /// The registered terms, in the order of terms() (costs, then constraints).
  const std::vector<std::unique_ptr<CostTerm>>& costTerms() const { return costs_; }
  const std::vector<std::unique_ptr<ConstraintTerm>>& constraintTerms() const { return constraints_; }
  const TrajectoryTranscription& transcription() const { return t_; }

  const VecX& variableLower() const { return x_lower_; }
  const VecX& variableUpper() const { return x_upper_; }
  const VecX& constraintLower() const { return g_lower_; }
  const VecX& constraintUpper() const { return g_upper_; }

  /// Least-squares fit of the spline to a reference path over [0, T] whose
  /// pre-grasp falls at preGraspTime(); q_goal = reference(T); the drift
  /// variables integrated from it (zero defects).
  VecX initialGuess(const JointPath& reference);
  /// x with its drift variables re-integrated from its control points.
  VecX withConsistentDrift(const VecX& x);
  /// Sets the normalisation of the cost terms from their values at x.
  void normaliseCosts(const VecX& x);
  /// Lowers each grid clearance row's bound (the margin) to its value at x
  /// where x is closer, but never below `floor`: a start, pre-grasp or grasp
  /// posture just inside the margin's allowance stays feasible, and nothing
  /// may come closer than `floor`. From the pre-grasp on, where the goal and
  /// the approach pin the posture, also to the value at `reference`'s joints
  /// (the pre-grasp and the approach themselves; x, a spline fitted through
  /// the corner at the pre-grasp, can be centimetres off them and clearer
  /// than they are). The rows at the extra instants are relaxed the same way
  /// to their value at x: next to a posture pinned close (the start beside
  /// the base, an arm folded on itself) the margin cannot be met between
  /// grid points either, and `floor` still holds there.
  void relaxClearanceBounds(const VecX& x, double floor, const JointPath* reference = nullptr);

  MatX controlPoints(const VecX& x) const { return t_.controlPoints(x); }
  CubicBSplinePath path(const VecX& x) const;
  double preGraspTime() const { return t_.preGraspTime(); }
  double duration() const { return t_.settings.duration; }
  const TrajectoryProblemSettings& settings() const { return t_.settings; }
  const TrajectoryProblemData& data() const { return t_.data; }

  /// Base attitude (R_IB) at the grid points for x (free: integrated drift;
  /// held: R_0), and the grid times.
  std::vector<Mat3> baseAttitudes(const VecX& x);
  std::vector<double> gridTimes() const;

 private:
  void layOut();
  void fillCache(const VecX& x, bool derivatives);
  int firstRow(const ConstraintTerm* term) const;  ///< of one of constraints_

  TrajectoryTranscription t_;
  std::unique_ptr<TrajectoryCache> cache_;
  std::vector<std::unique_ptr<CostTerm>> costs_;
  std::vector<std::unique_ptr<ConstraintTerm>> constraints_;
  std::vector<int> first_row_;  ///< per constraint term
  std::vector<int> pointwise_;  ///< the constraint terms with work per grid point
  const ConstraintTerm* grid_clearance_ = nullptr;   ///< the rows relaxClearanceBounds relaxes,
  const ConstraintTerm* extra_clearance_ = nullptr;  ///< and these, when there are extra instants
  int ng_ = 0;
  std::vector<Term> terms_;
  std::vector<std::vector<int>> row_columns_;
  VecX x_lower_, x_upper_, g_lower_, g_upper_;
  VecX cost_scale_;
  std::vector<Eigen::RowVectorXd> cost_gradients_;  ///< per cost term, reused across evaluations
};

}  // namespace srw
