#include "core/integrators.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace srw {

void RungeKutta4::step(const OdeRightHandSide& f, double t, VecX& y, double h,
                       const StateProjection& project) {
  f(t, y, k1_);
  stage_ = y + (0.5 * h) * k1_;
  f(t + 0.5 * h, stage_, k2_);
  stage_ = y + (0.5 * h) * k2_;
  f(t + 0.5 * h, stage_, k3_);
  stage_ = y + h * k3_;
  f(t + h, stage_, k4_);
  y += (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
  if (project) project(y);
}

namespace {
// Dormand & Prince (1980), the RK5(4)7M pair.
constexpr double c[7] = {0.0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1.0, 1.0};
constexpr double a[7][6] = {
    {},
    {1.0 / 5},
    {3.0 / 40, 9.0 / 40},
    {44.0 / 45, -56.0 / 15, 32.0 / 9},
    {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
    {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
    {35.0 / 384, 0.0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
// Fifth-order weights minus the embedded fourth-order ones.
constexpr double e[7] = {71.0 / 57600,      0.0,         -71.0 / 16695, 71.0 / 1920,
                         -17253.0 / 339200, 22.0 / 525, -1.0 / 40};
}  // namespace

AdaptiveResult DormandPrince::integrate(const OdeRightHandSide& f, double t0, double t1, VecX& y,
                                        const StateProjection& project,
                                        const std::function<void(double, const VecX&)>& observer) {
  if (!(t1 > t0)) throw std::invalid_argument("DormandPrince::integrate: t1 must exceed t0");
  AdaptiveResult result;
  double t = t0;
  double h = std::min({options_.initial_step, options_.max_step, t1 - t0});
  f(t, y, k_[0]);
  ++result.evaluations;
  while (t < t1) {
    if (result.accepted_steps + result.rejected_steps >= options_.max_steps) {
      result.status = AdaptiveResult::Status::TooManySteps;
      return result;
    }
    // Do not leave a sliver of a step before t1.
    const bool last = t + h >= t1 - 1e-14 * std::max(1.0, std::abs(t1));
    if (last) h = t1 - t;
    for (int s = 1; s < 7; ++s) {
      stage_ = y;
      for (int j = 0; j < s; ++j)
        if (a[s][j] != 0.0) stage_ += (h * a[s][j]) * k_[j];
      f(t + c[s] * h, stage_, k_[s]);
      ++result.evaluations;
    }
    y_new_ = stage_;  // the seventh stage point is the fifth-order solution
    error_.setZero(y.size());
    for (int s = 0; s < 7; ++s)
      if (e[s] != 0.0) error_ += (h * e[s]) * k_[s];
    double sum = 0.0;
    for (Eigen::Index i = 0; i < y.size(); ++i) {
      const double scale = options_.absolute_tolerance +
                           options_.relative_tolerance * std::max(std::abs(y[i]), std::abs(y_new_[i]));
      sum += (error_[i] / scale) * (error_[i] / scale);
    }
    const double err = std::sqrt(sum / static_cast<double>(y.size()));
    const double factor = err == 0.0 ? 5.0 : std::clamp(0.9 * std::pow(err, -0.2), 0.2, 5.0);
    if (err <= 1.0) {
      t = last ? t1 : t + h;
      y = y_new_;
      if (project) project(y);
      k_[0] = k_[6];  // first same as last
      ++result.accepted_steps;
      result.last_step = h;
      if (observer) observer(t, y);
      h = std::min(h * factor, options_.max_step);
    } else {
      ++result.rejected_steps;
      h *= std::max(factor, 0.2);
      if (h < options_.min_step) {
        result.status = AdaptiveResult::Status::StepTooSmall;
        return result;
      }
    }
  }
  return result;
}

}  // namespace srw
