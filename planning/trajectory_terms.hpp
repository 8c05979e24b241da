#pragma once
/// @file
/// The built-in terms of the trajectory problem (trajectory_problem.hpp has
/// the transcription, the interface and what each term means). The
/// problem's constructor registers them; its order is the order of the cost
/// terms and of the constraint rows. Each holds a reference to the
/// problem's transcription, which outlives it.
#include <algorithm>
#include <memory>

#include "planning/trajectory_problem.hpp"

namespace srw {

/// Derivative of a 3-vector function f() of the joints (base-motion sums
/// at q, `base` computed there) by central differences of step `step`, one
/// arm re-evaluated at a time; `base` is left computed at q.
template <typename Function>
MatX jointDerivative(const Model& model, BaseMotionData& base, const VecX& q, double step, const Function& f);

// ---- costs

/// Integral of |q_ddot|^2: the exact quadratic form of the control points.
class SmoothnessCost : public CostTerm {
 public:
  explicit SmoothnessCost(const TrajectoryTranscription& t);
  double weight() const override { return t_.settings.weight_smoothness; }
  double value(const TrajectoryCache& cache, Eigen::RowVectorXd* gradient) const override;

 private:
  const TrajectoryTranscription& t_;
  MatX Q_;  ///< n x n: integral of B_a'' B_b''
};

/// Free base: |phi_N|^2 / drift_scale^2 (absolute, not normalised).
class FinalDriftCost : public CostTerm {
 public:
  explicit FinalDriftCost(const TrajectoryTranscription& t) : CostTerm("final_drift"), t_(t) {}
  double weight() const override { return t_.settings.weight_drift; }
  bool normalised() const override { return false; }
  double value(const TrajectoryCache& cache, Eigen::RowVectorXd* gradient) const override;

 private:
  const TrajectoryTranscription& t_;
};

/// Free base: integral of |w|^2 (midpoint rule, the cache's w).
class BaseRateCost : public CostTerm {
 public:
  explicit BaseRateCost(const TrajectoryTranscription& t) : CostTerm("base_rate"), t_(t) {}
  double weight() const override { return t_.settings.weight_base_rate; }
  double value(const TrajectoryCache& cache, Eigen::RowVectorXd* gradient) const override;

 private:
  const TrajectoryTranscription& t_;
};

/// Held base: integral of |T_B|^2, T_B = dL/dt by differences of L = A(q)
/// q_dot between grid points (its own loops over the grid: nothing else
/// needs L).
class BaseTorqueCost : public CostTerm {
 public:
  explicit BaseTorqueCost(const TrajectoryTranscription& t) : CostTerm("base_torque"), t_(t) {}
  double weight() const override { return t_.settings.weight_base_torque; }
  double value(const TrajectoryCache& cache, Eigen::RowVectorXd* gradient) const override;

 private:
  const TrajectoryTranscription& t_;
};

// ---- constraints

/// Free base: phi_{j+1} - Log(Exp(phi_j) Exp(w_j dt)) = 0, 3 rows per
/// interval; the interval ending at grid point j is evaluated with j.
class DriftDefects : public ConstraintTerm {
 public:
  explicit DriftDefects(const TrajectoryTranscription& t) : ConstraintTerm("drift_defects"), t_(t) {}
  int rows() const override { return 3 * t_.grid; }
  std::vector<std::vector<int>> rowColumns() const override;
  bool pointwise() const override { return true; }
  void evaluateAt(int j, TrajectoryCache::Worker& worker, const TrajectoryCache& cache,
                  const ConstraintRows& out) const override;

 private:
  const TrajectoryTranscription& t_;
};

/// Clearance >= margin per grid point j = 1..N and category (rows j-major);
/// after the pre-grasp with the grasp model.
class GridClearance : public ConstraintTerm {
 public:
  explicit GridClearance(const TrajectoryTranscription& t) : ConstraintTerm("clearance"), t_(t) {}
  int rows() const override { return t_.grid * static_cast<int>(t_.categories.size()); }
  void bounds(Eigen::Ref<VecX> lower, Eigen::Ref<VecX> upper) const override;
  std::vector<std::vector<int>> rowColumns() const override;
  bool pointwise() const override { return true; }
  void evaluateAt(int j, TrajectoryCache::Worker& worker, const TrajectoryCache& cache,
                  const ConstraintRows& out) const override;

 private:
  const TrajectoryTranscription& t_;
};

/// Clearance >= margin at the extra instants (refinement), the free base's
/// drift interpolated between the neighbouring grid points. A class of its
/// own, not more rows of GridClearance: its instants are not grid points
/// (samples and drift of their own).
class ExtraClearance : public ConstraintTerm {
 public:
  explicit ExtraClearance(const TrajectoryTranscription& t) : ConstraintTerm("clearance_refined"), t_(t) {}
  int rows() const override {
    return static_cast<int>(t_.settings.extra_clearance_times.size() * t_.categories.size());
  }
  void bounds(Eigen::Ref<VecX> lower, Eigen::Ref<VecX> upper) const override;
  std::vector<std::vector<int>> rowColumns() const override;
  void evaluate(const TrajectoryCache& cache, const ConstraintRows& out) const override;

 private:
  const TrajectoryTranscription& t_;
};

/// Every tool at a frame at one grid point (position error and rotation
/// vector, 6 rows per goal, equalities): the grasp at s_N, the pre-grasp at
/// the pre-grasp time.
class ToolPoseConstraint : public ConstraintTerm {
 public:
  enum class Frame { Grasp, PreGrasp };
  ToolPoseConstraint(const TrajectoryTranscription& t, Frame frame)
      : ConstraintTerm(frame == Frame::Grasp ? "grasp" : "pregrasp"), t_(t), frame_(frame) {}
  int rows() const override { return 6 * static_cast<int>(t_.data.goals.size()); }
  std::vector<std::vector<int>> rowColumns() const override;
  bool pointwise() const override { return true; }
  void evaluateAt(int j, TrajectoryCache::Worker& worker, const TrajectoryCache& cache,
                  const ConstraintRows& out) const override;

 private:
  int gridPoint() const { return frame_ == Frame::Grasp ? t_.grid : t_.pre_index; }
  const TrajectoryTranscription& t_;
  Frame frame_;
};

/// Between the pre-grasp and the grasp (grid points strictly between): each
/// tool within tolerances of its approach line (two lateral components) and
/// of the grasp orientation (rotation vector), 5 rows per goal.
class ApproachConstraint : public ConstraintTerm {
 public:
  explicit ApproachConstraint(const TrajectoryTranscription& t) : ConstraintTerm("approach"), t_(t) {}
  int rows() const override {
    return 5 * static_cast<int>(t_.data.goals.size()) * std::max(0, t_.grid - t_.pre_index - 1);
  }
  void bounds(Eigen::Ref<VecX> lower, Eigen::Ref<VecX> upper) const override;
  std::vector<std::vector<int>> rowColumns() const override;
  bool pointwise() const override { return true; }
  void evaluateAt(int j, TrajectoryCache::Worker& worker, const TrajectoryCache& cache,
                  const ConstraintRows& out) const override;

 private:
  const TrajectoryTranscription& t_;
};

/// The derivative's control points 3 (P_{i+1} - P_i) / (k_{i+4} - k_{i+1})
/// within the rate limits (linear).
class RateLimits : public ConstraintTerm {
 public:
  explicit RateLimits(const TrajectoryTranscription& t) : ConstraintTerm("rate_limits"), t_(t) {}
  int rows() const override { return (t_.n - 5) * t_.nj; }
  void bounds(Eigen::Ref<VecX> lower, Eigen::Ref<VecX> upper) const override;
  std::vector<std::vector<int>> rowColumns() const override;
  void evaluate(const TrajectoryCache& cache, const ConstraintRows& out) const override;

 private:
  double coefficient(int i) const;
  const TrajectoryTranscription& t_;
};

// ------------------------------------------------------------------ template definitions

template <typename Function>
MatX jointDerivative(const Model& model, BaseMotionData& base, const VecX& q, double step, const Function& f) {
  MatX J(3, model.nj);
  VecX q_step = q;
  for (std::size_t a = 0; a < model.arms.size(); ++a) {
    const Arm& arm = model.arms[a];
    for (std::size_t i = 0; i < arm.bodies.size(); ++i) {
      const int k = arm.first_joint + static_cast<int>(i);
      q_step[k] = q[k] + step;
      updateArm(model, base, static_cast<int>(a), q_step);
      combine(model, base);
      const Vec3 plus = f();
      q_step[k] = q[k] - step;
      updateArm(model, base, static_cast<int>(a), q_step);
      combine(model, base);
      const Vec3 minus = f();
      q_step[k] = q[k];
      J.col(k) = (plus - minus) / (2.0 * step);
    }
    updateArm(model, base, static_cast<int>(a), q);
  }
  combine(model, base);
  return J;
}

}  // namespace srw
