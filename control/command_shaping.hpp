#pragma once
/// @file
/// Command shaping: the controller turns a set-point into a rest-to-rest
/// command that the torque limits can follow, and the tracking law
/// (tracking_law.hpp) tracks that command instead of the step.
///
/// Why. A step set-point asks the law for torques far beyond the limits
/// (the paper's manoeuvre commands 492 N m on the base); per-actuator
/// saturation then distorts the coupled motion, and the law's linear
/// approach gives every coordinate an exponential tail. A command that
/// already respects the limits lets the feed-forward Mc Theta_d_dd do the
/// manoeuvre and leaves the feedback a small tracking error.
///
/// The command is the minimum-time motion along the straight line in the
/// control coordinates,
///   Theta_d(t) = Theta_0 + Delta sigma(t),   Delta = Theta_target - Theta_0,
/// sigma from 0 to 1 at rest at both ends, such that the law's feed-forward
/// on the control model keeps every actuator within a fraction f of its
/// limit: with A(Theta) = blockdiag(E^-T, 1) (control torque -> actuator
/// torques, tracking_law.hpp) and g(sigma) = A Mc(Theta(sigma)) Delta,
///   |g_i(sigma) sigma_dd| <= f T_max,i   for every actuator i.
/// That is a time-optimal path parameterisation with a pure inertia
/// constraint |sigma_dd| <= a(sigma) = min_i f T_max,i / |g_i(sigma)|:
/// accelerate at a(sigma) until the speed meets the braking curve, then
/// brake at a(sigma) (Bobrow's switching structure; without velocity terms
/// there is one switch). It is solved on a grid of N intervals in sigma,
/// with a taken as the smallest over each interval's ends and midpoint, by
/// exact constant-acceleration segments (sigma_dot^2 linear in sigma on
/// each): a forward pass from rest, a backward pass to rest, their minimum.
/// The bound holds at those grid points; in between, Mc's variation over one
/// interval could exceed it slightly (on the paper manoeuvre with N = 200,
/// 40001 samples stay within f to 1e-6).
///
/// What it neglects: the velocity terms (Coriolis and centripetal, i.e.
/// Mc_dot Theta_dot) and, with the paper's control model, the base
/// translation (control_model.hpp), exactly as the law's feed-forward does;
/// the feedback has the remaining (1 - f) of the limits for them. So the
/// command is what the *control model* can do, not a motion of the plant:
/// its duration is no bound on the plant's settling time. Where Mc varies
/// much along the path it can be shorter than the base axes' angular-
/// momentum bound (control/tuning/settling_bound.hpp), which the plant
/// cannot beat: the plant then needs more base torque than f T_max at some
/// point, and f < 1 is needed for more than the feedback. The attitude part
/// of Delta is the wrapped difference (roll and yaw take the short way
/// round); the command itself is not wrapped (it may run past +-pi). The
/// start is taken at rest whatever the initial rates.
///
/// Torque rate limits are not modelled (the feed-forward steps at the start,
/// the switch and the end); the executor refuses shaping with rate limits.
#include <vector>

#include "control/control_model.hpp"
#include "control/tracking_law.hpp"
#include "core/model.hpp"

namespace srw {

/// Largest grid accepted for the path parameter (2N + 1 mass matrices).
constexpr int kMaxShapingIntervals = 100000;

/// How the controller shapes a set-point (a scenario's `controller.shaping`).
struct CommandShaping {
  bool enabled = false;
  /// f in (0, 1]: share of each actuator's torque limit the command's
  /// feed-forward may use; the rest is the feedback's.
  double torque_fraction = 0.8;
  int intervals = 200;  ///< N: grid of the path parameter sigma
};

/// The shaped command of one manoeuvre (immutable once built; shareable).
class ShapedCommand {
 public:
  /// Builds the command from Theta_0 to Theta_target for the control model
  /// `kind` and the actuator limits. Throws std::invalid_argument when
  /// shaping is impossible: f outside (0, 1], fewer than 2 or more than
  /// kMaxShapingIntervals intervals, sizes that do not match the model, an
  /// actuator that must act (g_i != 0) with limit 0, or no finite limit on
  /// any actuator that acts. Uses `data` as workspace.
  static ShapedCommand build(const Model& model, Data& data, ControlModelKind kind, const VecX& theta_start,
                             const VecX& theta_target, const ActuatorLimits& limits, const CommandShaping& shaping);

  /// The command's duration [s] (0 when the start is the target).
  double duration() const { return knot_time_.back(); }
  /// Theta_d, its rate and acceleration at time t (held at the target after
  /// the end, at the start before 0); `out` is resized.
  void evaluate(double t, TrackingReference& out) const;
  /// sigma and its time derivatives at time t.
  void pathParameter(double t, double& sigma, double& sigma_dot, double& sigma_dd) const;
  /// The largest |g_i sigma_dd| / T_max,i of the feed-forward over the knots
  /// and interval midpoints, as the build evaluated it (<= f by construction).
  double peakTorqueFraction() const { return peak_fraction_; }

 private:
  VecX start_, delta_;
  // Knot k at sigma_k = k / N reached at knot_time_[k] with speed
  // knot_speed_[k]; interval k has constant sigma_dd = interval_acceleration_[k].
  std::vector<double> knot_time_, knot_speed_, interval_acceleration_;
  double interval_length_ = 1.0;
  double peak_fraction_ = 0.0;
};

}  // namespace srw
