#pragma once
/// @file
/// The capture pipeline: from a target (pose, box, handles) and a start
/// state at rest to a collision-free joint trajectory that puts every tool
/// on its handle and disturbs the base as little as the redundancy allows.
///
/// Stages.
/// 1. Goals: inverse kinematics of every grasp frame (several seeded
///    restarts; the base placed by the centre of mass with the start
///    attitude), the best posture along each arm's self-motion (clearance,
///    manipulability, distance from the joint bounds), then the straight
///    approach computed backwards from the grasp to the pre-grasp (all tools
///    on their approach lines at once). Goals must be clear by the margin
///    (the tool may touch its target only after the pre-grasp).
/// 2. Sampling: OMPL in the joint space of all arms, start -> pre-grasp.
/// 3. Optimisation: Ipopt on the B-spline trajectory (trajectory_problem.hpp),
///    warm-started from the sampled path and the approach, then slowed down
///    (time scaling) until every joint torque (and, held, the base torque)
///    is within its limit times a safety factor.
/// 4. Verification: the final trajectory's clearance by the continuous
///    motion check at the base pose the motion produces, then the
///    executor's run of it; a motion that falls short of the margin is
///    optimised again (at most twice per warm start) with clearance rows
///    where it came closest and, executed, the margin raised by the
///    shortfall.
///
/// Each stage is a function of one fixed set-up and the earlier stages'
/// results, returning its own result type (capture_stages.hpp: StartCheck,
/// GoalSet, SamplingResult, OptimisedTrajectory, Verification); planCapture
/// composes them and records them in the CapturePlan.
///
/// Base modes: `free` (the default: the base is left alone, no attitude
/// control during the capture, so nothing is spent and the plan's own
/// redundancy keeps the attitude; the trajectory carries the predicted
/// attitude as the executor's reference) and `held` (the attitude
/// controller holds the start attitude; the plan minimises the torque that
/// needs). Free is the default because the reactionless redundancy of three
/// 7-joint arms can make the drift negligible, and an uncontrolled base
/// needs no actuator effort or momentum storage at the moment of contact.
///
/// Outcomes are statuses, never exceptions (exceptions are for misuse: a
/// start not at rest, inconsistent options).
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/joint_trajectory.hpp"
#include "core/state_file.hpp"
#include "planning/capture_target.hpp"
#include "planning/execution_check.hpp"
#include "planning/grasp_set.hpp"
#include "planning/sampling_planner.hpp"
#include "planning/trajectory_figures.hpp"
#include "planning/trajectory_optimizer.hpp"

namespace srw {

enum class PlanStatus {
  Success,
  Unreachable,             ///< no posture of an arm attains its handle's frame (position or orientation, by how much)
  HandlePenetrates,        ///< a handle puts its tool inside the target or the base at the grasp
  TargetOverlapsRobot,     ///< the target intersects the robot in the start state
  StartInCollision,        ///< the start state collides with itself
  GraspInCollision,        ///< reachable, but no goal posture is clear by the margin
  NoPathWithinBudget,      ///< the sampling stage found no path in its time
  OptimizerNotConverged,   ///< Ipopt failed: the trajectory is the sampled path, time-parameterised (base held)
  ExecutionNotVerified,    ///< planned, but the executed motion is not clear or does not end at the grasp
  DriftNotReduced,         ///< free base: verified, but the drift is not 20x below straight interpolation's
  TimeBudgetExceeded,      ///< the time budget ran out before a verified plan (the message names the stage)
};
/// "success", "unreachable", "target_overlaps_robot", ...
const char* planStatusName(PlanStatus status);

struct CapturePlannerOptions {
  BaseMode base_mode = BaseMode::Free;
  double margin = 0.02;          ///< required clearance [m]
  double resolution = 1e-3;      ///< of the continuous checks [m]
  /// [s] wall time of the whole call, a hard bound: every stage polls one
  /// deadline (the goal search between solves, OMPL through its termination
  /// condition with half of what is left, Ipopt at every iteration, the
  /// execution check at every control instant) and the call returns
  /// TimeBudgetExceeded, or NoPathWithinBudget from the sampling stage,
  /// within a few milliseconds of it.
  double time_budget = 20.0;
  unsigned int seed = 1;
  SamplingPlanner planner = SamplingPlanner::RRTConnect;
  /// Planning joint bounds where the robot file gives none: [-limit, limit].
  double default_position_limit = 3.14159265358979323846;
  double default_rate_limit = 0.3;          ///< [rad/s] where the robot file gives none
  double default_acceleration_limit = 0.1;  ///< [rad/s^2] (timing of the sampled path)
  double default_torque_limit = 50.0;       ///< [N m] where the robot file gives none
  double base_torque_limit = 100.0;         ///< [N m] per axis (held mode)
  double torque_safety = 0.6;    ///< fraction of the torque limits the plan may use
  double duration = 0.0;         ///< [s]; 0: from the path and the rate limits
  double approach_speed = 0.05;  ///< nominal tool speed on the approach [m/s]
  GraspSetOptions grasp_set;     ///< the grasp sets' grid, seeds and score weights
  int combinations = 32;         ///< best combinations of the arms' postures tried in turn
  /// [m] a tool may touch its target at the grasp, not sink into it deeper
  /// than this (the handle is refused before planning).
  double penetration_tolerance = 1e-3;
  /// Threads for independent work (the arms' grasp sets); 0: the hardware's.
  /// Results do not depend on it.
  int threads = 0;
  int control_points = 16;
  int subsamples = 2;
  OptimizerOptions optimizer;
  /// Weights and tolerances of the optimisation (its mode, duration, margin
  /// and grid are set by the planner).
  TrajectoryProblemSettings weights = defaultWeights();
  static TrajectoryProblemSettings defaultWeights() {
    TrajectoryProblemSettings s;
    s.weight_smoothness = 0.1;
    return s;
  }
  /// How the plan is executed and verified (execute.yaml's controller).
  ExecutionOptions execution;
  /// Free base: the plan's final drift must be at most this share of the
  /// straight interpolation's, or below `drift_floor`, else DriftNotReduced.
  double drift_reduction = 1.0 / 20.0;
  double drift_floor = 1e-5;  ///< [rad]
  /// Robot file recorded in the execution scenario (for execute.yaml).
  std::string robot_file;
  /// Progress messages (stage names), or empty.
  std::function<void(const std::string&)> progress;
};

struct StageTimes {
  double goals = 0.0, sampling = 0.0, optimization = 0.0, verification = 0.0, total = 0.0;  ///< [s]
};

struct CapturePlan {
  PlanStatus status = PlanStatus::Success;
  std::string message;
  int unreachable_arm = -1;         ///< the arm an Unreachable, HandlePenetrates or GraspInCollision names
  double out_of_reach = 0.0;        ///< [m]: how far the tool point stays from the handle's point at best
  double out_of_reach_angle = 0.0;  ///< [rad]: the point attained, how far the tool frame stays from the grasp frame
  StageTimes times;

  BaseMode base_mode = BaseMode::Free;  ///< of the trajectory (the fallback is held)
  Mat3 R_IB0 = Mat3::Identity();
  Vec3 c_I = Vec3::Zero();
  VecX start_joints, pregrasp_joints, grasp_joints;
  std::vector<ArmGraspSet> grasp_sets;   ///< per arm (empty for an arm without a handle)
  GraspCombination grasp_combination;    ///< the postures the goal came from
  std::vector<VecX> sampled_path;   ///< start -> pre-grasp (simplified)
  std::vector<VecX> approach_path;  ///< pre-grasp -> grasp
  double pregrasp_time = 0.0;       ///< in the written trajectory [s]
  double time_scale = 1.0;          ///< the slow-down applied after optimisation

  std::unique_ptr<JointPath> trajectory;  ///< the plan (null unless Success or OptimizerNotConverged)
  bool fallback = false;                  ///< the trajectory is the time-parameterised sampled path
  SamplingPlanResult sampling;     ///< the sampling stage's OMPL run (its own status name in sampling.status)
  OptimizerResult optimizer;       ///< the optimisation stage's last Ipopt run
  int optimizer_runs = 0;
  /// The warm start the result came from, in the order tried: 0 the sampled
  /// path, then straight to the pre-grasp (when clear), then other sampled
  /// paths, three in all at most; -1 none ran.
  int warm_start = -1;

  // Figures (when a trajectory exists): of the plan, of the sampled path
  // alone (time-parameterised rest-to-rest) and of straight joint-space
  // interpolation between the same end configurations.
  TrajectoryFigures plan_figures, sampled_figures, straight_figures;
  ClearanceFigures plan_clearance;
  ClearanceFigures straight_clearance;  ///< of the straight interpolation (margin as the plan's)
  TrajectorySamples plan_samples;
  double final_tool_position_error = 0.0;  ///< worst arm, predicted [m]
  double final_tool_angle_error = 0.0;     ///< worst arm, predicted [rad]

  /// The executor's run of the trajectory and what it did (when a
  /// trajectory passed the planned checks).
  Scenario execution_scenario;
  ExecutionCheck execution;
};

/// Plans a capture. `start` must be at rest (std::invalid_argument
/// otherwise).
CapturePlan planCapture(const Model& model, const CaptureTarget& target, const RobotState& start,
                        const CapturePlannerOptions& options);

/// The trajectory of a plan in the control format's terms: knots at the
/// samples of plan.plan_samples (exact for the plan's polynomial pieces)
/// with the base attitude reference (free: the predicted drift; held: the
/// start attitude) as roll, pitch, yaw with rates and accelerations.
JointTrajectory planTrajectory(const Model& model, const CapturePlan& plan);

}  // namespace srw
