// The planner on a battery of capture targets nobody tuned it to
// (tests/support/capture_battery.hpp: generated from seed 2026, classified
// without the planner), each planned with several seeds. One benchmark
// iteration is the whole battery; the table is printed to stderr and the
// counters give the rates:
//   feasible_solved      fraction of (goal-feasible case, seed) planned and verified
//   false_unreachable    unreachable reported for a case with a posture at every handle
//   false_success        success whose executed motion is not clear or not at the grasp
//   false_grasp_in_collision  grasp_in_collision for a goal-feasible case
//   missed_unreachable   a proven-unreachable case not reported unreachable
//   missed_penetration   a penetrating handle not refused
//   median_s, p95_s      planning time per call
// SRW_BATTERY_CASES and SRW_BATTERY_SEEDS shrink it for a quick look;
// SRW_BATTERY_GENERATOR_SEED draws another battery (default 2026);
// SRW_BATTERY_ROBOT=two_arms (the reference without arm3) or light_base (its
// base's mass and inertia halved) plans for another robot than the
// reference (tests/support/robot_variants.hpp);
// SRW_BATTERY_ONLY=3,17,41 plans those cases alone (the classes and the
// generator are unchanged); SRW_BATTERY_IPOPT_PRINT=5 shows Ipopt's log;
// SRW_BATTERY_STALL_ITERATIONS and SRW_BATTERY_STALL_IMPROVEMENT override
// the optimiser's stall test (0 iterations: off).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "planning/capture_planner.hpp"
#include "tests/support/capture_battery.hpp"
#include "tests/support/reference_robot.hpp"
#include "tests/support/robot_variants.hpp"

namespace {

using namespace srw;

int environmentInt(const char* name, int fallback) {
  const char* value = std::getenv(name);
  return value ? std::atoi(value) : fallback;
}

const Model& robot() {
  static const Model model = [] {
    const char* name = std::getenv("SRW_BATTERY_ROBOT");
    const std::string variant = name ? name : "reference";
    if (variant == "reference") return testing::referenceRobot();
    if (variant == "two_arms") return testing::withoutLastArm(testing::referenceRobot());
    if (variant == "light_base") return testing::withScaledBase(testing::referenceRobot(), 0.5);
    throw std::invalid_argument("SRW_BATTERY_ROBOT: '" + variant + "' is none of reference, two_arms, light_base");
  }();
  return model;
}

struct Classified {
  testing::BatteryCase battery_case;
  testing::Feasibility feasibility;
};

const std::vector<Classified>& battery() {
  static const std::vector<Classified> cases = [] {
    const Model& model = robot();
    std::mt19937 rng(static_cast<unsigned>(environmentInt("SRW_BATTERY_GENERATOR_SEED", 2026)));
    const std::vector<testing::BatteryCase> generated = testing::captureBattery(
        model, testing::stowedState().q.segment(7, model.nj), rng, environmentInt("SRW_BATTERY_CASES", 64));
    std::vector<Classified> out;
    std::mt19937 classify_rng(7);
    for (const testing::BatteryCase& c : generated)
      out.push_back({c, testing::classifyCase(model, c, CapturePlannerOptions().margin, 48, classify_rng)});
    return out;
  }();
  return cases;
}

std::set<int> onlyCases() {
  std::set<int> only;
  const char* value = std::getenv("SRW_BATTERY_ONLY");
  if (!value) return only;
  std::stringstream list(value);
  for (std::string item; std::getline(list, item, ',');)
    if (!item.empty()) only.insert(std::stoi(item));
  return only;
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t k = std::min(values.size() - 1, static_cast<std::size_t>(p * (values.size() - 1) + 0.5));
  return values[k];
}

void BM_CaptureBattery(benchmark::State& state) {
  const Model& model = robot();
  const std::vector<Classified>& cases = battery();
  const int seeds = environmentInt("SRW_BATTERY_SEEDS", 5);
  const std::set<int> only = onlyCases();
  for (auto _ : state) {
    std::vector<double> times;
    int feasible = 0, feasible_solved = 0, false_unreachable = 0, false_success = 0, false_grasp = 0,
        missed_unreachable = 0, missed_penetration = 0, reachable_calls = 0;
    std::map<std::string, int> outcomes;
    for (std::size_t c = 0; c < cases.size(); ++c) {
      if (!only.empty() && !only.count(static_cast<int>(c))) continue;
      const Classified& k = cases[c];
      for (int seed = 1; seed <= seeds; ++seed) {
        CapturePlannerOptions options;
        options.seed = static_cast<unsigned>(seed);
        options.optimizer.print_level = environmentInt("SRW_BATTERY_IPOPT_PRINT", 0);
        options.optimizer.stall_iterations = environmentInt("SRW_BATTERY_STALL_ITERATIONS", options.optimizer.stall_iterations);
        if (const char* improvement = std::getenv("SRW_BATTERY_STALL_IMPROVEMENT"))
          options.optimizer.stall_improvement = std::atof(improvement);
        const auto began = std::chrono::steady_clock::now();
        const CapturePlan plan = planCapture(model, k.battery_case.target, k.battery_case.start, options);
        times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count());
        const std::string status = planStatusName(plan.status);
        ++outcomes[std::string(testing::feasibilityClassName(k.feasibility.klass)) + " -> " + status];
        const bool reachable = k.feasibility.klass == testing::FeasibilityClass::GoalFeasible ||
                               k.feasibility.klass == testing::FeasibilityClass::ReachableGoalUnknown;
        if (reachable) ++reachable_calls;
        if (reachable && plan.status == PlanStatus::Unreachable) ++false_unreachable;
        if (k.feasibility.klass == testing::FeasibilityClass::GoalFeasible) {
          ++feasible;
          if (plan.status == PlanStatus::Success) ++feasible_solved;
          if (plan.status == PlanStatus::GraspInCollision) ++false_grasp;
        }
        if (k.feasibility.klass == testing::FeasibilityClass::ProvenUnreachable && plan.status != PlanStatus::Unreachable)
          ++missed_unreachable;
        if (k.feasibility.klass == testing::FeasibilityClass::Penetrating && plan.status != PlanStatus::HandlePenetrates)
          ++missed_penetration;
        if (plan.status == PlanStatus::Success && !plan.execution.verified) ++false_success;
        std::fprintf(stderr, "%-3zu seed %d  %-24s %-26s %6.2f s [goals %.2f sampling %.2f optimisation %.2f (%d runs, %d it) verification %.2f] drift %.1e (straight %.1e)  %s\n",
                     c, seed, testing::feasibilityClassName(k.feasibility.klass), status.c_str(), times.back(),
                     plan.times.goals, plan.times.sampling, plan.times.optimization, plan.optimizer_runs,
                     plan.optimizer.iterations, plan.times.verification, plan.plan_figures.final_drift,
                     plan.straight_figures.final_drift,
                     seed == 1 ? (k.battery_case.description + " | " + plan.message).c_str() : plan.message.c_str());
      }
    }
    std::fprintf(stderr, "\nclass -> status (calls):\n");
    for (const auto& [key, count] : outcomes) std::fprintf(stderr, "  %-50s %d\n", key.c_str(), count);
    state.counters["cases"] = static_cast<double>(cases.size());
    state.counters["feasible_calls"] = feasible;
    state.counters["feasible_solved"] = feasible ? static_cast<double>(feasible_solved) / feasible : 0.0;
    state.counters["false_unreachable"] = false_unreachable;
    state.counters["false_success"] = false_success;
    state.counters["false_grasp_in_collision"] = false_grasp;
    state.counters["missed_unreachable"] = missed_unreachable;
    state.counters["missed_penetration"] = missed_penetration;
    state.counters["reachable_calls"] = reachable_calls;
    state.counters["median_s"] = percentile(times, 0.5);
    state.counters["p95_s"] = percentile(times, 0.95);
  }
}
// One run of the whole battery is the measurement (its counters are
// medians and p95s over the calls); repeating it would take an hour.
BENCHMARK(BM_CaptureBattery)->Iterations(1)->Repetitions(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
