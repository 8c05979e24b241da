#pragma once
/// @file
/// The sampling-based stage: a collision-free joint-space path for all arms
/// at once (OMPL, a RealVectorStateSpace of dimension nj with the planning
/// joint bounds). OMPL sees only the state space, a StateValidityChecker and
/// a MotionValidator, both wrapping a ConfigurationChecker.
///
/// Determinism. The same seed gives the same path: the state samplers
/// (allocated through the space), the planner's and the simplifier's random
/// generators are all seeded from it (OMPL's RNG::setLocalSeed), and the
/// simplification runs a fixed number of steps rather than for a time. Only
/// RRTConnect's result is promised to repeat exactly; the other planners
/// keep internal generators OMPL does not expose. Reaching the time budget
/// is the one non-repeatable event (it is reported as a failure).
#include <string>
#include <vector>

#include "planning/configuration_checker.hpp"
#include "planning/inverse_kinematics.hpp"

namespace srw {

enum class SamplingPlanner { RRTConnect, BITstar, ABITstar, AITstar, PRMstar };
/// "rrtconnect", "bitstar", "abitstar", "aitstar", "prmstar".
const char* samplingPlannerName(SamplingPlanner planner);
/// Parses a name above (case-insensitive); throws std::invalid_argument.
SamplingPlanner samplingPlannerFromName(const std::string& name);

struct SamplingPlannerOptions {
  SamplingPlanner planner = SamplingPlanner::RRTConnect;
  double time_budget = 10.0;   ///< [s] wall time for the search
  unsigned int seed = 1;       ///< > 0
  double range = 1.5;          ///< RRTConnect's longest extension [rad] (0: OMPL's default)
  int simplification_rounds = 3;
};

struct SamplingPlanResult {
  bool solved = false;          ///< OMPL found an exact solution (an approximate one is not a path to the goal)
  /// OMPL's own ompl::base::PlannerStatus, as it names it ("Exact
  /// solution", "Approximate solution", "Timeout", "Invalid start", ...);
  /// empty when OMPL did not run.
  std::string status;
  std::vector<VecX> waypoints;  ///< start ... goal (simplified)
  int raw_waypoints = 0;        ///< before simplification
  int tree_states = 0;          ///< states the planner stored (PlannerData vertices)
  double planning_time = 0.0;   ///< [s]
  double simplification_time = 0.0;  ///< [s]
  long validity_checks = 0;
  long motion_checks = 0;
};

/// Plans from `start` to `goal` (both size nj, inside the bounds, and valid).
/// Unsolved within the budget: solved = false, waypoints empty, status OMPL's
/// ("Timeout" when the budget ran out).
SamplingPlanResult planJointPath(ConfigurationChecker& checker, const JointBounds& bounds, const VecX& start,
                                 const VecX& goal, const SamplingPlannerOptions& options);

}  // namespace srw
