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
  const auto wall_start = std::chrono::steady_clock::now();
  CaptureDetumbleResult result;
  ClosedChainData data(model), scratch(model);

  // Closing condition: every tool within the tolerances of its handle.
  weldKinematics(model, data, q, u);
  const VecX closing = data.J * u;
  for (std::size_t i = 0; i < model.welds.size(); ++i) {
    const int r = 6 * static_cast<int>(i);
    const double gap = data.error.segment<3>(r).norm(), turn = data.error.segment<3>(r + 3).norm();
    const double speed = closing.segment<3>(r).norm(), spin = closing.segment<3>(r + 3).norm();
    result.capture.position_gap.push_back(gap);
    result.capture.rotation_gap.push_back(turn);
    result.capture.closing_speed.push_back(speed);
    const std::string arm = robot.arms[model.welds[i].arm].name;
    if (gap > settings.capture_position_tolerance || turn > settings.capture_rotation_tolerance) {
      result.status = CaptureDetumbleResult::Status::GraspTooFar;
      result.message = "grasp of " + arm + " cannot close: tool " +
                       format("%.4g m and %.4g rad from its handle", gap, turn) +
                       format(" (tolerances %.4g m, %.4g rad)", settings.capture_position_tolerance,
                              settings.capture_rotation_tolerance);
      return result;
    }
    if (speed > settings.capture_velocity_tolerance || spin > settings.capture_velocity_tolerance) {
      result.status = CaptureDetumbleResult::Status::GraspTooFar;
      result.message = "grasp of " + arm + " cannot close: tool moves " +
                       format("%.4g m/s and %.4g rad/s relative to its handle", speed, spin) +
                       format(" (tolerance %.4g, %.4g)", settings.capture_velocity_tolerance,
                              settings.capture_velocity_tolerance);
      return result;
    }
  }

  // The capture impulse, then the grasp pulls the tools onto the handles.
  const Momentum before = closedChainMomentum(model, scratch, q, u);
  const ImpulseResult impulse = captureImpulse(model, data, q, u);
  if (impulse.status == GraspStatus::SingularGrasp) {
    result.status = CaptureDetumbleResult::Status::SingularGrasp;
    result.message = "the welds are dependent at the capture posture";
  }
  const Momentum after = closedChainMomentum(model, scratch, q, u);
  result.capture.energy_lost = impulse.energy_lost;
  result.capture.linear_momentum_change = (after.linear - before.linear).norm();
  result.capture.angular_momentum_change = (after.angular_about_com - before.angular_about_com).norm();
  for (int r = 0; r < model.nc; r += 6) {
    result.capture.impulse_force.push_back(impulse.impulse.segment<3>(r).norm());
    result.capture.impulse_torque.push_back(impulse.impulse.segment<3>(r + 3).norm());
  }
  projectClosedChainState(model, data, q, u);

  // Detumble: state [q; u; J_ext].
  const int n = model.nq + model.nv;
  VecX y(n + 3);
  y << q, u, Vec3::Zero();
  VecX Q = VecX::Zero(model.nv);
  const OdeRightHandSide rhs = [&](double, const VecX& state, VecX& y_dot) {
    y_dot.resize(state.size());
    const auto qs = state.head(model.nq);
    const auto us = state.segment(model.nq, model.nv);
    closedChainConfigurationRate(model, qs, us, y_dot.head(model.nq));
    y_dot.segment(model.nq, model.nv) = closedChainForwardDynamics(model, data, qs, us, Q);
    y_dot.tail<3>() = data.robot.R_IL[0] * Q.segment<3>(3);
  };
  const StateProjection project = [&](VecX& state) {
    projectClosedChainState(model, scratch, state.head(model.nq), state.segment(model.nq, model.nv));
  };
  const Momentum start = closedChainMomentum(model, scratch, q, u);
  const long steps = static_cast<long>(std::llround(settings.duration / settings.period));
  const long output_every = std::max(1L, static_cast<long>(std::llround(settings.output_interval / settings.period)));
  RungeKutta4 stepper;
  long saturated = 0;
  double converged_since = -1.0;
  const double limit_slack = 1e-9;
  for (long k = 0; k <= steps; ++k) {
    const double t = k * settings.period;
    const auto qs = y.head(model.nq);
    const auto us = y.segment(model.nq, model.nv);
    const DetumbleCommand command =
        cooperativeDetumble(model, scratch, qs, us, settings.rpy_setpoint, settings.gains, settings.limits);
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
    closedChainForwardDynamics(model, data, qs, us, Q);
    if (data.status == GraspStatus::SingularGrasp && result.status != CaptureDetumbleResult::Status::SingularGrasp) {
      result.status = CaptureDetumbleResult::Status::SingularGrasp;
      result.message = format("the welds became dependent at t = %.3f s", t);
    }
    const VecX wrenches = graspWrenches(model, data);
    std::vector<Vec3> points;
    for (std::size_t i = 0; i < model.welds.size(); ++i) points.push_back(graspFramePose(model, qs, static_cast<int>(i)).translation());
    const FreeBodyState target = targetState(model, qs, us);
    const GraspWrenchSplit split = splitGraspWrenches(graspMatrix(points, target.p_ICm), wrenches);
    std::vector<double> grasp_force, internal_force;
    for (int r = 0; r < model.nc; r += 6) {
      grasp_force.push_back(wrenches.segment<3>(r).norm());
      internal_force.push_back(split.internal.segment<3>(r).norm());
      result.peak_grasp_force = std::max(result.peak_grasp_force, grasp_force.back());
      result.peak_internal_force = std::max(result.peak_internal_force, internal_force.back());
    }

    // Convergence and the record.
    const double target_rate = target.w_IT_T.norm();
    const Vec3 base_rpy = rollPitchYawFromRotation(scratch.robot.R_IL[0]);
    const double attitude_error = command.attitude_error.cwiseAbs().maxCoeff();
    const bool converged = target_rate < settings.rate_tolerance && attitude_error < settings.attitude_tolerance;
    if (!converged) converged_since = -1.0;
    else if (converged_since < 0.0) converged_since = t;
    result.final_target_rate = target_rate;
    result.final_attitude_error = attitude_error;
    weldKinematics(model, scratch, qs, us);
    for (int r = 0; r < model.nc; r += 6) {
      result.max_position_drift = std::max(result.max_position_drift, scratch.error.segment<3>(r).norm());
      result.max_rotation_drift = std::max(result.max_rotation_drift, scratch.error.segment<3>(r + 3).norm());
    }
    if (k % output_every == 0 || k == steps) {
      DetumbleSample sample;
      sample.time = t;
      sample.target_rate = target_rate;
      const Vec6 relative = targetRelativeTwist(model, scratch, qs, us);
      sample.relative_rate = relative.tail<3>().norm();
      sample.relative_speed = relative.head<3>().norm();
      sample.target_rpy = rollPitchYawFromRotation(target.R_IT);
      sample.base_rpy = base_rpy;
      sample.base_torque = Q.segment<3>(3);
      sample.peak_joint_torque = peak_joint;
      sample.grasp_force = grasp_force;
      sample.internal_force = internal_force;
      for (int r = 0; r < model.nc; r += 6) {
        sample.position_drift = std::max(sample.position_drift, scratch.error.segment<3>(r).norm());
        sample.rotation_drift = std::max(sample.rotation_drift, scratch.error.segment<3>(r + 3).norm());
      }
      const Momentum now = closedChainMomentum(model, scratch, qs, us);
      sample.linear_momentum = now.linear;
      sample.angular_momentum = now.angular_about_com;
      sample.angular_balance = now.angular_about_com - start.angular_about_com - y.tail<3>();
      sample.kinetic_energy = closedChainKineticEnergy(model, scratch, qs, us);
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
  if (result.status != CaptureDetumbleResult::Status::SingularGrasp && result.message.empty())
    result.status = converged_since >= 0.0 ? CaptureDetumbleResult::Status::Detumbled
                                           : CaptureDetumbleResult::Status::NotDetumbled;
  result.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.real_time_factor = settings.duration / std::max(result.wall_time, 1e-9);
  return result;
}

}  // namespace srw
