#include "planning/plan_cost.hpp"

namespace srw {

ProjectedPlanCost projectedPlanCost(const CapturePlannerOptions& options) {
  ProjectedPlanCost cost;
  cost.wall_time = options.time_budget;
  if (options.duration > 0.0 && options.execution.period > 0.0)
    cost.execution_steps = (options.duration + options.execution.settle_time) / options.execution.period;
  return cost;
}

}  // namespace srw
