#pragma once
/// @file
/// The stages of the capture pipeline (capture_planner.hpp), each callable
/// on its own: a function of the fixed set-up and the earlier stages'
/// results (all by const reference) returning its own result type. No stage
/// changes another's state; planCapture composes them into a CapturePlan.
///
///   CaptureSetup setup = captureSetup(...)          inputs checked, limits, collision models
///   StartCheck start = checkStart(setup)            may lower the planning margin
///   setup.planning_margin = start.planning_margin   (the one change, before any stage runs)
///   GoalSet goals = findGoals(setup)                handles, grasp sets, combination, approach
///   SamplingResult path = sampleToPregrasp(setup, goals)
///   OptimisedTrajectory opt = optimiseTrajectory(setup, goals, path)
///     (its retry loop calls checkPlannedClearance and verifyExecution)
///   FallbackTrajectory (no optimised trajectory), PlanFigures
///
/// The deadline is one object in the set-up, started with it; every stage
/// polls it (the stage functions are const: polling does not change it).
#include <algorithm>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planning/capture_planner.hpp"
#include "planning/trajectory_problem.hpp"

namespace srw {

/// Everything fixed about one capture, computed once and shared by the
/// stages.
struct CaptureSetup {
  const Model* model = nullptr;
  const CaptureTarget* target = nullptr;
  const CapturePlannerOptions* options = nullptr;
  /// The whole call's, started when the set-up is made: every stage polls it.
  Deadline deadline;
  JointBounds bounds;
  VecX rate_limit, acceleration_limit, torque_limit;  ///< per joint [rad/s], [rad/s^2], [N m]
  VecX start_q;       ///< the start configuration (quaternion normalised), size nq
  VecX start_joints;  ///< its joints, size nj
  BasePlacement placement;  ///< start attitude R_IB and system centre of mass c_I (fixed: zero momentum)
  std::unique_ptr<const CollisionModel> full;   ///< robot and target, every pair
  std::unique_ptr<const CollisionModel> grasp;  ///< the tools may touch the target
  std::vector<std::optional<Eigen::Isometry3d>> grasp_goals;  ///< per arm, in I (none: no handle)
  std::vector<ArmGoal> goals;  ///< grasp and pre-grasp frames of the arms with a handle
  /// [m] margin + resolution, lowered by checkStart when the start is closer
  /// than that (set once by the composer, before the goal stage).
  double planning_margin = 0.0;

  /// The final trajectory is verified at the margin itself: at or above it
  /// at every sample, and (the continuous check's guarantee) at or above it
  /// less the resolution between samples. Goals and sampled paths are
  /// checked at margin + resolution, so that their straight segments keep
  /// the margin.
  double verificationMargin() const;
  /// "the time budget (20 s) ran out in <stage>".
  std::string budgetMessage(const std::string& stage) const;
  void progress(const std::string& message) const;
};

/// Checks the inputs (std::invalid_argument on misuse: a start not at rest,
/// outside the bounds, bad options) and computes the set-up; starts the
/// deadline. planning_margin = margin + resolution.
CaptureSetup captureSetup(const Model& model, const CaptureTarget& target, const RobotState& start,
                          const CapturePlannerOptions& options);

/// The start state against the target and itself.
struct StartCheck {
  PlanStatus status = PlanStatus::Success;  ///< Success, TargetOverlapsRobot or StartInCollision
  std::string message;  ///< also on Success when the margin was lowered
  double planning_margin = 0.0;  ///< the set-up's, or lowered to the start's clearance less the resolution
  double start_clearance = std::numeric_limits<double>::infinity();  ///< [m] when below the margin
};
StartCheck checkStart(const CaptureSetup& setup);

/// The goal stage: handles that penetrate, the arms' grasp sets, the best
/// clear combination, the combined grasp joints and the straight approach.
struct GoalSet {
  /// Success, HandlePenetrates, Unreachable, GraspInCollision or
  /// TimeBudgetExceeded.
  PlanStatus status = PlanStatus::Success;
  std::string message;
  int unreachable_arm = -1;         ///< the arm a failure names
  double out_of_reach = 0.0;        ///< [m]
  double out_of_reach_angle = 0.0;  ///< [rad]
  std::vector<ArmGraspSet> grasp_sets;  ///< per arm (empty before the enumeration ran)
  GraspCombination combination;         ///< the postures the goal came from
  VecX grasp_joints, pregrasp_joints;   ///< size nj (Success)
  std::vector<VecX> approach_path;      ///< pre-grasp -> grasp
  double time = 0.0;                    ///< [s] wall time of the search (not of the handle check)
  bool found() const { return status == PlanStatus::Success; }
};
GoalSet findGoals(const CaptureSetup& setup);

/// The sampling stage: OMPL from the start to the pre-grasp.
struct SamplingResult {
  PlanStatus status = PlanStatus::Success;  ///< Success, NoPathWithinBudget or TimeBudgetExceeded
  std::string message;
  double time_budget = 0.0;  ///< [s] given to OMPL (half of what was left)
  SamplingPlanResult path;   ///< OMPL's own status name in path.status
  bool found() const { return status == PlanStatus::Success; }
};
SamplingResult sampleToPregrasp(const CaptureSetup& setup, const GoalSet& goals);

/// A trajectory's checks: the planned motion's clearance (sampled and
/// continuous, at the base pose the motion produces) and, when that is
/// clear, the executor's run of it.
struct Verification {
  double time_scale = 1.0;     ///< the slow-down applied to the optimised path
  double pregrasp_time = 0.0;  ///< [s] in the scaled trajectory
  TrajectorySamples samples;   ///< of the scaled trajectory
  ClearanceFigures clearance;  ///< of the planned motion
  Scenario scenario;           ///< the executor's run (when execution.run or for the fallback)
  ExecutionCheck execution;    ///< what the executed motion did (execution.run: the check completed)
};

/// The planned motion of `trajectory` (already time-scaled) in `mode`:
/// its samples and clearance figures against the verification margin.
Verification checkPlannedClearance(const CaptureSetup& setup, const JointPath& trajectory, BaseMode mode,
                                   double time_scale, double pregrasp_time);

/// The executor's run of a verification's samples (the scenario of
/// execute.yaml) and the executed motion checked (execution_check.hpp).
/// Empty when the deadline passed inside the run.
struct ExecutedMotion {
  Scenario scenario;
  ExecutionCheck check;
};
std::optional<ExecutedMotion> verifyExecution(const CaptureSetup& setup, const TrajectorySamples& samples,
                                             double pregrasp_time);

/// The optimisation stage: Ipopt from the warm starts in turn, each result
/// time-scaled and verified, re-optimised at most twice when it falls short
/// of the margin (optimiseTrajectory's retry loop).
struct OptimisedTrajectory {
  /// The verified trajectory, or (not verified) the last one the executor
  /// ran, or null when no optimised trajectory reached the executor.
  std::unique_ptr<JointPath> trajectory;
  bool verified = false;
  Verification verification;  ///< of `trajectory`
  OptimizerResult optimizer;  ///< the last run's
  int runs = 0;               ///< Ipopt solves
  int warm_start = -1;        ///< of the last run, in the order tried (CapturePlan::warm_start); -1 none ran
  std::string message;        ///< why the last run did not verify (empty: none failed)
  double optimisation_time = 0.0;  ///< [s] wall time, the verification's excluded
  double verification_time = 0.0;  ///< [s] wall time of the checks inside the loop
  double resampling_time = 0.0;    ///< [s] OMPL's, for the other sampled paths
};
OptimisedTrajectory optimiseTrajectory(const CaptureSetup& setup, const GoalSet& goals,
                                       const SamplingResult& sampling);

/// No optimised trajectory: the sampled path and the approach, traversed
/// rest-to-rest within the limits, with the base held (the path was checked
/// at the start attitude); its planned clearance and the execution scenario
/// (not run).
struct FallbackTrajectory {
  std::unique_ptr<JointPath> trajectory;
  Verification verification;
  double verification_time = 0.0;  ///< [s]
};
FallbackTrajectory fallbackTrajectory(const CaptureSetup& setup, const GoalSet& goals,
                                      const SamplingResult& sampling);

/// Figures of a trajectory: of the plan, of the sampled path alone and of
/// straight joint-space interpolation between the same end configurations;
/// the predicted tool errors at the end. `samples` are the trajectory's (of
/// duration `duration` [s], pre-grasp at `pregrasp_time` [s]).
struct PlanFigures {
  TrajectoryFigures plan, sampled, straight;
  ClearanceFigures straight_clearance;
  double final_tool_position_error = 0.0;  ///< worst arm [m]
  double final_tool_angle_error = 0.0;     ///< worst arm [rad]
};
PlanFigures planFigures(const CaptureSetup& setup, const GoalSet& goals, const SamplingResult& sampling,
                        const TrajectorySamples& samples, double duration, double pregrasp_time, BaseMode mode);

/// Straight joint-space interpolation from the start to `end_joints` over
/// `duration` [s], sampled in `mode` (what a plan's drift is measured
/// against).
TrajectorySamples straightSamples(const CaptureSetup& setup, const VecX& end_joints, double duration, BaseMode mode);

/// Free base: a plan's final drift is reduced enough when it is at most
/// `drift_reduction` times straight interpolation's, or below `drift_floor`
/// [rad].
inline bool driftReduced(const CapturePlannerOptions& options, double plan_drift, double straight_drift) {
  return plan_drift <= std::max(options.drift_reduction * straight_drift, options.drift_floor);
}
/// "final drift D rad is not 1/20 of straight interpolation's S rad".
std::string driftShortfall(const CapturePlannerOptions& options, double plan_drift, double straight_drift);

/// The control format's trajectory of samples (planTrajectory's, without a
/// plan): base attitude reference from the samples (free) or R_IB0 (held).
JointTrajectory samplesTrajectory(const Model& model, const TrajectorySamples& samples, BaseMode mode,
                                  const Mat3& R_IB0);

}  // namespace srw
