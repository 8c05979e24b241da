// Command shaping (control/command_shaping.hpp) checked against properties
// that hold for any correct implementation, without reproducing its code:
//
// - an independent time-optimal path parameterisation of the same problem
//   (phase plane, sigma_dot^2 on a much finer grid), which brackets the
//   duration the shaped command must have for its documented grid;
// - optimality: other rest-to-rest time scalings of the same path within the
//   same torque bound (quintic, cubic, uniform bang-bang) are never faster;
// - symmetries and scalings of a pure inertia constraint (time reversal,
//   limits x 4 -> duration / 2, monotone in f) and the command's end states;
// - the closed loop on the full nonlinear plant: conservation, limits,
//   convergence, and a settling time bracketed by the command's own approach
//   of the set-point (with the measured tracking error) and by the law's error
//   dynamics after the command's end.
//
// The problem (header comment of command_shaping.hpp), with g computed from
// core's full mass matrix, not the control model's code (pathInertia): along
// Theta(sigma) = Theta_0 + Delta sigma, with g(sigma) = A(Theta) Mc(Theta) Delta
// (A = blockdiag(E^-T, 1)), the feed-forward is g(sigma) sigma_dd, so
// |sigma_dd| <= a(sigma) = min_i f T_max,i / |g_i(sigma)|. With v = sigma_dot^2,
// dv/dsigma = 2 sigma_dd, the time-optimal v is min(forward, backward) of the
// passes at +-a, and T = integral of dsigma / sqrt(v).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "control/command_shaping.hpp"
#include "control/control_coordinates.hpp"
#include "control/control_model.hpp"
#include "control/scenario.hpp"
#include "control/simulation.hpp"
#include "tests/support/paper_scenario.hpp"
#include "control/tracking_law.hpp"
#include "core/dynamics.hpp"

namespace srw {
namespace {

std::string scientific(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6e", value);
  return buffer;
}

const LoadedScenario& paper() { return testing::paperScenario(); }
VecX startOf(const Model& model, const Scenario& scenario) {
  return testing::initialControlCoordinates(model, scenario);
}
VecX targetOf(const Scenario& scenario) { return testing::setpointOf(scenario); }

// Delta = Theta_target - Theta_0, attitude entries the short way round.
VecX deltaOf(const VecX& start, const VecX& target) {
  VecX delta = target - start;
  for (int i = 0; i < 3; ++i) delta[i] = wrappedAngleDifference(target[i], start[i]);
  return delta;
}

CommandShaping shapingWith(double fraction, int intervals = 200) {
  CommandShaping shaping;
  shaping.enabled = true;
  shaping.torque_fraction = fraction;
  shaping.intervals = intervals;
  return shaping;
}

// g(sigma) = A(Theta) Mc(Theta) Delta at Theta = Theta_0 + Delta sigma: the
// actuator torques per unit sigma_dd (no velocity terms), computed here from
// core's full mass matrix and the kinematics alone, not from the control
// model's code. With nu = [w_IB_B; q_dot] = B Theta_dot, B = blockdiag(E, 1)
// and Mc = B^T M_nn B, A B^T = 1, so g = M_nn (B Delta): the torques that
// give the body rates nu_dot = B Delta sigma_dd. M_nn is M's block for nu
// with the base translation locked (paper), or with it eliminated at zero
// linear momentum (M_nn - M_nt M_tt^-1 M_tn). E is the z-y-x rate map,
// w_IB_B = E [roll_dot, pitch_dot, yaw_dot], written from its formula.
VecX pathInertia(const Model& model, Data& data, ControlModelKind kind, const VecX& start, const VecX& delta,
                 double sigma) {
  const int n = 3 + model.nj;
  const VecX theta = start + delta * sigma;
  const double roll = theta[0], pitch = theta[1], yaw = theta[2];
  const Eigen::Quaterniond attitude(Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
                                    Eigen::AngleAxisd(roll, Vec3::UnitX()));
  VecX q = VecX::Zero(model.nq);
  q.segment<4>(3) << attitude.w(), attitude.x(), attitude.y(), attitude.z();
  q.tail(model.nj) = theta.tail(model.nj);
  const MatX M = massMatrix(model, data, q);
  MatX M_nn = M.bottomRightCorner(n, n);
  if (kind == ControlModelKind::ZeroLinearMomentum)
    M_nn -= M.block(3, 0, n, 3) * M.topLeftCorner<3, 3>().ldlt().solve(M.block(0, 3, 3, n));
  Mat3 E;
  E << 1.0, 0.0, -std::sin(pitch),                                       //
      0.0, std::cos(roll), std::sin(roll) * std::cos(pitch),            //
      0.0, -std::sin(roll), std::cos(roll) * std::cos(pitch);
  VecX nu_per_sigma = delta;
  nu_per_sigma.head<3>() = E * delta.head<3>();
  return M_nn * nu_per_sigma;
}

// a = min_i f T_max,i / |g_i| over the actuators that must act.
double accelerationBound(const VecX& g, const VecX& torque_limits, double fraction) {
  double a = std::numeric_limits<double>::infinity();
  for (int i = 0; i < g.size(); ++i)
    if (g[i] != 0.0) a = std::min(a, fraction * torque_limits[i] / std::abs(g[i]));
  return a;
}

// The largest |g_i| / T_max,i: the share of the limits used per unit sigma_dd.
double inertiaShare(const VecX& g, const VecX& torque_limits) {
  double share = 0.0;
  for (int i = 0; i < g.size(); ++i) share = std::max(share, std::abs(g[i]) / torque_limits[i]);
  return share;
}

// Time to cover distance d at constant acceleration from v0 = speed^2 to v1.
double segmentTime(double d, double v0, double v1) { return 2.0 * d / (std::sqrt(v0) + std::sqrt(v1)); }

// Minimum time from sigma = 0 to 1, rest to rest, when |sigma_dd| <= bound[k]
// on interval k (equal intervals). Exact for that piecewise-constant bound:
// forward and backward passes on v = sigma_dot^2, and the crossing of the
// accelerating and braking lines located inside its interval.
// v = sigma_dot^2 at the knots of the forward pass from rest (accelerating
// at the bound) and of the backward pass to rest (braking at it).
struct PhasePlanePasses {
  std::vector<double> forward, backward;
};

PhasePlanePasses phasePlanePasses(const std::vector<double>& bound) {
  const int m = static_cast<int>(bound.size());
  const double h = 1.0 / m;
  PhasePlanePasses passes{std::vector<double>(m + 1, 0.0), std::vector<double>(m + 1, 0.0)};
  for (int k = 0; k < m; ++k) passes.forward[k + 1] = passes.forward[k] + 2.0 * bound[k] * h;
  for (int k = m - 1; k >= 0; --k) passes.backward[k] = passes.backward[k + 1] + 2.0 * bound[k] * h;
  return passes;
}

double exactMinimumTime(const std::vector<double>& bound) {
  const int m = static_cast<int>(bound.size());
  const double h = 1.0 / m;
  const PhasePlanePasses passes = phasePlanePasses(bound);
  const std::vector<double>& forward = passes.forward;
  const std::vector<double>& backward = passes.backward;
  double time = 0.0;
  for (int k = 0; k < m; ++k) {
    if (forward[k + 1] <= backward[k + 1]) {
      time += segmentTime(h, forward[k], forward[k + 1]);
    } else if (backward[k] <= forward[k]) {
      time += segmentTime(h, backward[k], backward[k + 1]);
    } else {  // v_f(x) = v_f,k + 2 a x and v_b(x) = v_b,k - 2 a x meet at x
      const double x = (backward[k] - forward[k]) / (4.0 * bound[k]);
      const double v_switch = 0.5 * (forward[k] + backward[k]);
      time += segmentTime(x, forward[k], v_switch) + segmentTime(h - x, v_switch, backward[k + 1]);
    }
  }
  return time;
}

// The same passes but v taken only at the knots (min of the two passes) and
// joined by constant-acceleration segments: never faster than the exact
// solution (the chord lies below the concave min in the switch interval).
double knotMinimumTime(const std::vector<double>& bound) {
  const int m = static_cast<int>(bound.size());
  const double h = 1.0 / m;
  const PhasePlanePasses passes = phasePlanePasses(bound);
  const std::vector<double>& forward = passes.forward;
  const std::vector<double>& backward = passes.backward;
  double time = 0.0;
  for (int k = 0; k < m; ++k)
    time += segmentTime(h, std::min(forward[k], backward[k]), std::min(forward[k + 1], backward[k + 1]));
  return time;
}

// a(sigma) sampled at sigma_j = j / samples, j = 0..samples (fine grid).
std::vector<double> sampledBound(const Model& model, Data& data, ControlModelKind kind, const VecX& start,
                                 const VecX& delta, const VecX& torque_limits, double fraction, int samples) {
  std::vector<double> bound(samples + 1);
  for (int j = 0; j <= samples; ++j)
    bound[j] = accelerationBound(pathInertia(model, data, kind, start, delta, static_cast<double>(j) / samples),
                                 torque_limits, fraction);
  return bound;
}

// The documented grid takes a on each of N intervals as the smallest over the
// interval's ends and midpoint. On a fine grid of N * refinement intervals
// (refinement even), those three points are fine knots, so the fine min and
// max over each coarse interval bracket what the build may use: by
// monotonicity of the minimum time in the bound, the duration lies between
// exactMinimumTime(max) and knotMinimumTime(min).
struct DurationBracket {
  double lower = 0.0, upper = 0.0;
};

DurationBracket bracketFor(const std::vector<double>& fine, int coarse_intervals) {
  const int fine_intervals = static_cast<int>(fine.size()) - 1;
  const int refinement = fine_intervals / coarse_intervals;
  std::vector<double> lowest(coarse_intervals), highest(coarse_intervals);
  for (int k = 0; k < coarse_intervals; ++k) {
    const auto first = fine.begin() + k * refinement, last = first + refinement + 1;
    lowest[k] = *std::min_element(first, last);
    highest[k] = *std::max_element(first, last);
  }
  return {exactMinimumTime(highest), knotMinimumTime(lowest)};
}

constexpr int kFineIntervals = 8000;  // a multiple of 2 * 2000 and of 2 * 200

// ---------------------------------------------------------------------------
// 1. An independent minimum-time computation of the same problem.

TEST(CommandShapingInvariants, DurationMatchesAnIndependentPhasePlaneSolution) {
  const Model& model = paper().model;
  const Scenario& scenario = paper().scenario;
  const VecX& limits = scenario.controller.limits.torque;
  Data data(model);
  const double f = 0.8;
  const VecX start = startOf(model, scenario), target = targetOf(scenario), delta = deltaOf(start, target);
  const std::vector<double> fine =
      sampledBound(model, data, ControlModelKind::Paper, start, delta, limits, f, kFineIntervals);

  // The continuum reference: per fine interval the mean of its end values
  // (between the fine min and max, so also inside every bracket below).
  std::vector<double> trapezoid(kFineIntervals);
  for (int j = 0; j < kFineIntervals; ++j) trapezoid[j] = 0.5 * (fine[j] + fine[j + 1]);
  const double reference = exactMinimumTime(trapezoid);
  // A coarser version of the same reference (every other sample): its change
  // estimates the reference's own discretisation error (second order).
  std::vector<double> half(kFineIntervals / 2);
  for (int j = 0; j < kFineIntervals / 2; ++j) half[j] = 0.5 * (fine[2 * j] + fine[2 * j + 2]);
  const double reference_half = exactMinimumTime(half);
  EXPECT_LT(std::abs(reference - reference_half) / reference, 1e-5);

  for (int intervals : {2000, 200}) {
    const ShapedCommand command = ShapedCommand::build(model, data, ControlModelKind::Paper, start, target,
                                                       scenario.controller.limits, shapingWith(f, intervals));
    const DurationBracket bracket = bracketFor(fine, intervals);
    // 1e-9: round-off in Theta(sigma) and Mc between two computations of the
    // same configuration; everything else is a theorem about the grid.
    EXPECT_GE(command.duration(), bracket.lower * (1 - 1e-9)) << "N = " << intervals;
    EXPECT_LE(command.duration(), bracket.upper * (1 + 1e-9)) << "N = " << intervals;
    EXPECT_GE(reference, bracket.lower * (1 - 1e-12));
    EXPECT_LE(reference, bracket.upper * (1 + 1e-12));
    // The bracket is the variation of a(sigma) over one interval, O(1 / N):
    // it must be narrow for the check above to mean anything. Hence also
    // |duration - reference| <= width, here asserted with the figure the
    // bracket gives for this robot's smooth Mc (measured 5.9e-4 at N = 200,
    // 5.9e-5 at N = 2000: first order in 1 / N, as the min over an interval is).
    const double width = (bracket.upper - bracket.lower) / reference;
    EXPECT_LT(width, intervals == 2000 ? 2e-4 : 2e-3) << "N = " << intervals;
    const double deviation = (command.duration() - reference) / reference;
    EXPECT_LE(std::abs(deviation), width + 1e-9) << "N = " << intervals;
    const std::string suffix = "_N" + std::to_string(intervals);
    RecordProperty("duration" + suffix, scientific(command.duration()));
    RecordProperty("relative_deviation_from_reference" + suffix, scientific(deviation));
    RecordProperty("bracket_relative_width" + suffix, scientific(width));
  }
  RecordProperty("reference_duration_s", scientific(reference));
  RecordProperty("reference_half_grid_relative_change", scientific((reference_half - reference) / reference));

  // Crude but rigorous outer bounds: no rest-to-rest motion over a unit
  // distance with |sigma_dd| <= a_max is faster than 2 / sqrt(a_max), and
  // the bang-bang at the smallest a is feasible.
  const double a_max = *std::max_element(fine.begin(), fine.end());
  const double a_min = *std::min_element(fine.begin(), fine.end());
  const ShapedCommand command = ShapedCommand::build(model, data, ControlModelKind::Paper, start, target,
                                                     scenario.controller.limits, shapingWith(f, 2000));
  EXPECT_GE(command.duration(), 2.0 / std::sqrt(a_max) * (1 - 1e-9));
  EXPECT_LE(command.duration(), 2.0 / std::sqrt(a_min) * (1 + 1e-9));
  RecordProperty("a_max_over_a_min", scientific(a_max / a_min));
}

// ---------------------------------------------------------------------------
// 2. Optimality against other time scalings of the same path.

// The smallest T for which sigma(t) = p(t / T) keeps the feed-forward within
// `fraction` of the limits at every sample s_j of [0, 1]. The feed-forward is
// g(p(s)) p''(s) / T^2 (a pure inertia constraint, no velocity terms), so the
// bisection on T has the closed form T = sqrt(max_j share(g(p(s_j))) |p''(s_j)| / fraction).
template <class Position, class Acceleration>
double slowestFeasibleScaling(const Model& model, Data& data, const VecX& start, const VecX& delta,
                              const VecX& limits, double fraction, Position p, Acceleration p_dd, int samples) {
  double worst = 0.0;
  for (int j = 0; j <= samples; ++j) {
    const double s = static_cast<double>(j) / samples;
    worst = std::max(worst,
                     inertiaShare(pathInertia(model, data, ControlModelKind::Paper, start, delta, p(s)), limits) *
                         std::abs(p_dd(s)));
  }
  return std::sqrt(worst / fraction);
}

TEST(CommandShapingInvariants, NoOtherRestToRestScalingWithinTheSameBoundIsFaster) {
  const Model& model = paper().model;
  const Scenario& scenario = paper().scenario;
  const VecX& limits = scenario.controller.limits.torque;
  Data data(model);
  const double f = 0.8;
  const VecX start = startOf(model, scenario), target = targetOf(scenario), delta = deltaOf(start, target);
  const ShapedCommand command = ShapedCommand::build(model, data, ControlModelKind::Paper, start, target,
                                                     scenario.controller.limits, shapingWith(f));

  // The shaped command's own peak share, sampled finely in time here (it may
  // exceed f slightly between its grid points): the others get that bound.
  double shaped_peak = 0.0;
  const int time_samples = 4000;
  for (int j = 0; j <= time_samples; ++j) {
    double sigma = 0, sigma_dot = 0, sigma_dd = 0;
    command.pathParameter(command.duration() * j / time_samples, sigma, sigma_dot, sigma_dd);
    shaped_peak = std::max(shaped_peak, inertiaShare(pathInertia(model, data, ControlModelKind::Paper, start, delta,
                                                                 sigma), limits) * std::abs(sigma_dd));
  }
  EXPECT_LE(shaped_peak, f * 1.01);
  const double bound = std::max(shaped_peak, f);

  const int samples = 4000;
  const double quintic = slowestFeasibleScaling(
      model, data, start, delta, limits, bound, [](double s) { return s * s * s * (10 - 15 * s + 6 * s * s); },
      [](double s) { return 60 * s - 180 * s * s + 120 * s * s * s; }, samples);
  const double cubic = slowestFeasibleScaling(
      model, data, start, delta, limits, bound, [](double s) { return s * s * (3 - 2 * s); },
      [](double s) { return 6 - 12 * s; }, samples);
  // Bang-bang with one constant acceleration (the smallest a on the path).
  const double bang_bang = slowestFeasibleScaling(
      model, data, start, delta, limits, bound, [](double s) { return s < 0.5 ? 2 * s * s : 1 - 2 * (1 - s) * (1 - s); },
      [](double s) { return s < 0.5 ? 4.0 : -4.0; }, samples);

  // The closed form is the bisection's limit: at 0.999 T the scaling violates
  // the bound somewhere, at T it does not (checked for the quintic).
  auto quintic_peak = [&](double T) {
    double peak = 0.0;
    for (int j = 0; j <= samples; ++j) {
      const double s = static_cast<double>(j) / samples;
      const double sigma = s * s * s * (10 - 15 * s + 6 * s * s);
      const double sigma_dd = (60 * s - 180 * s * s + 120 * s * s * s) / (T * T);
      peak = std::max(peak, inertiaShare(pathInertia(model, data, ControlModelKind::Paper, start, delta, sigma),
                                         limits) * std::abs(sigma_dd));
    }
    return peak;
  };
  EXPECT_LE(quintic_peak(quintic), bound * (1 + 1e-12));
  EXPECT_GT(quintic_peak(0.999 * quintic), bound);

  EXPECT_LE(command.duration(), quintic);
  EXPECT_LE(command.duration(), cubic);
  EXPECT_LE(command.duration(), bang_bang);
  // A minimum-jerk quintic needs a peak acceleration 5.77 / T^2 against a
  // bang-bang's 4 / T^2: it cannot come within a few percent of the optimum.
  EXPECT_LT(command.duration(), 0.9 * quintic);
  RecordProperty("shaped_duration_s", scientific(command.duration()));
  RecordProperty("shaped_peak_share_sampled", scientific(shaped_peak));
  RecordProperty("quintic_duration_s", scientific(quintic));
  RecordProperty("cubic_duration_s", scientific(cubic));
  RecordProperty("constant_bang_bang_duration_s", scientific(bang_bang));
  RecordProperty("shaped_faster_than_quintic_by", scientific(1.0 - command.duration() / quintic));
  RecordProperty("shaped_faster_than_bang_bang_by", scientific(1.0 - command.duration() / bang_bang));
}

// ---------------------------------------------------------------------------
// 3. Symmetries, scalings and end states.

TEST(CommandShapingInvariants, ReversedManoeuvreTakesTheSameTimeAndRetracesThePath) {
  const Model& model = paper().model;
  const Scenario& scenario = paper().scenario;
  Data data(model);
  const VecX start = startOf(model, scenario), target = targetOf(scenario);
  for (int intervals : {200, 37}) {
    const ShapedCommand forward = ShapedCommand::build(model, data, ControlModelKind::Paper, start, target,
                                                       scenario.controller.limits, shapingWith(0.8, intervals));
    const ShapedCommand backward = ShapedCommand::build(model, data, ControlModelKind::Paper, target, start,
                                                        scenario.controller.limits, shapingWith(0.8, intervals));
    // The reversed path has |g(sigma)| mirrored and the same (mirrored)
    // grid; a pure inertia constraint is time-reversal symmetric.
    EXPECT_NEAR(backward.duration() / forward.duration(), 1.0, 1e-9) << "N = " << intervals;
    const double T = forward.duration();
    TrackingReference a, b;
    for (double share : {0.0, 0.1, 0.37, 0.5, 0.81, 0.97, 1.0}) {
      forward.evaluate(share * T, a);
      backward.evaluate((1.0 - share) * backward.duration(), b);
      EXPECT_LT((a.position - b.position).cwiseAbs().maxCoeff(), 1e-8) << share;
      EXPECT_LT((a.rate + b.rate).cwiseAbs().maxCoeff(), 1e-8 * (1 + a.rate.norm())) << share;
    }
  }
}

TEST(CommandShapingInvariants, FourTimesTheLimitsHalveTheDurationAndMoreTorqueIsNeverSlower) {
  const Model& model = paper().model;
  const Scenario& scenario = paper().scenario;
  Data data(model);
  const VecX start = startOf(model, scenario), target = targetOf(scenario);
  const ActuatorLimits& limits = scenario.controller.limits;
  const double base = ShapedCommand::build(model, data, ControlModelKind::Paper, start, target, limits,
                                           shapingWith(0.8)).duration();
  ActuatorLimits four = limits;
  four.torque *= 4.0;
  const double strong =
      ShapedCommand::build(model, data, ControlModelKind::Paper, start, target, four, shapingWith(0.8)).duration();
  EXPECT_NEAR(strong / base, 0.5, 1e-12);

  // Raising only some limits can only help (the feasible set grows), and by
  // at most the factor of raising all of them.
  for (int group = 0; group < 2; ++group) {
    ActuatorLimits some = limits;
    if (group == 0) some.torque.head<3>() *= 4.0;
    else some.torque.tail(model.nj) *= 4.0;
    const double partial =
        ShapedCommand::build(model, data, ControlModelKind::Paper, start, target, some, shapingWith(0.8)).duration();
    EXPECT_LE(partial, base * (1 + 1e-12)) << (group == 0 ? "base" : "joints");
    EXPECT_GE(partial, strong * (1 - 1e-12)) << (group == 0 ? "base" : "joints");
    RecordProperty(group == 0 ? "duration_base_limits_x4_s" : "duration_joint_limits_x4_s", scientific(partial));
  }
  RecordProperty("duration_f08_s", scientific(base));
  RecordProperty("duration_limits_x4_s", scientific(strong));
}

TEST(CommandShapingInvariants, DurationDecreasesAsTheFractionGrows) {
  const Model& model = paper().model;
  const Scenario& scenario = paper().scenario;
  Data data(model);
  const VecX start = startOf(model, scenario), target = targetOf(scenario);
  double previous = std::numeric_limits<double>::infinity();
  const double reference = ShapedCommand::build(model, data, ControlModelKind::Paper, start, target,
                                                scenario.controller.limits, shapingWith(1.0)).duration();
  for (int step = 1; step <= 20; ++step) {
    const double f = 0.05 * step;
    const double duration = ShapedCommand::build(model, data, ControlModelKind::Paper, start, target,
                                                 scenario.controller.limits, shapingWith(f)).duration();
    EXPECT_LT(duration, previous) << "f = " << f;
    EXPECT_NEAR(duration * std::sqrt(f), reference, 1e-12 * reference) << "f = " << f;
    previous = duration;
  }
}

TEST(CommandShapingInvariants, CommandMovesOnTheLineAtRestAtBothEndsWithOneSwitch) {
  const Model& model = paper().model;
  const Scenario& scenario = paper().scenario;
  Data data(model);
  const VecX start = startOf(model, scenario), target = targetOf(scenario), delta = deltaOf(start, target);
  const ShapedCommand command = ShapedCommand::build(model, data, ControlModelKind::Paper, start, target,
                                                     scenario.controller.limits, shapingWith(0.8));
  const double T = command.duration();
  TrackingReference at;
  double sigma = 0, sigma_dot = 0, sigma_dd = 0;

  for (double t : {-1.0, 0.0}) {
    command.evaluate(t, at);
    EXPECT_LT((at.position - start).cwiseAbs().maxCoeff(), 1e-15) << t;
    EXPECT_EQ(at.rate.cwiseAbs().maxCoeff(), 0.0) << t;
    command.pathParameter(t, sigma, sigma_dot, sigma_dd);
    EXPECT_EQ(sigma, 0.0) << t;
    EXPECT_EQ(sigma_dot, 0.0) << t;
  }
  for (double t : {T, T + 1e-9, T + 5.0}) {
    command.evaluate(t, at);
    EXPECT_LT((at.position - target).cwiseAbs().maxCoeff(), 1e-12) << t;
    EXPECT_EQ(at.rate.cwiseAbs().maxCoeff(), 0.0) << t;
    command.pathParameter(t, sigma, sigma_dot, sigma_dd);
    EXPECT_NEAR(sigma, 1.0, 1e-14) << t;
    EXPECT_EQ(sigma_dot, 0.0) << t;
  }
  for (double t : {T + 1e-9, T + 5.0}) {
    command.evaluate(t, at);
    EXPECT_EQ(at.acceleration.cwiseAbs().maxCoeff(), 0.0) << "held at the target after the end";
  }

  // In between: on the straight line, sigma in [0, 1] non-decreasing,
  // sigma_dot >= 0, accelerating then braking with exactly one switch.
  const int samples = 5000;
  double last_sigma = 0.0;
  int switches = 0;
  double last_sign = 1.0;
  for (int j = 1; j < samples; ++j) {
    const double t = T * j / samples;
    command.pathParameter(t, sigma, sigma_dot, sigma_dd);
    command.evaluate(t, at);
    EXPECT_GE(sigma, last_sigma);
    EXPECT_LE(sigma, 1.0);
    EXPECT_GT(sigma_dot, 0.0);
    EXPECT_LT((at.position - (start + delta * sigma)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((at.rate - delta * sigma_dot).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((at.acceleration - delta * sigma_dd).cwiseAbs().maxCoeff(), 1e-12 * (1 + std::abs(sigma_dd)));
    if (sigma_dd != 0.0) {
      const double sign = sigma_dd > 0 ? 1.0 : -1.0;
      if (sign != last_sign) ++switches;
      last_sign = sign;
    }
    last_sigma = sigma;
  }
  EXPECT_EQ(switches, 1);
  EXPECT_EQ(last_sign, -1.0);
}

// ---------------------------------------------------------------------------
// 4. The closed loop on the full nonlinear plant.

TEST(CommandShapingInvariants, ClosedLoopOnTheFullPlantSettlesWhenTheCommandArrives) {
  const Model& model = paper().model;
  Scenario scenario = paper().scenario;
  const int n = 3 + model.nj;
  scenario.controller.shaping = shapingWith(0.8);
  scenario.controller.gains = uniformGains(n, 5.0, 5.0);
  scenario.simulation.duration = 12.0;
  const SimulationResult result = simulate(model, scenario);
  ASSERT_EQ(result.status, SimulationResult::Status::Completed) << result.message;

  // The command the loop tracks is the one built from the same inputs.
  Data data(model);
  const VecX start = startOf(model, scenario), target = targetOf(scenario), delta = deltaOf(start, target);
  const ShapedCommand command = ShapedCommand::build(model, data, scenario.controller.model_kind, start, target,
                                                     scenario.controller.limits, scenario.controller.shaping);
  ASSERT_TRUE(std::isfinite(result.command.duration));
  EXPECT_NEAR(result.command.duration, command.duration(), 1e-12 * command.duration());
  EXPECT_LT(result.command.duration, scenario.simulation.duration);
  TrackingReference at;
  double reference_mismatch = 0.0;
  for (const HistorySample& sample : result.history) {
    command.evaluate(sample.time, at);
    reference_mismatch = std::max(reference_mismatch, (sample.reference - at.position).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(reference_mismatch, 1e-12);

  // Conservation: no force on the base, angular momentum changes by the
  // base torque's impulse only (RK4 at 5 ms; the same bounds as the paper's
  // unshaped run, whose torques are larger).
  EXPECT_LT(result.momentum.linear_drift, 1e-6);           // kg m/s
  EXPECT_LT(result.momentum.angular_balance_drift, 1e-6);  // kg m^2/s

  // Limits. (The feed-forward uses f = 0.8 of them; the feedback, which
  // must absorb the neglected velocity terms, is not guaranteed to fit in
  // the rest: saturated_fraction says how often it did not.)
  const VecX& limits = scenario.controller.limits.torque;
  EXPECT_TRUE(result.torques.limits_respected);
  double peak_applied_share = 0.0;
  for (const HistorySample& sample : result.history)
    for (int i = 0; i < n; ++i) {
      ASSERT_LE(std::abs(sample.applied[i]), limits[i]) << "t = " << sample.time << ", actuator " << i;
      peak_applied_share = std::max(peak_applied_share, std::abs(sample.applied[i]) / limits[i]);
    }

  // Convergence.
  EXPECT_TRUE(result.tracking.converged);
  EXPECT_LT(result.tracking.max_final_error, 1e-9);

  // Settling, read from the recorded history first: the summary's instant
  // (a control instant) lies after the last sample outside the band and no
  // later than the next sample.
  const double band = scenario.analysis.settling_band;
  ASSERT_TRUE(std::isfinite(result.tracking.settling_time));
  std::size_t last_outside = 0;
  for (std::size_t k = 0; k < result.history.size(); ++k)
    if (result.history[k].error.cwiseAbs().maxCoeff() > band) last_outside = k;
  ASSERT_LT(last_outside + 1, result.history.size());
  EXPECT_GT(result.tracking.settling_time, result.history[last_outside].time);
  EXPECT_LE(result.tracking.settling_time, result.history[last_outside + 1].time + 1e-12);

  // Not much before the command arrives. e_i = Delta_i (1 - sigma) +
  // (Theta_d,i - Theta_i); with the tracking error below eps over the last
  // quarter second of the command and after, the coordinate with the largest
  // |Delta_i| is outside the band while |Delta_i| (1 - sigma) > band + eps.
  // (Over the whole manoeuvre the tracking error is far larger than the band,
  // see max_tracking_error_rad: the feed-forward neglects the velocity terms.)
  const double T = command.duration();
  const double window = 0.25;
  double eps = 0.0, eps_overall = 0.0;
  for (const HistorySample& sample : result.history) {
    const double tracking = (sample.reference - sample.theta).cwiseAbs().maxCoeff();
    eps_overall = std::max(eps_overall, tracking);
    if (sample.time >= T - window) eps = std::max(eps, tracking);
  }
  const double largest = delta.cwiseAbs().maxCoeff();
  double t_lower = 0.0;
  const int samples = 20000;
  for (int j = 0; j <= samples; ++j) {
    const double t = T * j / samples;
    double sigma = 0, sigma_dot = 0, sigma_dd = 0;
    command.pathParameter(t, sigma, sigma_dot, sigma_dd);
    if (largest * (1.0 - sigma) > band + eps) t_lower = t;
  }
  ASSERT_GE(t_lower, T - window) << "the bracket needs eps over the times it is used at";
  EXPECT_GE(result.tracking.settling_time, t_lower);

  // Not much after. Once the command has arrived the law has no feed-forward
  // and the motion is slow (rates of mrad/s), so the error follows the
  // law's own dynamics, e_dd + 2 lambda e_dot + lambda^2 e = 0 for
  // K = Lambda = lambda I: e(t) = (e0 + (e_dot0 + lambda e0) t) exp(-lambda t)
  // from the first sample at or after the end (e_dot = -Theta_dot for a
  // set-point). Its band crossing predicts the settling time; the full plant
  // differs by its unmodelled inertia and velocity terms, a few percent of a
  // decay that takes ~0.3 s per e-fold near the band: 0.02 s (4 control
  // periods) covers that and the control-instant granularity.
  const double lambda = 5.0;
  std::size_t first_after = 0;
  while (result.history[first_after].time < T) ++first_after;
  const HistorySample& arrival = result.history[first_after];
  const VecX e0 = arrival.error, e_dot0 = -arrival.theta_dot;
  double predicted = arrival.time;
  for (double t = 0.0; t < 3.0; t += 1e-4) {
    const double decay = std::exp(-lambda * t);
    for (int i = 0; i < n; ++i)
      if (std::abs((e0[i] + (e_dot0[i] + lambda * e0[i]) * t) * decay) > band) predicted = arrival.time + t;
  }
  EXPECT_NEAR(result.tracking.settling_time, predicted, 0.02);
  // Which puts it within a tenth of a second of the command's end here.
  EXPECT_LT(std::abs(result.tracking.settling_time - result.command.duration), 0.1);

  RecordProperty("command_duration_s", scientific(result.command.duration));
  RecordProperty("settling_time_s", scientific(result.tracking.settling_time));
  RecordProperty("settling_bracket_lower_s", scientific(t_lower));
  RecordProperty("settling_predicted_from_arrival_s", scientific(predicted));
  RecordProperty("settling_minus_command_duration_s",
                 scientific(result.tracking.settling_time - result.command.duration));
  RecordProperty("precision_time_s", scientific(result.tracking.precision_time));
  RecordProperty("max_tracking_error_rad", scientific(eps_overall));
  RecordProperty("max_tracking_error_near_arrival_rad", scientific(eps));
  RecordProperty("tracking_error_at_arrival_rad", scientific(e0.cwiseAbs().maxCoeff()));
  RecordProperty("max_final_error_rad", scientific(result.tracking.max_final_error));
  RecordProperty("linear_momentum_drift", scientific(result.momentum.linear_drift));
  RecordProperty("angular_momentum_drift", scientific(result.momentum.angular_balance_drift));
  RecordProperty("saturated_fraction", scientific(result.torques.saturated_fraction));
  RecordProperty("peak_applied_share_of_limits", scientific(peak_applied_share));
  RecordProperty("command_peak_torque_fraction", scientific(result.command.peak_torque_fraction));
}

}  // namespace
}  // namespace srw
