// The planner on the first cases of the battery nobody tuned it to
// (tests/support/capture_battery.hpp, generator seed 2026: the cases the
// battery benchmark starts with), each classified without the planner, and
// the planner's answer held to that class on two seeds:
// - goal feasible (an independent IK reached every handle and a combination
//   of those postures is clear): success on both seeds, verified on the
//   executed motion (clear, tools within 1 mm and 0.1 deg);
// - penetrating (the tool's capsule at the grasp frame is inside the cube
//   by the closed-form distance): handle_penetrates;
// - proven unreachable (the chain is too short even with the base's
//   largest recoil): unreachable, with a distance that is at least the
//   proof's lower bound and the same on both seeds (to 1 mm);
// - any other class: whatever the status, never a success that the
//   executed motion does not bear out.
// Every case: the same status on both seeds, and an unreachable distance
// that does not depend on the seed.
// The whole battery (64 cases, 5 seeds) is `make bench`'s
// bench_capture_battery.
#include <gtest/gtest.h>

#include <random>
#include <regex>
#include <string>

#include "planning/capture_planner.hpp"
#include "tests/support/capture_battery.hpp"
#include "tests/support/reference_robot.hpp"
#include "tests/support/robot_variants.hpp"
#include "tests/support/wall_time.hpp"

namespace srw {
namespace {

constexpr int kCases = 16;

TEST(CaptureBattery, FirstCasesAgreeWithTheirIndependentClassOnTwoSeeds) {
  const Model& model = testing::referenceRobot();
  std::mt19937 rng(2026);
  const std::vector<testing::BatteryCase> cases =
      testing::captureBattery(model, testing::stowedState().q.tail(model.nj), rng, kCases);
  int feasible = 0, checked = 0;
  for (int c = 0; c < kCases; ++c) {
    const testing::BatteryCase& bc = cases[c];
    std::mt19937 classify_rng(7 + c);  // per case: the class does not depend on the others
    const testing::Feasibility feasibility =
        testing::classifyCase(model, bc, CapturePlannerOptions().margin, 24, classify_rng);
    std::vector<CapturePlan> plans;
    for (unsigned seed : {1u, 2u}) {
      CapturePlannerOptions options;
      options.seed = seed;
      options.threads = seed == 1 ? 2 : 1;  // neither may change the outcome or its message
      options.time_budget = testing::wallTimeBudget(120.0);  // not what is tested here: a loaded machine must not turn it into a status
      plans.push_back(planCapture(model, bc.target, bc.start, options));
    }
    for (std::size_t s = 0; s < plans.size(); ++s) {
      const CapturePlan& plan = plans[s];
      SCOPED_TRACE(bc.description + " [" + testing::feasibilityClassName(feasibility.klass) + "], seed " +
                   std::to_string(s + 1) + ": " + planStatusName(plan.status) + ": " + plan.message);
      if (plan.status == PlanStatus::Success) {
        EXPECT_TRUE(plan.execution.verified);
        EXPECT_LE(plan.execution.final_position_error, 1e-3);
        EXPECT_LE(plan.execution.final_angle_error, 0.1 * 3.14159265358979323846 / 180.0);
      }
      switch (feasibility.klass) {
        case testing::FeasibilityClass::GoalFeasible:
          EXPECT_EQ(plan.status, PlanStatus::Success);
          break;
        case testing::FeasibilityClass::Penetrating:
          EXPECT_EQ(plan.status, PlanStatus::HandlePenetrates);
          break;
        case testing::FeasibilityClass::ProvenUnreachable:
          EXPECT_EQ(plan.status, PlanStatus::Unreachable);
          // The planner names the first arm it finds out of reach, which
          // may be another than the one of the proof.
          if (plan.unreachable_arm == feasibility.arm) {
            EXPECT_GE(plan.out_of_reach, feasibility.unreachable_lower_bound - 1e-3);
          }
          break;
        default:  // reachable or undetermined: any status, a success verified (above)
          break;
      }
    }
    EXPECT_EQ(plans[0].status, plans[1].status) << bc.description << ": the seed changed the outcome";
    // A status before the sampling stage is a fact about the target: so is
    // its message (which arm, which pair, how far), whatever the seed and
    // the thread count; and a grasp_in_collision names an arm or a pair.
    const PlanStatus goal_status = plans[0].status;
    if (goal_status == PlanStatus::Unreachable || goal_status == PlanStatus::HandlePenetrates ||
        goal_status == PlanStatus::GraspInCollision) {
      EXPECT_EQ(plans[0].message, plans[1].message) << bc.description;
    }
    if (goal_status == PlanStatus::GraspInCollision) {
      EXPECT_TRUE(std::regex_search(plans[0].message, std::regex("arm[0-9]"))) << plans[0].message;
    }
    // An unreachable position is a least distance over all postures: never
    // more than one an independent search attains (random samples refined
    // by Newton steps on core's kinematics).
    if (plans[0].status == PlanStatus::Unreachable && plans[0].out_of_reach > 0.0) {
      const CapturePlan& plan = plans[0];
      for (const Handle& h : bc.target.handles) {
        if (h.arm != plan.unreachable_arm) continue;
        std::mt19937 search_rng(11 + c);
        const double attained = testing::leastToolDistance(model, h.arm, bc.target.graspPose(h).translation(),
                                                           bc.start.q, 2000, 20, search_rng);
        EXPECT_LE(plan.out_of_reach, attained + 1e-3) << bc.description;
      }
    }
    if (plans[0].status == PlanStatus::Unreachable && plans[1].status == PlanStatus::Unreachable) {
      EXPECT_NEAR(plans[0].out_of_reach, plans[1].out_of_reach, 1e-3) << bc.description;
      EXPECT_NEAR(plans[0].out_of_reach_angle, plans[1].out_of_reach_angle, 1e-3) << bc.description;
    }
    feasible += feasibility.klass == testing::FeasibilityClass::GoalFeasible;
    ++checked;
  }
  EXPECT_EQ(checked, kCases);
  EXPECT_GE(feasible, 2) << "the subset must hold goal-feasible cases, or it proves nothing about success";
}

// One case of a battery, the class the independent classifier gives it
// (48 restarts, its own generator) and the plan of planner seed `seed`: the
// cases below are ones the planner once failed, each for a reason of its own.
struct PlannedCase {
  testing::BatteryCase battery_case;
  testing::FeasibilityClass klass;
  CapturePlannerOptions options;
  CapturePlan plan;
};

PlannedCase planBatteryCase(const Model& model, unsigned generator_seed, int index, unsigned seed) {
  std::mt19937 rng(generator_seed);
  PlannedCase out;
  out.battery_case =
      testing::captureBattery(model, testing::stowedState().q.segment(7, model.nj), rng, index + 1)[index];
  std::mt19937 classify_rng(7);
  out.klass = testing::classifyCase(model, out.battery_case, CapturePlannerOptions().margin, 48, classify_rng).klass;
  out.options.seed = seed;
  out.options.time_budget = testing::wallTimeBudget(120.0);
  out.plan = planCapture(model, out.battery_case.target, out.battery_case.start, out.options);
  return out;
}

std::string describe(const PlannedCase& c) {
  return c.battery_case.description + " [" + testing::feasibilityClassName(c.klass) + "]: " +
         planStatusName(c.plan.status) + ": " + c.plan.message;
}

// What every case below ends in: `success`, verified on the executed motion,
// which is clear of the margin and ends at the grasp (1 mm).
void expectVerifiedSuccess(const PlannedCase& c) {
  EXPECT_EQ(c.plan.status, PlanStatus::Success);
  EXPECT_TRUE(c.plan.execution.verified);
  EXPECT_TRUE(c.plan.execution.clearance.clear) << c.plan.execution.clearance.violation;
  EXPECT_LE(c.plan.final_tool_position_error, 1e-3);
}

// Case 31 of the battery drawn from generator seed 4242 (a cube turned by
// roll 45 deg, handles on three faces): the first optimum is clear at every
// grid point, but between two of them, a second apart, arm1's wrist sweeps
// 2.5 cm into the target's edge. Rows at that instant alone let the next
// optimum pass through beside it (how the planner failed this case on every
// seed); the grid must be refined around it, and the plan verified.
TEST(CaptureBattery, MotionThatSweepsThroughTheTargetBetweenGridPointsIsReplanned) {
  const PlannedCase c = planBatteryCase(testing::referenceRobot(), 4242, 31, 1);
  SCOPED_TRACE(describe(c));
  ASSERT_EQ(c.klass, testing::FeasibilityClass::GoalFeasible);
  EXPECT_GE(c.plan.optimizer_runs, 2) << "the first optimum no longer sweeps through: the case tests nothing";
  expectVerifiedSuccess(c);
}

// Case 48 of the battery drawn from generator seed 31337, planner seed 1:
// the first optimum is verified, but Ipopt stops at its iteration limit
// with the final drift 1/20.6 of straight interpolation's, short of 1/20
// (drift_not_reduced, though the other four seeds succeed). A verified plan
// whose drift is not yet reduced is optimised again from its point.
TEST(CaptureBattery, VerifiedPlanWhoseDriftIsNotYetReducedIsOptimisedFurther) {
  const PlannedCase c = planBatteryCase(testing::referenceRobot(), 31337, 48, 1);
  SCOPED_TRACE(describe(c));
  ASSERT_EQ(c.klass, testing::FeasibilityClass::GoalFeasible);
  EXPECT_GE(c.plan.optimizer_runs, 2) << "the first optimum is reduced enough now: the case tests nothing";
  ASSERT_EQ(c.plan.status, PlanStatus::Success);
  EXPECT_TRUE(c.plan.execution.verified);
  EXPECT_LE(c.plan.plan_figures.final_drift, c.options.drift_reduction * c.plan.straight_figures.final_drift);
}

// Another robot (the reference without arm3), case 62 of its battery from
// generator seed 2026, planner seed 1: both handles on the face toward the
// robot, the pre-grasp postures 2.2 cm apart. The warm start (a spline
// fitted through the corner at the pre-grasp) is 2 cm off the pre-grasp and
// clearer there than the pre-grasp can be; the clearance bounds relaxed to
// the warm start's values made every warm start infeasible
// (optimizer_not_converged on seeds 1 and 2 of 5). From the pre-grasp on the
// bounds now also admit the pre-grasp and approach postures themselves.
TEST(CaptureBattery, PreGraspPosturesCloserThanTheWarmStartStayFeasible) {
  const Model two_arms = testing::withoutLastArm(testing::referenceRobot());
  const PlannedCase c = planBatteryCase(two_arms, 2026, 62, 1);
  SCOPED_TRACE(describe(c));
  ASSERT_EQ(c.klass, testing::FeasibilityClass::GoalFeasible);
  expectVerifiedSuccess(c);
}

// The reference with its base's mass and inertia halved, case 63 of its
// battery from generator seed 2026 (arm1 at the edge of its reach): with
// every arm at its handle the lighter base recoils so far that arm1's tool
// stays 0.45 mm short in each of the best-scored combinations
// (grasp_in_collision on every seed, though the classifier finds a clear
// goal). The other arms' postures, chosen for where their centre of mass
// puts the base, let arm1 reach.
TEST(CaptureBattery, OtherArmsPosturesChosenForTheBaseTheyPlaceLetAShortArmReach) {
  const Model light_base = testing::withScaledBase(testing::referenceRobot(), 0.5);
  const PlannedCase c = planBatteryCase(light_base, 2026, 63, 1);
  SCOPED_TRACE(describe(c));
  ASSERT_EQ(c.klass, testing::FeasibilityClass::GoalFeasible);
  expectVerifiedSuccess(c);
}

// The two-arm robot again, case 24 of its battery from generator seed 4242
// (a cube turned by rpy 15/-17/22 deg, handles on its +y face and -z edge):
// the motion must pass close beside postures it is pinned to, and each
// re-solve ends a few hundredths of a millimetre inside the verification
// margin at another place; the fifth run plans it. With the rows at the
// extra instants kept at the full margin there, every seed ended as
// optimizer_not_converged.
TEST(CaptureBattery, MotionPinnedCloseIsReplannedUntilItsExecutionIsClear) {
  const Model two_arms = testing::withoutLastArm(testing::referenceRobot());
  const PlannedCase c = planBatteryCase(two_arms, 4242, 24, 1);
  SCOPED_TRACE(describe(c));
  ASSERT_EQ(c.klass, testing::FeasibilityClass::GoalFeasible);
  EXPECT_GE(c.plan.optimizer_runs, 4) << "fewer runs plan it now: the case tests nothing";
  expectVerifiedSuccess(c);
}

// Case 53 of the two-arm battery from generator seed 2026: the rows hold the
// motion at their floor beside the target, and the motion checked comes out
// 0.12 mm inside the verification margin (the rows see the drift collocated
// and interpolated, the check the motion itself). Unless each failed check
// raises the floor, every re-solve lands there again (optimizer_not_converged
// on every seed).
TEST(CaptureBattery, RowsHeldAtTheirFloorGetMoreRoomAfterEachFailedCheck) {
  const Model two_arms = testing::withoutLastArm(testing::referenceRobot());
  const PlannedCase c = planBatteryCase(two_arms, 2026, 53, 1);
  SCOPED_TRACE(describe(c));
  ASSERT_EQ(c.klass, testing::FeasibilityClass::GoalFeasible);
  EXPECT_GE(c.plan.optimizer_runs, 2) << "the first optimum is clear now: the case tests nothing";
  expectVerifiedSuccess(c);
}

// The light base again, case 8 of its battery from generator seed 31337
// (arm2 and arm3 both at handles on the -x face): with every arm at once
// the base recoils so far that the combined solve moves arm2 and arm3 into
// each other (7.9 mm apart) in each of the best-scored combinations, and in
// those the recoil ranking gave (grasp_in_collision on every seed, though the
// classifier finds a clear goal). Each arm's set enumerated again with the
// others where the combined solve put them places the base where the
// combination will.
TEST(CaptureBattery, SetsEnumeratedWithTheOtherArmsPlacedFindAGoalTheRecoilHid) {
  const Model light_base = testing::withScaledBase(testing::referenceRobot(), 0.5);
  const PlannedCase c = planBatteryCase(light_base, 31337, 8, 1);
  SCOPED_TRACE(describe(c));
  ASSERT_EQ(c.klass, testing::FeasibilityClass::GoalFeasible);
  expectVerifiedSuccess(c);
}

// The two-arm robot, case 4 of its battery from generator seed 777 (a cube
// turned by roll 45 deg, handles on its +y and -x faces): the optimum presses
// against the clearance rows at many places, and between grid points its
// motion sags a few hundredths of a millimetre inside the verification
// margin. Grid intervals refined only where a checked motion came within the
// verification margin plus a resolution let each re-solve sag at another
// pair (arm1's wrist and the target, the base, arm2's wrist), and all five
// runs failed on every seed (optimizer_not_converged); refined wherever it
// came within the NLP margin, the next optimum has rows where it would sag.
TEST(CaptureBattery, GridRefinedWhereverTheMotionComesWithinTheNlpMarginStopsTheSag) {
  const Model two_arms = testing::withoutLastArm(testing::referenceRobot());
  const PlannedCase c = planBatteryCase(two_arms, 777, 4, 1);
  SCOPED_TRACE(describe(c));
  ASSERT_EQ(c.klass, testing::FeasibilityClass::GoalFeasible);
  EXPECT_GE(c.plan.optimizer_runs, 2) << "the first optimum is clear now: the case tests nothing";
  expectVerifiedSuccess(c);
}

}  // namespace
}  // namespace srw
