#pragma once
/// @file
/// Solves a DifferentiableProblem (the trajectory problem) with Ipopt
/// (interior point, MUMPS, limited-memory quasi-Newton Hessian). The adapter
/// evaluates values and derivatives once per iterate (cached on x).
///
/// Threads. MUMPS, Ipopt's linear solver in Debian, is not thread-safe
/// (coin-or/Ipopt#733): solves from several threads of one process are
/// serialised here by one process-wide mutex, so a caller may run optimize()
/// anywhere, but only one solve runs at a time. Parallel work belongs in the
/// problem's evaluation (TrajectoryProblemSettings::threads) or in separate
/// processes.
#include <string>

#include "core/deadline.hpp"
#include "planning/trajectory_problem.hpp"

namespace srw {

struct OptimizerOptions {
  int max_iterations = 150;
  double tolerance = 1e-6;             ///< Ipopt's tol
  /// Stop at an "acceptable" point: optimality error below
  /// acceptable_tolerance, constraints within 10 x constraint_tolerance and
  /// the objective changing by less than acceptable_objective_change
  /// (relative) for acceptable_iterations iterations in a row. With the
  /// quasi-Newton Hessian and the min-over-pairs clearance the dual error
  /// converges slowly long after the motion stops changing.
  double acceptable_tolerance = 1.0;
  int acceptable_iterations = 8;
  double acceptable_objective_change = 1e-3;
  int quasi_newton_history = 6;        ///< limited_memory_max_history
  double constraint_tolerance = 1e-7;  ///< constr_viol_tol (and 10x for acceptable)
  double max_time = 10.0;              ///< [s] Ipopt's CPU time limit
  /// Wall-clock bound: Ipopt is stopped at the first iteration after it
  /// (status "user requested stop"; the last iterate is kept).
  Deadline deadline;
  int print_level = 0;                 ///< Ipopt's print_level (0: silent)
};

struct OptimizerResult {
  bool converged = false;      ///< Ipopt succeeded (or stopped at an acceptable point) and the result is feasible
  /// The last iterate satisfies every constraint and bound (to 100 x the
  /// constraint tolerance): usable even when Ipopt stopped at its iteration
  /// or time limit before certifying optimality.
  bool feasible = false;
  /// Ipopt's last iterate was infeasible, and x is the cheapest feasible
  /// point it evaluated on the way (feasible is then true).
  bool best_feasible_kept = false;
  std::string status;          ///< Ipopt's return status in words
  int iterations = 0;
  double time = 0.0;           ///< [s] wall time
  VecX x;                      ///< the last iterate
  double cost = 0.0;
  double max_violation = 0.0;  ///< of the constraints and bounds at x
  int evaluations = 0;         ///< value evaluations
  int derivative_evaluations = 0;
};

OptimizerResult optimize(DifferentiableProblem& problem, const VecX& x_lower, const VecX& x_upper,
                         const VecX& g_lower, const VecX& g_upper, const VecX& x0, const OptimizerOptions& options);

/// Largest violation of bounds and constraints at x (0 when feasible).
double maxViolation(const VecX& x, const VecX& x_lower, const VecX& x_upper, const VecX& g, const VecX& g_lower,
                    const VecX& g_upper);

}  // namespace srw
