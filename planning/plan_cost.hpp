#pragma once
/// @file
/// What a capture plan will cost, from its options alone, before any work:
/// the apps refuse options whose cost is unreasonable (srplan's
/// --allow-long-run runs them anyway), as srexec refuses a scenario by its
/// projected step count (control/simulation.hpp projectedCost).
#include "planning/capture_planner.hpp"

namespace srw {

struct ProjectedPlanCost {
  /// [s] wall time the sampling and optimisation stages may take
  /// (options.time_budget). A cap for RRT-Connect, which stops at its first
  /// path; the asymptotically optimal planners (BIT*, ABIT*, AIT*, PRM*)
  /// spend their whole share of it.
  double wall_time = 0.0;
  /// Integration steps of the execution check (execution_check.hpp) of a
  /// trajectory of options.duration: (duration + settle time) / period at
  /// the execution controller's period (also its RK4 step). A lower bound:
  /// the time scaling after the optimisation may lengthen the trajectory.
  /// 0 when the duration comes from the path (options.duration == 0: the
  /// rate limits give seconds to minutes).
  double execution_steps = 0.0;
};

/// The projected cost of planCapture(model, target, start, options).
ProjectedPlanCost projectedPlanCost(const CapturePlannerOptions& options);

}  // namespace srw
