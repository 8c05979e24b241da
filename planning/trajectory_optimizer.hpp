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
#include <vector>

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
  /// Stop once no cost term of the cheapest feasible point has improved by
  /// more than stall_improvement (relative to itself) over the last
  /// stall_iterations feasible iterates (0: never; a stretch of infeasible
  /// iterates is Ipopt still working, not a stall); a term below
  /// stall_term_floor counts as done. With the min-over-pairs clearance the
  /// iterates keep trading cost against feasibility long after the feasible
  /// point has settled (the objective jumps by 10x between iterations), so
  /// Ipopt's own acceptable test rarely fires and most solves ran to
  /// max_iterations. Per term, not on the sum: once the drift is reduced
  /// 20x its term is a thousandth of the sum and still improving.
  int stall_iterations = 20;
  double stall_improvement = 0.01;
  double stall_term_floor = 1e-6;
};

/// The stall test of OptimizerOptions, one iteration at a time.
class StallTest {
 public:
  StallTest(int iterations, double improvement, double term_floor)
      : iterations_(iterations), improvement_(improvement), term_floor_(term_floor) {}
  /// Takes the cost terms of the cheapest feasible point so far (empty
  /// before the first feasible point) after an iteration; true when each
  /// term is below the floor or has improved by at most `improvement` x its
  /// value `iterations` iterations ago.
  bool stalled(const VecX& best_feasible_terms);

 private:
  int iterations_;
  double improvement_, term_floor_;
  std::vector<VecX> history_;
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
  /// Stopped by the stall test (x is then the cheapest feasible point).
  bool stalled = false;
  std::string status;          ///< Ipopt's return status in words
  int iterations = 0;
  double time = 0.0;           ///< [s] wall time
  VecX x;                      ///< the last iterate, or the cheapest feasible point (best_feasible_kept)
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
