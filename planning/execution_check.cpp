#include "planning/execution_check.hpp"

#include <cmath>
#include <stdexcept>

#include "core/kinematics.hpp"
#include "core/rotation.hpp"
#include "planning/so3.hpp"

namespace srw {

Scenario executionScenario(const Model& model, const std::string& robot_file, const RobotState& start,
                           const JointTrajectory& trajectory, const VecX& joint_torque_limits,
                           double base_torque_limit, const ExecutionOptions& options) {
  if (joint_torque_limits.size() != model.nj)
    throw std::invalid_argument("executionScenario: one torque limit per joint is needed");
  if (!(options.period > 0.0) || !(options.settle_time >= 0.0))
    throw std::invalid_argument("executionScenario: a positive period and a non-negative settling time are needed");
  const int n = 3 + model.nj;
  Scenario scenario;
  scenario.name = "capture";
  scenario.robot_file = robot_file;
  scenario.initial_state = start;
  scenario.reference = Reference::trajectory(model, trajectory, "the plan");
  ControllerSettings& controller = scenario.controller;
  controller.gains.K = options.gain_K * MatX::Identity(n, n);
  controller.gains.Lambda = options.gain_Lambda * MatX::Identity(n, n);
  controller.model_kind = options.control_model;
  controller.feedforward = options.feedforward;
  controller.period = options.period;
  controller.model_update_interval = options.period;
  controller.limits.torque.resize(n);
  controller.limits.torque.head<3>().setConstant(base_torque_limit);
  controller.limits.torque.tail(model.nj) = joint_torque_limits;
  controller.limits.rate = VecX::Constant(n, std::numeric_limits<double>::infinity());
  SimulationSettings& simulation = scenario.simulation;
  const double end = trajectory.time.empty() ? 0.0 : trajectory.time.back();
  simulation.duration = options.period * std::ceil((end + options.settle_time) / options.period - 1e-9);
  simulation.plant = PlantKind::FullNonlinear;
  simulation.integrator = IntegratorKind::RungeKutta4;
  simulation.step = options.period;
  simulation.output_interval = options.output_interval;
  return scenario;
}

ExecutionCheck checkExecution(const Model& model, const Scenario& scenario, const CollisionModel& full,
                              const CollisionModel& grasp, double t_pregrasp, double margin, double resolution,
                              const std::vector<GraspGoal>& goals, const ExecutionOptions& options) {
  RunOptions run;
  run.record_history = true;
  run.conservation_checks = false;
  const Deadline deadline = options.deadline;
  run.progress = [deadline](double) {
    if (deadline.expired()) throw DeadlineExpired("the execution check");
  };
  const SimulationResult result = simulate(model, scenario, run);
  return checkExecutedMotion(model, result, full, grasp, t_pregrasp, margin, resolution, goals, options);
}

ExecutionCheck checkExecutedMotion(const Model& model, const SimulationResult& result, const CollisionModel& full,
                                   const CollisionModel& grasp, double t_pregrasp, double margin, double resolution,
                                   const std::vector<GraspGoal>& goals, const ExecutionOptions& options) {
  ExecutionCheck check;
  check.run = true;
  check.status = statusName(result.status);
  check.wall_time = result.cost.wall_time;
  check.limits_respected = result.torques.limits_respected;
  const std::vector<ActuatorSummary>& actuators = result.torques.actuators;
  for (std::size_t i = 0; i < actuators.size(); ++i) {
    double& peak = i < 3 ? check.peak_base_torque : check.peak_joint_torque;
    peak = std::max(peak, actuators[i].peak_applied);
  }
  TrajectorySamples& executed = check.executed;
  for (const HistorySample& h : result.history) {
    check.peak_tracking_error = std::max(check.peak_tracking_error, h.error.cwiseAbs().maxCoeff());
    VecX q(model.nq);
    q.head<3>() = h.base_position;
    const Eigen::Quaterniond quat(rotationFromRollPitchYaw(h.theta.head<3>()));
    q.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
    q.tail(model.nj) = h.theta.tail(model.nj);
    executed.time.push_back(h.time);
    executed.joints.push_back(h.theta.tail(model.nj));
    executed.configuration.push_back(q);
  }
  if (result.status != SimulationResult::Status::Completed || executed.configuration.empty()) {
    check.problem = "the execution ended early: " + result.message;
    return check;
  }
  const Mat3 R_start = rotationFromRollPitchYaw(result.history.front().theta.head<3>());
  const Mat3 R_end = rotationFromRollPitchYaw(result.history.back().theta.head<3>());
  check.final_drift = so3::log(R_start.transpose() * R_end).norm();
  check.clearance = trajectoryClearanceFigures(full, grasp, executed, t_pregrasp, margin, resolution);
  Data data(model);
  forwardKinematics(model, data, executed.configuration.back());
  for (const GraspGoal& goal : goals) {
    const Eigen::Isometry3d X_IT = toolPose(model, data, goal.arm);
    check.final_position_error =
        std::max(check.final_position_error, (goal.X_IG.translation() - X_IT.translation()).norm());
    check.final_angle_error =
        std::max(check.final_angle_error, so3::log(goal.X_IG.linear() * X_IT.linear().transpose()).norm());
  }
  if (!check.clearance.clear) {
    check.problem = "the executed motion is not clear by the margin: " + check.clearance.violation;
  } else if (check.final_position_error > options.position_tolerance ||
             check.final_angle_error > options.angle_tolerance) {
    check.problem = "the executed motion ends " + std::to_string(check.final_position_error * 1e3) + " mm and " +
                    std::to_string(check.final_angle_error * 180.0 / 3.14159265358979323846) +
                    " deg from a grasp frame";
  } else if (!check.limits_respected) {
    check.problem = "the executed motion exceeds a torque limit";
  } else {
    check.verified = true;
  }
  return check;
}

}  // namespace srw
