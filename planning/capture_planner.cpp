#include "planning/capture_planner.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "planning/capture_stages.hpp"

namespace srw {

const char* planStatusName(PlanStatus status) {
  switch (status) {
    case PlanStatus::Success: return "success";
    case PlanStatus::Unreachable: return "unreachable";
    case PlanStatus::HandlePenetrates: return "handle_penetrates";
    case PlanStatus::TargetOverlapsRobot: return "target_overlaps_robot";
    case PlanStatus::StartInCollision: return "start_in_collision";
    case PlanStatus::GraspInCollision: return "grasp_in_collision";
    case PlanStatus::NoPathWithinBudget: return "no_path_within_budget";
    case PlanStatus::OptimizerNotConverged: return "optimizer_not_converged";
    case PlanStatus::ExecutionNotVerified: return "execution_not_verified";
    case PlanStatus::DriftNotReduced: return "drift_not_reduced";
    case PlanStatus::TimeBudgetExceeded: return "time_budget_exceeded";
  }
  return "?";
}

namespace {

// The plan's copy of a trajectory's checks.
void takeVerification(CapturePlan& plan, Verification verification) {
  plan.time_scale = verification.time_scale;
  plan.pregrasp_time = verification.pregrasp_time;
  plan.plan_samples = std::move(verification.samples);
  plan.plan_clearance = std::move(verification.clearance);
  plan.execution_scenario = std::move(verification.scenario);
  plan.execution = std::move(verification.execution);
}

// Ends the plan with a stage's failure (no trajectory goes out).
void failed(CapturePlan& plan, PlanStatus status, std::string message) {
  plan.status = status;
  plan.message = std::move(message);
  plan.trajectory.reset();
  plan.fallback = false;
}

// The stages in turn, each from the set-up and the earlier results; the
// plan records them.
void runStages(CaptureSetup& setup, CapturePlan& plan) {
  const CapturePlannerOptions& options = *setup.options;
  const StartCheck start = checkStart(setup);
  plan.message = start.message;
  if (start.status != PlanStatus::Success) {
    plan.status = start.status;
    return;
  }
  // The one change to the set-up, before any stage that reads it.
  setup.planning_margin = start.planning_margin;
  const CaptureSetup& shared = setup;

  GoalSet goals = findGoals(shared);
  plan.times.goals = goals.time;
  plan.grasp_sets = goals.grasp_sets;
  if (!goals.found()) {
    plan.unreachable_arm = goals.unreachable_arm;
    plan.out_of_reach = goals.out_of_reach;
    plan.out_of_reach_angle = goals.out_of_reach_angle;
    failed(plan, goals.status, goals.message);
    return;
  }
  plan.grasp_joints = goals.grasp_joints;
  plan.pregrasp_joints = goals.pregrasp_joints;
  plan.approach_path = goals.approach_path;
  plan.grasp_combination = goals.combination;

  const SamplingResult sampling = sampleToPregrasp(shared, goals);
  plan.sampling = sampling.path;
  plan.times.sampling = sampling.path.planning_time + sampling.path.simplification_time;
  if (!sampling.found()) {
    failed(plan, sampling.status, sampling.message);
    return;
  }
  plan.sampled_path = sampling.path.waypoints;

  OptimisedTrajectory optimised = optimiseTrajectory(shared, goals, sampling);
  plan.times.sampling += optimised.resampling_time;
  plan.times.optimization = optimised.optimisation_time;
  plan.times.verification = optimised.verification_time;
  plan.optimizer = optimised.optimizer;
  plan.optimizer_runs = optimised.runs;
  plan.warm_start = optimised.warm_start;
  if (!optimised.message.empty()) plan.message = optimised.message;

  if (optimised.verified) {
    plan.trajectory = std::move(optimised.trajectory);
    takeVerification(plan, std::move(optimised.verification));
    plan.status = PlanStatus::Success;
    plan.message.clear();
  } else if (shared.deadline.expired()) {
    failed(plan, PlanStatus::TimeBudgetExceeded,
           shared.budgetMessage("the optimisation and verification (" + plan.message + ")"));
    return;
  } else if (optimised.trajectory) {
    // Planned and clear as planned, but the executor does not do it: the
    // trajectory goes out for inspection, flagged.
    plan.trajectory = std::move(optimised.trajectory);
    takeVerification(plan, std::move(optimised.verification));
    plan.status = PlanStatus::ExecutionNotVerified;
    plan.message = "the executed motion falls short: " + plan.execution.problem;
  } else {
    plan.status = PlanStatus::OptimizerNotConverged;
    plan.fallback = true;
    plan.base_mode = BaseMode::Held;
    const std::string why = optimised.runs == 0 ? std::string("the time budget ran out before the optimisation")
                                                : "Ipopt: " + optimised.optimizer.status;
    plan.message = (plan.message.empty() ? "" : plan.message + "; ") + why +
                   "; the trajectory is the sampled path, time-parameterised, base held";
    FallbackTrajectory fallback = fallbackTrajectory(shared, goals, sampling);
    plan.times.verification += fallback.verification_time;
    plan.trajectory = std::move(fallback.trajectory);
    takeVerification(plan, std::move(fallback.verification));
  }
  if (shared.deadline.expired()) {
    failed(plan, PlanStatus::TimeBudgetExceeded, shared.budgetMessage("the figures of the plan"));
    return;
  }
  const PlanFigures figures =
      planFigures(shared, goals, sampling, plan.plan_samples, plan.trajectory->duration(), plan.pregrasp_time,
                  plan.base_mode);
  plan.plan_figures = figures.plan;
  plan.sampled_figures = figures.sampled;
  plan.straight_figures = figures.straight;
  plan.straight_clearance = figures.straight_clearance;
  plan.final_tool_position_error = figures.final_tool_position_error;
  plan.final_tool_angle_error = figures.final_tool_angle_error;
  if (plan.status == PlanStatus::Success && options.base_mode == BaseMode::Free &&
      !driftReduced(options, plan.plan_figures.final_drift, plan.straight_figures.final_drift)) {
    plan.status = PlanStatus::DriftNotReduced;
    plan.message =
        "the plan's " + driftShortfall(options, plan.plan_figures.final_drift, plan.straight_figures.final_drift);
  }
}

}  // namespace

CapturePlan planCapture(const Model& model, const CaptureTarget& target, const RobotState& start,
                        const CapturePlannerOptions& options) {
  CaptureSetup setup = captureSetup(model, target, start, options);
  CapturePlan plan;
  plan.R_IB0 = setup.placement.R_IB;
  plan.c_I = setup.placement.c_I;
  plan.start_joints = setup.start_joints;
  plan.base_mode = options.base_mode;
  runStages(setup, plan);
  plan.times.total = setup.deadline.elapsed();
  return plan;
}

JointTrajectory planTrajectory(const Model& model, const CapturePlan& plan) {
  return samplesTrajectory(model, plan.plan_samples, plan.base_mode, plan.R_IB0);
}

}  // namespace srw
