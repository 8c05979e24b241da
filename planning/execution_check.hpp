#pragma once
/// @file
/// A plan judged by what will happen, not by what was planned: the plan's
/// trajectory run through the executor it is handed to (the closed loop of
/// control/simulation.hpp on the full nonlinear free-floating plant, with the
/// controller `execute.yaml` carries), and the executed motion checked as
/// the planner checks its own: the collision library's continuous motion
/// check between the recorded instants, with the base where the simulation
/// put it, against the margin; the tools at their grasp frames at the end
/// within the grasp tolerances.
///
/// Controller. The law tracks the plan's joints and its base attitude (free
/// mode: the attitude the plan predicts; held: the start's) with the
/// feed-forward of the full inverse dynamics (FeedForward::InverseDynamics:
/// the plan's own torques, base translation free), so the feedback only
/// corrects what the plan's model and the zero-order hold leave; the gains
/// are the paper's by default, the torque limits the planner's (joints) and
/// the base's. The run lasts the trajectory plus a settling time with the
/// reference held at the grasp.
#include <string>
#include <vector>

#include "collision/collision_model.hpp"
#include "control/simulation.hpp"
#include "core/deadline.hpp"
#include "core/joint_trajectory.hpp"
#include "planning/trajectory_figures.hpp"

namespace srw {

struct ExecutionOptions {
  double gain_K = 1.5;        ///< [1/s] times identity
  double gain_Lambda = 1.0;   ///< [1/s] times identity
  double period = 0.005;      ///< controller period [s] (also the RK4 step)
  double settle_time = 3.0;   ///< after the trajectory, reference held [s]
  FeedForward feedforward = FeedForward::InverseDynamics;
  ControlModelKind control_model = ControlModelKind::ZeroLinearMomentum;
  double output_interval = 0.01;  ///< recorded instants checked by the motion check [s]
  double position_tolerance = 1e-3;                          ///< grasp: tool point [m]
  double angle_tolerance = 0.1 * 3.14159265358979323846 / 180.0;  ///< grasp: tool frame [rad]
  /// checkExecution throws DeadlineExpired at the first control instant
  /// after it (a caller with a time budget turns that into a status).
  Deadline deadline;
};

/// The scenario that tracks `trajectory` from `start` (its reference is the
/// trajectory in memory; `robot_file` is recorded for the scenario file).
/// joint_torque_limits has size nj [N m]; base_torque_limit per axis [N m].
Scenario executionScenario(const Model& model, const std::string& robot_file, const RobotState& start,
                           const JointTrajectory& trajectory, const VecX& joint_torque_limits,
                           double base_torque_limit, const ExecutionOptions& options = {});

/// What the executed motion did.
struct ExecutionCheck {
  bool run = false;            ///< the check ran
  bool verified = false;       ///< completed, clear by the margin, tools within the grasp tolerances
  std::string status;          ///< the simulation's status name
  std::string problem;         ///< why not verified
  ClearanceFigures clearance;  ///< of the executed motion (full model before the pre-grasp, grasp model after)
  double peak_tracking_error = 0.0;     ///< max |Theta_d - Theta| over the run [rad]
  double final_position_error = 0.0;    ///< worst tool, at the end [m]
  double final_angle_error = 0.0;       ///< worst tool, at the end [rad]
  double peak_joint_torque = 0.0;       ///< applied [N m]
  double peak_base_torque = 0.0;        ///< applied, per axis [N m]
  bool limits_respected = true;
  double final_drift = 0.0;    ///< |Log(R_0^T R(end))| of the executed base [rad]
  double wall_time = 0.0;      ///< [s]
  TrajectorySamples executed;  ///< the recorded instants (time, joints, configuration)
};

/// One grasp frame a tool must reach.
struct GraspGoal {
  int arm = -1;
  Eigen::Isometry3d X_IG = Eigen::Isometry3d::Identity();
};

/// Runs `scenario` and checks the executed motion: `full` before
/// `t_pregrasp`, `grasp` (tools may touch the target) after, at `margin`
/// with the continuous check's `resolution`.
ExecutionCheck checkExecution(const Model& model, const Scenario& scenario, const CollisionModel& full,
                              const CollisionModel& grasp, double t_pregrasp, double margin, double resolution,
                              const std::vector<GraspGoal>& goals, const ExecutionOptions& options = {});

/// The same check of a run already made (`result` must hold its history:
/// RunOptions::record_history), for callers that keep the run itself (the
/// Monte-Carlo campaigns write its history and read its settling figures).
ExecutionCheck checkExecutedMotion(const Model& model, const SimulationResult& result, const CollisionModel& full,
                                   const CollisionModel& grasp, double t_pregrasp, double margin, double resolution,
                                   const std::vector<GraspGoal>& goals, const ExecutionOptions& options = {});

}  // namespace srw
