#include "planning/sampling_planner.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <limits>
#include <stdexcept>

#include <ompl/base/PlannerData.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

namespace srw {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

VecX toVector(const ob::State* state, int dimension) {
  const double* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
  return Eigen::Map<const VecX>(values, dimension);
}

void fromVector(const VecX& v, ob::State* state) {
  double* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
  for (int i = 0; i < v.size(); ++i) values[i] = v[i];
}

class Validity : public ob::StateValidityChecker {
 public:
  Validity(const ob::SpaceInformationPtr& si, ConfigurationChecker* checker)
      : ob::StateValidityChecker(si), checker_(checker) {}
  bool isValid(const ob::State* state) const override {
    return checker_->isValid(toVector(state, checker_->dimension()));
  }

 private:
  ConfigurationChecker* checker_;
};

class Motion : public ob::MotionValidator {
 public:
  Motion(const ob::SpaceInformationPtr& si, ConfigurationChecker* checker)
      : ob::MotionValidator(si), checker_(checker) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const int n = checker_->dimension();
    const bool ok = checker_->isValid(toVector(s2, n)) && checker_->isMotionValid(toVector(s1, n), toVector(s2, n));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

  // The last valid state is found by bisection on the continuous check (the
  // planners that ask for it use it to keep partial extensions).
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    const int n = checker_->dimension();
    const VecX from = toVector(s1, n), to = toVector(s2, n);
    double good = 0.0, bad = 1.0;
    for (int i = 0; i < 8; ++i) {
      const double mid = 0.5 * (good + bad);
      const VecX q = from + mid * (to - from);
      if (checker_->isValid(q) && checker_->isMotionValid(from, q))
        good = mid;
      else
        bad = mid;
    }
    if (last_valid.first) fromVector(from + good * (to - from), last_valid.first);
    last_valid.second = good;
    return false;
  }

 private:
  ConfigurationChecker* checker_;
};

// Samplers and planners with their generators seeded from the plan's seed.
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class SeededRRTConnect : public og::RRTConnect {
 public:
  SeededRRTConnect(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : og::RRTConnect(si) {
    rng_.setLocalSeed(seed);
  }
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

// Seeds must be non-zero for OMPL; a fixed odd multiplier spreads them.
std::uint_fast32_t derivedSeed(unsigned int seed, unsigned int stream) {
  const std::uint64_t mixed = (static_cast<std::uint64_t>(seed) * 2654435761ULL + stream * 40503ULL + 1ULL);
  return static_cast<std::uint_fast32_t>(mixed % 4294967291ULL) | 1U;
}

}  // namespace

const char* samplingPlannerName(SamplingPlanner planner) {
  switch (planner) {
    case SamplingPlanner::RRTConnect: return "rrtconnect";
    case SamplingPlanner::BITstar: return "bitstar";
    case SamplingPlanner::ABITstar: return "abitstar";
    case SamplingPlanner::AITstar: return "aitstar";
    case SamplingPlanner::PRMstar: return "prmstar";
  }
  return "?";
}

SamplingPlanner samplingPlannerFromName(const std::string& name) {
  std::string lower = name;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  for (SamplingPlanner p : {SamplingPlanner::RRTConnect, SamplingPlanner::BITstar, SamplingPlanner::ABITstar,
                            SamplingPlanner::AITstar, SamplingPlanner::PRMstar})
    if (lower == samplingPlannerName(p)) return p;
  throw std::invalid_argument("unknown planner '" + name + "' (expected rrtconnect, bitstar, abitstar, aitstar, prmstar)");
}

SamplingPlanResult planJointPath(ConfigurationChecker& checker, const JointBounds& bounds, const VecX& start,
                                 const VecX& goal, const SamplingPlannerOptions& options) {
  if (options.seed == 0) throw std::invalid_argument("planJointPath: the seed must be positive");
  if (!(options.time_budget > 0.0)) throw std::invalid_argument("planJointPath: the time budget must be positive");
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const int n = checker.dimension();
  const long validity_before = checker.validity_checks, motion_before = checker.motion_checks;

  auto space = std::make_shared<ob::RealVectorStateSpace>(n);
  ob::RealVectorBounds space_bounds(n);
  for (int i = 0; i < n; ++i) {
    space_bounds.setLow(i, bounds.lower[i]);
    space_bounds.setHigh(i, bounds.upper[i]);
  }
  space->setBounds(space_bounds);
  unsigned int stream = 0;
  space->setStateSamplerAllocator([seed = options.seed, &stream](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler>(s, derivedSeed(seed, ++stream));
  });

  og::SimpleSetup setup(space);
  const ob::SpaceInformationPtr si = setup.getSpaceInformation();
  setup.setStateValidityChecker(std::make_shared<Validity>(si, &checker));
  si->setMotionValidator(std::make_shared<Motion>(si, &checker));

  ob::ScopedState<> start_state(space), goal_state(space);
  fromVector(start, start_state.get());
  fromVector(goal, goal_state.get());
  setup.setStartAndGoalStates(start_state, goal_state);

  // The asymptotically optimal planners stop at their first solution: the
  // optimiser, not the sampler, shapes the final motion.
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
  setup.setOptimizationObjective(objective);

  const std::uint_fast32_t planner_seed = derivedSeed(options.seed, 1000);
  switch (options.planner) {
    case SamplingPlanner::RRTConnect: {
      auto planner = std::make_shared<SeededRRTConnect>(si, planner_seed);
      if (options.range > 0.0) planner->setRange(options.range);
      setup.setPlanner(planner);
      break;
    }
    case SamplingPlanner::BITstar: setup.setPlanner(std::make_shared<og::BITstar>(si)); break;
    case SamplingPlanner::ABITstar: setup.setPlanner(std::make_shared<og::ABITstar>(si)); break;
    case SamplingPlanner::AITstar: setup.setPlanner(std::make_shared<og::AITstar>(si)); break;
    case SamplingPlanner::PRMstar: setup.setPlanner(std::make_shared<og::PRMstar>(si)); break;
  }
  setup.setup();

  SamplingPlanResult result;
  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus status = setup.solve(ob::timedPlannerTerminationCondition(options.time_budget));
  const auto t1 = std::chrono::steady_clock::now();
  result.planning_time = std::chrono::duration<double>(t1 - t0).count();
  result.status = status.asString();
  {
    ob::PlannerData data(si);
    setup.getPlanner()->getPlannerData(data);
    result.tree_states = static_cast<int>(data.numVertices());
  }
  result.solved = status == ob::PlannerStatus::EXACT_SOLUTION && setup.haveExactSolutionPath();
  if (result.solved) {
    og::PathGeometric path = setup.getSolutionPath();
    result.raw_waypoints = static_cast<int>(path.getStateCount());
    SeededSimplifier simplifier(si, derivedSeed(options.seed, 2000));
    for (int round = 0; round < options.simplification_rounds; ++round) {
      const std::size_t before = path.getStateCount();
      simplifier.reduceVertices(path);
      simplifier.shortcutPath(path);
      simplifier.collapseCloseVertices(path);
      if (round > 0 && path.getStateCount() == before) break;
    }
    simplifier.reduceVertices(path, 0, 0, 1.0);
    for (std::size_t i = 0; i < path.getStateCount(); ++i) result.waypoints.push_back(toVector(path.getState(i), n));
    // The ends are the given configurations exactly.
    result.waypoints.front() = start;
    result.waypoints.back() = goal;
    result.simplification_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  }
  result.validity_checks = checker.validity_checks - validity_before;
  result.motion_checks = checker.motion_checks - motion_before;
  return result;
}

}  // namespace srw
