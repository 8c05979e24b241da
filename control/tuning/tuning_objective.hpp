#pragma once
/// @file
/// What one evaluation of the tuner measures: the closed loop of the
/// executor (control/simulation.hpp, the full nonlinear plant under the
/// torque limits, saturation in the actuators) run with candidate gains, on
/// every initial condition of the problem, without writing files.
///
/// True objective: the settling time T_s = max_i T_i, T_i the first control
/// instant after which |e_i| stays within the band b. It is piecewise
/// constant in the gains (control-period steps; the max over coordinates
/// switches coordinate), a poor landscape for a model-based optimiser. The
/// optimiser gets a smooth surrogate instead:
///
///   tau_i  = integral over [0, H] of sigma((ln|e_i(t)| - ln b) / w) dt,
///   T_soft = (1 / beta) ln sum_i exp(beta tau_i),
///
/// sigma the logistic function, w = 0.5 (log units), beta = 10 1/s. tau_i is
/// a smoothed "time spent outside the band" (for an error that decays through
/// the band it is T_i itself); T_soft is a smooth maximum over coordinates
/// (above the max by at most ln(n) / beta). The history is sampled every
/// 20 ms for it; T_s comes from the executor's own summary, exact at every
/// control instant.
///
/// Constraints: overshoot (the largest excursion past the target, as a
/// fraction of the largest initial error among the coordinates of its kind:
/// attitude angles or joints; past the target means on the side opposite
/// its initial error, or either side for a coordinate that starts on target)
/// <= overshoot_limit, and applied-torque sign changes per actuator
/// (the scenario's dead band) <= chatter_limit. Algorithms that take
/// constraints (LN_COBYLA, GN_ISRES) get them as such; the others get the
/// penalty 10 s x relative overshoot excess + 0.5 s per excess sign change.
/// Torque limits are not constraints: the plant saturates. A run that does
/// not settle within the horizon H gets T_soft + H + ln(final error / b); a
/// run that fails (divergence, attitude singularity, invalid gains) gets
/// 4 H: large, finite (an infinite value would break the optimisers' models).
/// Robust mode: every figure is the worst case over the initial conditions.
#include <string>
#include <vector>

#include "control/simulation.hpp"
#include "control/tuning/tuning_settings.hpp"
#include "core/model.hpp"

namespace srw {

/// One initial condition of the tuning problem.
struct TuningCase {
  std::string name;  ///< "nominal", "initial_states[0]", "dispersion[3]"
  RobotState initial_state;
};

/// The closed loop the tuner evaluates.
struct TuningProblem {
  Scenario scenario;  ///< horizon, band and precision of the evaluations applied
  std::vector<TuningCase> cases;
  double overshoot_limit = 0.25;
  int chatter_limit = 8;
  double sample_interval = 0.02;  ///< [s] history sampling of the surrogate
};

/// The cases of a scenario and settings: the nominal initial state (unless
/// excluded), the listed ones, then `dispersion.count` seeded draws around
/// the nominal one (attitude angles and joints uniform in +- the spread,
/// rates as in the scenario). Validated by validateScenario.
std::vector<TuningCase> tuningCases(const Model& model, const Scenario& scenario, const TuningSettings& settings);

/// The problem with the scenario's band/precision overridden by the
/// settings and the simulated duration set to `horizon` (rounded up to a
/// whole number of control periods, at most the scenario's duration).
TuningProblem makeTuningProblem(const Model& model, const Scenario& scenario, const TuningSettings& settings,
                                double horizon);

/// What one evaluation measured (worst case over the cases).
struct GainEvaluation {
  double objective = 0.0;        ///< surrogate (+ the not-settled or failure penalty), no constraint penalty
  double penalty = 0.0;          ///< the constraints' penalty [s] (0 when both are met)
  double soft_settling_time = 0.0;  ///< T_soft [s]
  double settling_time = kNotANumber;  ///< T_s [s]; NaN when a case did not settle in the horizon
  double overshoot = 0.0;        ///< fraction of the largest initial error of the kind
  int max_sign_changes = 0;      ///< per actuator
  double max_final_error = 0.0;  ///< [rad]
  double saturated_fraction = 0.0;
  bool completed = true;         ///< every run completed (valid gains, no divergence)
  bool settled = false;          ///< every case settled within the horizon
  bool feasible = false;         ///< settled and both constraints met
  int worst_case = 0;            ///< index of the case with the largest objective
  std::string message;           ///< why a run failed
  /// Constraint values, <= 0 when met: overshoot excess and sign-change
  /// excess, each relative to its limit.
  double overshoot_violation = 0.0, chatter_violation = 0.0;
};

/// objective + penalty: what an optimiser without constraints minimises.
inline double penalizedObjective(const GainEvaluation& e) { return e.objective + e.penalty; }

/// Evaluates the gains on every case, with the scenario's command shaping.
/// Thread-safe (the model, problem and gains are read only).
GainEvaluation evaluateGains(const Model& model, const TuningProblem& problem, const TrackingGains& gains);
/// The same with the given command shaping.
GainEvaluation evaluateGains(const Model& model, const TuningProblem& problem, const TrackingGains& gains,
                             const CommandShaping& shaping);

}  // namespace srw
