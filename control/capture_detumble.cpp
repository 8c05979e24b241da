#include "control/capture_detumble.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/integrators.hpp"
#include "core/kinematics.hpp"
#include "core/rotation.hpp"

namespace srw {

const char* statusName(CaptureDetumbleResult::Status status) {
  switch (status) {
    case CaptureDetumbleResult::Status::Detumbled: return "detumbled";
    case CaptureDetumbleResult::Status::NotDetumbled: return "not_detumbled";
    case CaptureDetumbleResult::Status::GraspTooFar: return "grasp_too_far";
    case CaptureDetumbleResult::Status::SingularGrasp: return "singular_grasp";
  }
  return "unknown";
}

namespace {

std::string format(const char* pattern, double a) {
  char text[256];
  std::snprintf(text, sizeof text, pattern, a);
  return text;
}

std::string format(const char* pattern, double a, double b) {
  char text[256];
  std::snprintf(text, sizeof text, pattern, a, b);
  return text;
}

}  // namespace

CaptureDetumbleResult captureAndDetumble(const ClosedChainModel& model, VecX q, VecX u,
                                         const CaptureDetumbleSettings& settings,
                                         const std::function<void(double)>& progress) {
  const Model& robot = model.robot;
  if (q.size() != model.nq || u.size() != model.nv)
    throw std::invalid_argument("captureAndDetumble: q or u has the wrong size");
  if (!q.allFinite() || !u.allFinite()) throw std::invalid_argument("captureAndDetumble: state is not finite");
  if (!(settings.duration > 0.0) || !(settings.period > 0.0) || !(settings.output_interval > 0.0))
    throw std::invalid_argument("captureAndDetumble: duration, period and output_interval must be > 0");
  if (!(settings.closing_interval >= 0.0) || !std::isfinite(settings.closing_interval))
    throw std::invalid_argument("captureAndDetumble: closing_interval must be finite and >= 0");
  if (!(settings.closing_time > 0.0) || !std::isfinite(settings.closing_time))
    throw std::invalid_argument("captureAndDetumble: closing_time must be finite and > 0");
  if (static_cast<double>(model.welds.size() > 1 ? model.welds.size() - 1 : 0) * settings.closing_interval >=
      settings.duration)
    throw std::invalid_argument("captureAndDetumble: the last grasp would close after the detumble ends");
  const auto wall_start = std::chrono::steady_clock::now();
  CaptureDetumbleResult result;
  const int grasps = static_cast<int>(model.welds.size());
  result.capture.position_gap.assign(grasps, 0.0);
  result.capture.rotation_gap.assign(grasps, 0.0);
  result.capture.closing_speed.assign(grasps, 0.0);

  // Stages: the models with the grasps closed so far. All at once: one
  // stage; one by one: stage k holds the first k + 1 welds (a closed-chain
  // model is cheap and its coordinates are the same for every stage).
  const bool sequential = settings.closing_interval > 0.0 && grasps > 1;
  std::vector<ClosedChainModel> stages;
  std::vector<ClosedChainData> stage_data, stage_scratch;
  stages.reserve(grasps);
  if (sequential) {
    for (int k = 1; k <= grasps; ++k)
      stages.emplace_back(robot, model.target, std::vector<GraspWeld>(model.welds.begin(), model.welds.begin() + k));
  } else {
    stages.push_back(model);
  }
  stage_data.reserve(stages.size());
  stage_scratch.reserve(stages.size());
  for (const ClosedChainModel& stage : stages) {
    stage_data.emplace_back(stage);
    stage_scratch.emplace_back(stage);
  }
  ClosedChainData all(model);
  int stage = -1;  // none closed yet
  const long closing_steps =
      sequential ? std::max(1L, static_cast<long>(std::llround(settings.closing_interval / settings.period))) : 0;

  // Closes the welds of stage `next` not closed in the stage before: checks
  // them against the tolerances (false: too far, the message says why),
  // then the impulse of all the stage's welds (those already closed have no
  // relative velocity: it acts on the new ones) and the projection.
  const auto close = [&](int next, double t, Eigen::Ref<VecX> qs, Eigen::Ref<VecX> us) {
    weldKinematics(model, all, qs, us);
    const VecX closing = all.J * us;
    const int first = sequential ? next : 0, last = sequential ? next + 1 : grasps;
    GraspClosing record;
    record.time = t;
    record.closed = last;
    for (int i = first; i < last; ++i) {
      const int r = 6 * i;
      const double gap = all.error.segment<3>(r).norm(), turn = all.error.segment<3>(r + 3).norm();
      const double speed = closing.segment<3>(r).norm(), spin = closing.segment<3>(r + 3).norm();
      result.capture.position_gap[i] = gap;
      result.capture.rotation_gap[i] = turn;
      result.capture.closing_speed[i] = speed;
      record.arms.push_back(model.welds[i].arm);
      const std::string arm = robot.arms[model.welds[i].arm].name;
      const std::string when = format(" at t = %.3f s", t);
      if (gap > settings.capture_position_tolerance || turn > settings.capture_rotation_tolerance) {
        result.status = CaptureDetumbleResult::Status::GraspTooFar;
        result.message = "grasp of " + arm + " cannot close" + when + ": tool " +
                         format("%.4g m and %.4g rad from its handle", gap, turn) +
                         format(" (tolerances %.4g m, %.4g rad)", settings.capture_position_tolerance,
                                settings.capture_rotation_tolerance);
        return false;
      }
      if (speed > settings.capture_velocity_tolerance || spin > settings.capture_velocity_tolerance) {
        result.status = CaptureDetumbleResult::Status::GraspTooFar;
        result.message = "grasp of " + arm + " cannot close" + when + ": tool moves " +
                         format("%.4g m/s and %.4g rad/s relative to its handle", speed, spin) +
                         format(" (tolerance %.4g, %.4g)", settings.capture_velocity_tolerance,
                                settings.capture_velocity_tolerance);
        return false;
      }
    }
    const ClosedChainModel& m = stages[next];
    ClosedChainData& d = stage_data[next];
    const Momentum before = closedChainMomentum(m, d, qs, us);
    record.kinetic_energy_before = closedChainKineticEnergy(m, d, qs, us);
    const ImpulseResult impulse = captureImpulse(m, d, qs, us);
    if (impulse.status == GraspStatus::SingularGrasp && result.status != CaptureDetumbleResult::Status::SingularGrasp) {
      result.status = CaptureDetumbleResult::Status::SingularGrasp;
      result.message = format("the welds are dependent at the capture posture (t = %.3f s)", t);
    }
    const Momentum after = closedChainMomentum(m, d, qs, us);
    record.kinetic_energy_after = closedChainKineticEnergy(m, d, qs, us);
    // Then the grasp pulls the tools onto their handles (the projection);
    // moving q at fixed u by the gap would change the momentum by
    // O(gap |u|), which the smallest rigid motion of the whole system puts
    // back (closed_chain.hpp, restoreMomentum).
    projectClosedChainState(m, d, qs, us, 1e-13, 30);  // from millimetres: more chord steps than a step's drift needs
    restoreMomentum(m, d, qs, us, before);
    record.energy_lost = impulse.energy_lost;
    record.linear_momentum_change = (after.linear - before.linear).norm();
    record.angular_momentum_change = (after.angular_about_com - before.angular_about_com).norm();
    result.capture.energy_lost += record.energy_lost;
    result.capture.linear_momentum_change = std::max(result.capture.linear_momentum_change, record.linear_momentum_change);
    result.capture.angular_momentum_change =
        std::max(result.capture.angular_momentum_change, record.angular_momentum_change);
    for (int i = first; i < last; ++i) {
      const Vec6 lambda = impulse.impulse.segment<6>(6 * i);
      result.capture.impulse_force.push_back(lambda.head<3>().norm());
      result.capture.impulse_torque.push_back(lambda.tail<3>().norm());
      // The holding figure: `all` has the robot's kinematics at this posture
      // (weldKinematics above; the impulse changes u only).
      const Vec6 mean_wrench = lambda / settings.closing_time;
      const Arm& arm = robot.arms[model.welds[i].arm];
      const int joints = static_cast<int>(arm.bodies.size());
      const VecX tau = toolJacobian(robot, all.robot, model.welds[i].arm).middleCols(6 + arm.first_joint, joints)
                           .transpose() * mean_wrench;
      const double peak = joints ? tau.cwiseAbs().maxCoeff() : 0.0;
      result.capture.closing_force.push_back(mean_wrench.head<3>().norm());
      result.capture.closing_torque.push_back(mean_wrench.tail<3>().norm());
      result.capture.closing_joint_torque.push_back(peak);
      result.capture.peak_closing_joint_torque = std::max(result.capture.peak_closing_joint_torque, peak);
      if (settings.limits.joint_torque > 0.0 && peak > settings.limits.joint_torque)
        result.capture.closing_within_limits = false;
    }
    result.capture.closings.push_back(record);
    stage = next;
    return true;
  };

  // The first closing at the capture: nothing is simulated when it fails.
  if (!close(0, 0.0, q, u)) return result;

  // While grasps are still open the base holds the attitude it had at the
  // first closing instead of slewing to the set-point: a slew through one
  // or two grasps would swing the target away from the open arms' tools.
  Vec3 rpy_hold = settings.rpy_setpoint;
  if (sequential) {
    forwardKinematics(robot, all.robot, q.head(robot.nq));
    rpy_hold = rollPitchYawFromRotation(all.robot.R_IL[0]);
  }

  // Detumble: state [q; u; J_ext].
  const int n = model.nq + model.nv;
  VecX y(n + 3);
  y << q, u, Vec3::Zero();
  VecX Q = VecX::Zero(model.nv);
  const OdeRightHandSide rhs = [&](double, const VecX& state, VecX& y_dot) {
    y_dot.resize(state.size());
    const ClosedChainModel& m = stages[stage];
    const auto qs = state.head(m.nq);
    const auto us = state.segment(m.nq, m.nv);
    closedChainConfigurationRate(m, qs, us, y_dot.head(m.nq));
    y_dot.segment(m.nq, m.nv) = closedChainForwardDynamics(m, stage_data[stage], qs, us, Q);
    y_dot.tail<3>() = stage_data[stage].robot.R_IL[0] * Q.segment<3>(3);
  };
  const StateProjection project = [&](VecX& state) {
    projectClosedChainState(stages[stage], stage_scratch[stage], state.head(model.nq),
                            state.segment(model.nq, model.nv));
  };
  const Momentum start = closedChainMomentum(model, all, q, u);
  const long steps = static_cast<long>(std::llround(settings.duration / settings.period));
  const long output_every = std::max(1L, static_cast<long>(std::llround(settings.output_interval / settings.period)));
  RungeKutta4 stepper;
  long saturated = 0;
  double converged_since = -1.0;
  const double limit_slack = 1e-9;
  for (long k = 0; k <= steps; ++k) {
    const double t = k * settings.period;
    if (sequential && stage + 1 < grasps && k == closing_steps * (stage + 1)) {
      auto qs = y.head(model.nq);
      auto us = y.segment(model.nq, model.nv);
      if (!close(stage + 1, t, qs, us)) break;
      converged_since = -1.0;
    }
    const ClosedChainModel& active = stages[stage];
    ClosedChainData& data = stage_data[stage];
    ClosedChainData& scratch = stage_scratch[stage];
    const auto qs = y.head(model.nq);
    const auto us = y.segment(model.nq, model.nv);
    const DetumbleCommand command =
        cooperativeDetumble(active, scratch, qs, us, stage + 1 < grasps && sequential ? rpy_hold : settings.rpy_setpoint,
                            settings.gains, settings.limits);
    Q = command.Q;
    if (command.joint_scale < 1.0 || command.base_scale < 1.0) ++saturated;
    const double peak_joint = robot.nj ? Q.segment(6, robot.nj).cwiseAbs().maxCoeff() : 0.0;
    const double peak_base = Q.segment<3>(3).cwiseAbs().maxCoeff();
    result.peak_joint_torque = std::max(result.peak_joint_torque, peak_joint);
    result.peak_base_torque = std::max(result.peak_base_torque, peak_base);
    if (settings.limits.joint_torque > 0.0 && peak_joint > settings.limits.joint_torque * (1 + limit_slack))
      result.limits_respected = false;
    for (int a = 0; a < 3; ++a)
      if (settings.limits.base_torque[a] > 0.0 &&
          std::abs(Q[3 + a]) > settings.limits.base_torque[a] * (1 + limit_slack))
        result.limits_respected = false;

    // The realised grasp wrenches under this command, and their split.
    closedChainForwardDynamics(active, data, qs, us, Q);
    if (data.status == GraspStatus::SingularGrasp && result.status != CaptureDetumbleResult::Status::SingularGrasp) {
      result.status = CaptureDetumbleResult::Status::SingularGrasp;
      result.message = format("the welds became dependent at t = %.3f s", t);
    }
    const VecX wrenches = graspWrenches(active, data);
    std::vector<Vec3> points;
    for (std::size_t i = 0; i < active.welds.size(); ++i)
      points.push_back(graspFramePose(active, qs, static_cast<int>(i)).translation());
    const FreeBodyState target = targetState(active, qs, us);
    const GraspWrenchSplit split = splitGraspWrenches(graspMatrix(points, target.p_ICm), wrenches);
    std::vector<double> grasp_force, internal_force;
    for (int r = 0; r < active.nc; r += 6) {
      grasp_force.push_back(wrenches.segment<3>(r).norm());
      internal_force.push_back(split.internal.segment<3>(r).norm());
      result.peak_grasp_force = std::max(result.peak_grasp_force, grasp_force.back());
      result.peak_internal_force = std::max(result.peak_internal_force, internal_force.back());
    }

    // Convergence and the record.
    const double target_rate = target.w_IT_T.norm();
    const Vec3 base_rpy = rollPitchYawFromRotation(scratch.robot.R_IL[0]);
    const double attitude_error = command.attitude_error.cwiseAbs().maxCoeff();
    const bool all_closed = stage + 1 == static_cast<int>(stages.size());
    const bool converged =
        all_closed && target_rate < settings.rate_tolerance && attitude_error < settings.attitude_tolerance;
    if (!converged) converged_since = -1.0;
    else if (converged_since < 0.0) converged_since = t;
    result.final_target_rate = target_rate;
    result.final_attitude_error = attitude_error;
    weldKinematics(active, scratch, qs, us);
    for (int r = 0; r < active.nc; r += 6) {
      result.max_position_drift = std::max(result.max_position_drift, scratch.error.segment<3>(r).norm());
      result.max_rotation_drift = std::max(result.max_rotation_drift, scratch.error.segment<3>(r + 3).norm());
    }
    if (k % output_every == 0 || k == steps) {
      DetumbleSample sample;
      sample.time = t;
      sample.q_robot = qs.head(robot.nq);
      sample.target_rate = target_rate;
      const Vec6 relative = targetRelativeTwist(active, scratch, qs, us);
      sample.relative_rate = relative.tail<3>().norm();
      sample.relative_speed = relative.head<3>().norm();
      sample.target_rpy = rollPitchYawFromRotation(target.R_IT);
      sample.X_IT = target.framePose(active.target);
      sample.base_rpy = base_rpy;
      sample.base_torque = Q.segment<3>(3);
      sample.peak_joint_torque = peak_joint;
      sample.grasp_force = grasp_force;
      sample.internal_force = internal_force;
      for (int r = 0; r < active.nc; r += 6) {
        sample.position_drift = std::max(sample.position_drift, scratch.error.segment<3>(r).norm());
        sample.rotation_drift = std::max(sample.rotation_drift, scratch.error.segment<3>(r + 3).norm());
      }
      if (!all_closed) {  // the open grasps' gaps
        weldKinematics(model, all, qs, us);
        for (int r = active.nc; r < model.nc; r += 6)
          sample.grasp_gap = std::max(sample.grasp_gap, all.error.segment<3>(r).norm());
      }
      const Momentum now = closedChainMomentum(active, scratch, qs, us);
      sample.linear_momentum = now.linear;
      sample.angular_momentum = now.angular_about_com;
      sample.angular_balance = now.angular_about_com - start.angular_about_com - y.tail<3>();
      sample.kinetic_energy = closedChainKineticEnergy(active, scratch, qs, us);
      result.linear_momentum_drift = std::max(result.linear_momentum_drift, (now.linear - start.linear).norm());
      result.angular_momentum_drift = std::max(result.angular_momentum_drift, sample.angular_balance.norm());
      result.history.push_back(std::move(sample));
      if (progress) progress(t);
    }
    if (k == steps) break;
    stepper.step(rhs, t, y, settings.period, project);
    if (!y.allFinite()) {
      result.status = CaptureDetumbleResult::Status::NotDetumbled;
      result.message = format("the state diverged at t = %.3f s", t);
      break;
    }
  }
  result.saturated_fraction = static_cast<double>(saturated) / static_cast<double>(steps + 1);
  result.detumble_time = converged_since;
  if (result.message.empty())
    result.status = converged_since >= 0.0 ? CaptureDetumbleResult::Status::Detumbled
                                           : CaptureDetumbleResult::Status::NotDetumbled;
  result.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.real_time_factor = settings.duration / std::max(result.wall_time, 1e-9);
  return result;
}

}  // namespace srw
