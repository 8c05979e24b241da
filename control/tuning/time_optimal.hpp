#pragma once
/// @file
/// The time-optimal rest-to-rest manoeuvre under the torque limits, by
/// direct transcription solved with Ipopt: how fast the set-point manoeuvre
/// can be done at all, with the coupling between every coordinate and every
/// actuator and the inertia changing along the way.
///
/// Two models (TimeOptimalModel):
/// - FullPlant (default): the free-floating plant exactly. The generalised
///   forces of a node are core's inverseDynamics at (q, u, u_dot) built from
///   the control coordinates, rates and accelerations (w_IB_B = E
///   Theta_dot_att, its derivative E Theta_dd_att + E_dot Theta_dot_att),
///   with the base's linear acceleration that makes the force on the base
///   F_I vanish (no thruster; Q is affine in u_dot and M_tt = m I, so one
///   extra evaluation finds it; base position and velocity do not enter the
///   forces). Actuator torques [T_B; tau], |T_k| <= T_k,max.
/// - ControlModel: Mc(Theta) Theta_dd = Tc with the zero-linear-momentum Mc
///   (control_model.hpp), T = B^-T Mc Theta_dd: the controller's own model,
///   velocity terms neglected. Not a bound on the plant: it has no momentum
///   balance (d/dt (Mc Theta_dot) = Tc + Mc_dot Theta_dot, a force from
///   nowhere as the arms unfold), and the optimiser uses that: on the paper
///   scenario it finds 2.07 s (N = 10), well below the per-axis momentum bound
///   of settling_bound.hpp (3.49 s). Kept for that comparison.
///
/// Transcription: N intervals of length h = t_f / N with piecewise-constant
/// accelerations A_k of the control coordinates X = Theta, integrated exactly:
///   X_k+1 = X_k + h V_k + h^2 / 2 A_k,   V_k+1 = V_k + h A_k,
/// the torque limits imposed at both ends of every interval, X_0, V_0 the
/// initial state at rest, X_N within the settling band of the target and
/// V_N = 0 (the manoeuvre is over once every coordinate is in its band, at
/// rest; the base position ends wherever momentum puts it).
/// Minimise t_f. Ipopt (MUMPS, limited-memory Hessian; the constraint
/// Jacobian exact in the dynamics, by forward differences in the forces).
///
/// What it is: the minimum time of a feasible manoeuvre (of the transcribed
/// problem), locally optimal: Ipopt is a local method, started from the
/// straight-line path with a bang-bang profile in every coordinate. A local
/// optimum can only be slower than the global one, so by itself it is not a
/// lower bound; the per-axis bound (settling_bound.hpp) is. Together they
/// bracket the limit on the plant: per-axis bound <= fastest <= this.
#include <string>
#include <vector>

#include "control/simulation.hpp"
#include "core/model.hpp"

namespace srw {

enum class TimeOptimalModel { FullPlant, ControlModel };

struct TimeOptimalOptions {
  TimeOptimalModel model = TimeOptimalModel::FullPlant;
  int nodes = 64;               ///< N intervals (made even)
  double max_wall_time = 30.0;  ///< [s]
  int max_iterations = 3000;
  double tolerance = 1e-6;
  double initial_time = 0.0;    ///< [s] first guess of t_f; 0: from the per-axis bound
  bool print = false;           ///< Ipopt's own output on stdout
};

struct TimeOptimalResult {
  bool attempted = false;
  bool solved = false;          ///< Ipopt converged to a (local) optimum
  std::string status;           ///< Ipopt's return status, or why not attempted
  double time = kNotANumber;    ///< t_f [s]
  int iterations = 0;
  double wall_time = 0.0;       ///< [s]
  /// Largest |T_k| / T_k,max - 1 over the nodes (<= tolerance when solved)
  /// and the largest dynamics defect [rad, rad/s].
  double torque_violation = 0.0, dynamics_violation = 0.0;
  /// The manoeuvre: node times, coordinates and actuator torques (interval k
  /// at its start; the last node: the last interval at its end).
  std::vector<double> times;
  std::vector<VecX> theta, torque;
  /// The transcription's own variables: X = Theta and V per node, A per interval.
  TimeOptimalModel model = TimeOptimalModel::FullPlant;
  std::vector<VecX> positions, rates, accelerations;
};

/// How well a solution holds between the nodes: the exact forces along the
/// piecewise-quadratic motion, sampled `samples` times per interval.
struct TimeOptimalCheck {
  double max_torque_ratio = 0.0;  ///< max |T_k| / T_k,max (<= 1: within the limits)
  double max_base_force = 0.0;    ///< max |F_I| [N] (full plant: round-off)
};
TimeOptimalCheck checkTimeOptimal(const Model& model, const Scenario& scenario, const TimeOptimalResult& result,
                                  int samples = 20);

/// Solves the problem for a scenario's set-point manoeuvre (initial state at
/// rest, its torque limits and settling band). Not attempted (status says
/// why) for a trajectory reference, a moving start, or without any torque
/// limit.
TimeOptimalResult timeOptimalManeuver(const Model& model, const Scenario& scenario,
                                      const TimeOptimalOptions& options = {});

}  // namespace srw
