#include "planning/joint_path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace srw {

VecX JointPath::position(double t) const {
  VecX q, qd, qdd;
  evaluate(t, q, qd, qdd);
  return q;
}

// ---------------------------------------------------------------- B-spline

CubicBSplinePath::CubicBSplinePath(double duration, MatX control_points)
    : duration_(duration), control_points_(std::move(control_points)) {
  if (!(duration_ > 0.0)) throw std::invalid_argument("CubicBSplinePath: duration must be positive");
  if (control_points_.rows() < 4) throw std::invalid_argument("CubicBSplinePath: needs at least 4 control points");
}

BSplineWeights CubicBSplinePath::weightsOf(double duration, int n, double t) {
  const double h = duration / (n - 3);
  auto knot = [&](int i) { return i <= 3 ? 0.0 : (i >= n ? duration : (i - 3) * h); };
  t = std::clamp(t, 0.0, duration);
  const int span = std::min(3 + static_cast<int>(std::floor(t / h)), n - 1);
  // basis[d][j - (span - 3)]: degree-d functions N_{j,d} non-zero at t.
  double basis[4][4] = {};
  auto N = [&](int d, int j) { return (j < span - d || j > span) ? 0.0 : basis[d][j - (span - 3)]; };
  auto ratio = [](double num, double den) { return den > 0.0 ? num / den : 0.0; };
  basis[0][3] = 1.0;
  for (int d = 1; d <= 3; ++d)
    for (int j = span - d; j <= span; ++j)
      basis[d][j - (span - 3)] = ratio(t - knot(j), knot(j + d) - knot(j)) * N(d - 1, j) +
                                 ratio(knot(j + d + 1) - t, knot(j + d + 1) - knot(j + 1)) * N(d - 1, j + 1);
  // Derivatives: N'_{j,d} = d N_{j,d-1} / (k_{j+d} - k_j) - d N_{j+1,d-1} / (k_{j+d+1} - k_{j+1}).
  auto dN2 = [&](int j) {  // first derivative of N_{j,2}
    return ratio(2.0 * N(1, j), knot(j + 2) - knot(j)) - ratio(2.0 * N(1, j + 1), knot(j + 3) - knot(j + 1));
  };
  BSplineWeights w;
  w.first = span - 3;
  for (int k = 0; k < 4; ++k) {
    const int j = span - 3 + k;
    w.value[k] = basis[3][k];
    w.rate[k] = ratio(3.0 * N(2, j), knot(j + 3) - knot(j)) - ratio(3.0 * N(2, j + 1), knot(j + 4) - knot(j + 1));
    w.acceleration[k] = ratio(3.0 * dN2(j), knot(j + 3) - knot(j)) - ratio(3.0 * dN2(j + 1), knot(j + 4) - knot(j + 1));
  }
  return w;
}

void CubicBSplinePath::evaluate(double t, VecX& position, VecX& rate, VecX& acceleration) const {
  const int nj = static_cast<int>(control_points_.cols());
  position.setZero(nj);
  rate.setZero(nj);
  acceleration.setZero(nj);
  const bool inside = t >= 0.0 && t <= duration_;
  const BSplineWeights w = weights(t);
  for (int k = 0; k < 4; ++k) {
    const auto P = control_points_.row(w.first + k).transpose();
    position += w.value[k] * P;
    if (inside) {
      rate += w.rate[k] * P;
      acceleration += w.acceleration[k] * P;
    }
  }
}

std::vector<double> CubicBSplinePath::knotTimes() const {
  const int intervals = controlPointCount() - 3;
  std::vector<double> times;
  for (int i = 0; i <= intervals; ++i) times.push_back(i == intervals ? duration_ : i * spacing());
  return times;
}

std::unique_ptr<JointPath> CubicBSplinePath::timeScaled(double factor) const {
  return std::make_unique<CubicBSplinePath>(duration_ * factor, control_points_);
}

// ---------------------------------------------------------------- waypoints

WaypointPath::WaypointPath(std::vector<VecX> waypoints, std::vector<double> segment_durations)
    : waypoints_(std::move(waypoints)), durations_(std::move(segment_durations)) {
  if (waypoints_.size() < 2) throw std::invalid_argument("WaypointPath: needs at least two waypoints");
  if (durations_.size() + 1 != waypoints_.size())
    throw std::invalid_argument("WaypointPath: one duration per segment expected");
  double t = 0.0;
  for (double d : durations_) {
    if (!(d > 0.0)) throw std::invalid_argument("WaypointPath: segment durations must be positive");
    start_times_.push_back(t);
    t += d;
  }
}

WaypointPath WaypointPath::withLimits(std::vector<VecX> waypoints, const VecX& rate_limit,
                                      const VecX& acceleration_limit, double minimum_segment) {
  std::vector<double> durations;
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const VecX delta = (waypoints[i + 1] - waypoints[i]).cwiseAbs();
    double T = minimum_segment;
    for (int j = 0; j < delta.size(); ++j) {
      T = std::max(T, 15.0 / 8.0 * delta[j] / rate_limit[j]);
      T = std::max(T, std::sqrt(10.0 / std::sqrt(3.0) * delta[j] / acceleration_limit[j]));
    }
    durations.push_back(T);
  }
  return WaypointPath(std::move(waypoints), std::move(durations));
}

double WaypointPath::duration() const { return start_times_.back() + durations_.back(); }

void WaypointPath::evaluate(double t, VecX& position, VecX& rate, VecX& acceleration) const {
  const int nj = static_cast<int>(waypoints_.front().size());
  rate.setZero(nj);
  acceleration.setZero(nj);
  if (t <= 0.0) {
    position = waypoints_.front();
    return;
  }
  if (t >= duration()) {
    position = waypoints_.back();
    return;
  }
  const std::size_t segment =
      std::upper_bound(start_times_.begin(), start_times_.end(), t) - start_times_.begin() - 1;
  const double T = durations_[segment];
  const double tau = std::clamp((t - start_times_[segment]) / T, 0.0, 1.0);
  const double tau2 = tau * tau, tau3 = tau2 * tau;
  const double s = tau3 * (10.0 - 15.0 * tau + 6.0 * tau2);
  const double s1 = 30.0 * tau2 * (1.0 - 2.0 * tau + tau2);
  const double s2 = 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * tau2);
  const VecX delta = waypoints_[segment + 1] - waypoints_[segment];
  position = waypoints_[segment] + s * delta;
  rate = (s1 / T) * delta;
  acceleration = (s2 / (T * T)) * delta;
}

std::vector<double> WaypointPath::knotTimes() const {
  std::vector<double> times = start_times_;
  times.push_back(duration());
  return times;
}

std::unique_ptr<JointPath> WaypointPath::timeScaled(double factor) const {
  std::vector<double> durations = durations_;
  for (double& d : durations) d *= factor;
  return std::make_unique<WaypointPath>(waypoints_, durations);
}

}  // namespace srw
