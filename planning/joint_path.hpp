#pragma once
/// @file
/// Time-parameterised joint trajectories of the planner (joint angles of the
/// whole robot, size nj, arm-major): a clamped uniform cubic B-spline (the
/// optimiser's trajectory) and a rest-to-rest polyline (the sampling
/// planner's path, each segment a minimum-jerk quintic in time).
///
/// Both are piecewise polynomials of degree <= 5 between their knot times;
/// sampled at the knot times (and at any points between), the control
/// format's quintic Hermite interpolation (core/joint_trajectory.hpp)
/// reproduces them exactly.
#include <memory>
#include <vector>

#include "core/model.hpp"

namespace srw {

/// A joint trajectory on [0, duration()]. Outside that interval the end
/// positions hold at rest.
class JointPath {
 public:
  virtual ~JointPath() = default;
  virtual double duration() const = 0;
  /// Positions, rates and accelerations at time t [rad, rad/s, rad/s^2].
  virtual void evaluate(double t, VecX& position, VecX& rate, VecX& acceleration) const = 0;
  /// Times at which the polynomial pieces join, from 0 to duration().
  virtual std::vector<double> knotTimes() const = 0;
  /// The same path slowed down by `factor` >= 1 (or sped up, < 1): time
  /// scaling t -> factor t; rates scale by 1/factor, accelerations by
  /// 1/factor^2.
  virtual std::unique_ptr<JointPath> timeScaled(double factor) const = 0;

  VecX position(double t) const;
};

/// Weights of the four control points that are non-zero at time t of a
/// clamped uniform cubic B-spline: q(t) = sum_k value[k] P[first + k], and
/// the same for the first and second time derivatives.
struct BSplineWeights {
  int first = 0;
  double value[4] = {0, 0, 0, 0};
  double rate[4] = {0, 0, 0, 0};
  double acceleration[4] = {0, 0, 0, 0};
};

/// A clamped uniform cubic B-spline: n >= 4 control points P_0..P_{n-1}
/// (rows of `control_points`, each of size nj) on knots 0,0,0,0, h, 2h, ...,
/// T,T,T,T with h = T / (n - 3). q(0) = P_0, q(T) = P_{n-1}; the rate at 0
/// is 3 (P_1 - P_0) / h; P_0 = P_1 = P_2 starts at rest with zero
/// acceleration (and likewise at the end). C2 in time; inside the convex
/// hull of its control points (so bounds on the control points bound the
/// positions, and bounds on the derivative's control points
/// 3 (P_{i+1} - P_i) / (k_{i+4} - k_{i+1}), knots k, bound the rates).
class CubicBSplinePath : public JointPath {
 public:
  CubicBSplinePath(double duration, MatX control_points);

  double duration() const override { return duration_; }
  void evaluate(double t, VecX& position, VecX& rate, VecX& acceleration) const override;
  std::vector<double> knotTimes() const override;
  std::unique_ptr<JointPath> timeScaled(double factor) const override;

  const MatX& controlPoints() const { return control_points_; }
  int controlPointCount() const { return static_cast<int>(control_points_.rows()); }
  /// Knot spacing h [s].
  double spacing() const { return duration_ / (control_points_.rows() - 3); }
  BSplineWeights weights(double t) const { return weightsOf(duration_, controlPointCount(), t); }

  /// The basis weights for n control points over [0, duration] at time t.
  static BSplineWeights weightsOf(double duration, int control_points, double t);

 private:
  double duration_;
  MatX control_points_;
};

/// Waypoints joined by straight joint-space segments, each traversed
/// rest-to-rest with the minimum-jerk profile s(tau) = 10 tau^3 - 15 tau^4 +
/// 6 tau^5 over its own duration: exactly on the polyline (which is what a
/// sampling planner's motion checks validated), C2, stopping at every
/// waypoint.
class WaypointPath : public JointPath {
 public:
  /// waypoints: at least two, each of size nj; durations: one per segment, > 0.
  WaypointPath(std::vector<VecX> waypoints, std::vector<double> segment_durations);

  /// Segment durations from joint rate and acceleration bounds: the
  /// minimum-jerk profile peaks at 15/8 |dq|/T in rate and 10/sqrt(3) |dq|/T^2
  /// in acceleration; each segment gets the shortest duration within both
  /// (at least `minimum_segment` seconds).
  static WaypointPath withLimits(std::vector<VecX> waypoints, const VecX& rate_limit, const VecX& acceleration_limit,
                                 double minimum_segment = 0.1);

  double duration() const override;
  void evaluate(double t, VecX& position, VecX& rate, VecX& acceleration) const override;
  std::vector<double> knotTimes() const override;
  std::unique_ptr<JointPath> timeScaled(double factor) const override;

  const std::vector<VecX>& waypoints() const { return waypoints_; }
  const std::vector<double>& segmentDurations() const { return durations_; }

 private:
  std::vector<VecX> waypoints_;
  std::vector<double> durations_;
  std::vector<double> start_times_;
};

}  // namespace srw
