#include "control/command_shaping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "control/control_coordinates.hpp"

namespace srw {

ShapedCommand ShapedCommand::build(const Model& model, Data& data, ControlModelKind kind, const VecX& theta_start,
                                   const VecX& theta_target, const ActuatorLimits& limits,
                                   const CommandShaping& shaping) {
  const int n = 3 + model.nj;
  if (theta_start.size() != n || theta_target.size() != n || limits.torque.size() != n)
    throw std::invalid_argument("command shaping: expected " + std::to_string(n) + " control coordinates and limits");
  if (!(shaping.torque_fraction > 0.0 && shaping.torque_fraction <= 1.0))
    throw std::invalid_argument("command shaping: the torque fraction must be in (0, 1]");
  if (shaping.intervals < 2 || shaping.intervals > kMaxShapingIntervals)
    throw std::invalid_argument("command shaping: intervals must be in [2, " +
                                std::to_string(kMaxShapingIntervals) + "]");

  ShapedCommand command;
  command.start_ = theta_start;
  command.delta_ = theta_target - theta_start;
  for (int i = 0; i < 3; ++i) command.delta_[i] = wrappedAngleDifference(theta_target[i], theta_start[i]);
  const int N = shaping.intervals;
  command.interval_length_ = 1.0 / N;
  if (command.delta_.cwiseAbs().maxCoeff() == 0.0) {
    command.knot_time_.assign(N + 1, 0.0);
    command.knot_speed_.assign(N + 1, 0.0);
    command.interval_acceleration_.assign(N, 0.0);
    return command;
  }

  // g(sigma) = A Mc Delta at the 2N + 1 points sigma = j / (2N).
  const int points = 2 * N + 1;
  MatX g(n, points);
  VecX theta(n), q(model.nq), u(model.nv), Tc(n);
  MatX Mc;
  for (int j = 0; j < points; ++j) {
    theta = command.start_ + command.delta_ * (static_cast<double>(j) / (2.0 * N));
    plantStateFromControlState(model, theta, VecX::Zero(n), Vec3::Zero(), Vec3::Zero(), q, u);
    controlMassMatrix(model, data, q, kind, Mc);
    Tc.noalias() = Mc * command.delta_;
    actuatorTorquesFromControlTorque(theta.head<3>(), Tc, g.col(j));
  }
  const double g_scale = g.cwiseAbs().maxCoeff();
  bool bounded = false;
  for (int i = 0; i < n; ++i) {
    const bool acts = g.row(i).cwiseAbs().maxCoeff() > 1e-12 * g_scale;
    if (!acts) continue;
    if (limits.torque[i] == 0.0) {
      const std::string name =
          i < 3 ? std::string("base torque ") + "xyz"[i] : model.bodies[model.joint_body[i - 3]].name + " torque";
      throw std::invalid_argument("command shaping: the straight-line command needs the " + name +
                                  ", which has no actuator (limit 0)");
    }
    bounded = bounded || std::isfinite(limits.torque[i]);
  }
  if (!bounded)
    throw std::invalid_argument(
        "command shaping: needs a finite torque limit on at least one actuator the command uses");

  // a_k: the acceleration bound of interval k (its ends and midpoint).
  const double f = shaping.torque_fraction;
  auto bound_at = [&](int j) {
    double a = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      const double magnitude = std::abs(g(i, j));
      if (std::isfinite(limits.torque[i]) && magnitude > 1e-12 * g_scale)
        a = std::min(a, f * limits.torque[i] / magnitude);
    }
    return a;
  };
  std::vector<double> a(N);
  for (int k = 0; k < N; ++k) a[k] = std::min({bound_at(2 * k), bound_at(2 * k + 1), bound_at(2 * k + 2)});

  // Forward from rest, backward to rest, in v = sigma_dot^2; the command's
  // speed is their minimum (one switch: no velocity-dependent bound).
  const double h = command.interval_length_;
  std::vector<double> forward(N + 1, 0.0), backward(N + 1, 0.0);
  for (int k = 0; k < N; ++k) forward[k + 1] = forward[k] + 2.0 * a[k] * h;
  for (int k = N - 1; k >= 0; --k) backward[k] = backward[k + 1] + 2.0 * a[k] * h;
  command.knot_speed_.resize(N + 1);
  for (int k = 0; k <= N; ++k) command.knot_speed_[k] = std::sqrt(std::min(forward[k], backward[k]));
  command.knot_time_.assign(N + 1, 0.0);
  command.interval_acceleration_.resize(N);
  for (int k = 0; k < N; ++k) {
    const double v0 = command.knot_speed_[k], v1 = command.knot_speed_[k + 1];
    command.interval_acceleration_[k] = (v1 * v1 - v0 * v0) / (2.0 * h);
    command.knot_time_[k + 1] = command.knot_time_[k] + 2.0 * h / (v0 + v1);
  }

  for (int k = 0; k < N; ++k)
    for (int j = 2 * k; j <= 2 * k + 2; ++j)
      for (int i = 0; i < n; ++i)
        if (std::isfinite(limits.torque[i]) && limits.torque[i] > 0.0)
          command.peak_fraction_ = std::max(
              command.peak_fraction_, std::abs(g(i, j) * command.interval_acceleration_[k]) / limits.torque[i]);
  return command;
}

void ShapedCommand::pathParameter(double t, double& sigma, double& sigma_dot, double& sigma_dd) const {
  if (!(t > 0.0)) {
    sigma = sigma_dot = sigma_dd = 0.0;
    return;
  }
  if (t >= duration()) {
    sigma = 1.0;
    sigma_dot = sigma_dd = 0.0;
    return;
  }
  const auto next = std::upper_bound(knot_time_.begin(), knot_time_.end(), t);
  const std::size_t k = static_cast<std::size_t>(next - knot_time_.begin()) - 1;
  const double tau = t - knot_time_[k];
  const double c = interval_acceleration_[k];
  sigma = std::min(1.0, static_cast<double>(k) * interval_length_ + knot_speed_[k] * tau + 0.5 * c * tau * tau);
  sigma_dot = knot_speed_[k] + c * tau;
  sigma_dd = c;
}

void ShapedCommand::evaluate(double t, TrackingReference& out) const {
  double sigma = 0.0, sigma_dot = 0.0, sigma_dd = 0.0;
  pathParameter(t, sigma, sigma_dot, sigma_dd);
  out.position = start_ + delta_ * sigma;
  out.rate = delta_ * sigma_dot;
  out.acceleration = delta_ * sigma_dd;
}

}  // namespace srw
