#pragma once
/// @file
/// Time integration of y' = f(t, y) on plain Eigen vectors: a fixed-step
/// classical Runge-Kutta (RK4) and an adaptive embedded Dormand-Prince 5(4).
/// A projection hook runs after every accepted step; for the robot it puts
/// the base quaternion back on the unit sphere (the exact solution stays
/// there, so projecting keeps the methods' order).
#include <functional>

#include "core/model.hpp"

namespace srw {

using OdeRightHandSide = std::function<void(double t, const VecX& y, VecX& y_dot)>;
using StateProjection = std::function<void(VecX& y)>;

/// One classical RK4 step of size h from (t, y); y is advanced in place.
/// The object holds the stage workspace, so reuse one per trajectory.
class RungeKutta4 {
 public:
  void step(const OdeRightHandSide& f, double t, VecX& y, double h,
            const StateProjection& project = nullptr);

 private:
  VecX k1_, k2_, k3_, k4_, stage_;
};

struct AdaptiveOptions {
  double relative_tolerance = 1e-9;
  double absolute_tolerance = 1e-12;
  double initial_step = 1e-3;  ///< [s]
  double min_step = 1e-12;     ///< [s]; below it the run stops with StepTooSmall
  double max_step = 0.1;       ///< [s]
  long max_steps = 10'000'000;
};

struct AdaptiveResult {
  enum class Status { Success, StepTooSmall, TooManySteps };
  Status status = Status::Success;
  long accepted_steps = 0;
  long rejected_steps = 0;
  long evaluations = 0;
  double last_step = 0.0;  ///< last accepted step size, a good start for a continuation
};

/// Dormand-Prince 5(4) with error control on every component
/// (|err_i| <= atol + rtol max(|y_i|, |y_new_i|) in the RMS norm) and FSAL.
class DormandPrince {
 public:
  explicit DormandPrince(AdaptiveOptions options = {}) : options_(options) {}

  /// Integrates from t0 to t1 (t1 > t0), advancing y in place. `observer`
  /// (optional) sees every accepted step (t, y).
  AdaptiveResult integrate(const OdeRightHandSide& f, double t0, double t1, VecX& y,
                           const StateProjection& project = nullptr,
                           const std::function<void(double, const VecX&)>& observer = nullptr);

  const AdaptiveOptions& options() const { return options_; }

 private:
  AdaptiveOptions options_;
  VecX k_[7], stage_, y_new_, error_;
};

}  // namespace srw
