#include "control/capture_scenario.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "control/scenario.hpp"
#include "control/cooperative_detumble.hpp"
#include "core/input_error.hpp"
#include "core/kinematics.hpp"
#include "core/rotation.hpp"
#include "core/robot_file.hpp"
#include "core/yaml_field.hpp"

namespace srw {
namespace {

std::string resolvePath(const std::string& scenario_file, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(scenario_file).parent_path() / p).lexically_normal().string();
}

std::string existingFile(const std::string& scenario_file, const YamlField& field) {
  const std::string path = resolvePath(scenario_file, field.string());
  if (!std::filesystem::exists(path)) field.fail("file '" + path + "' does not exist");
  return path;
}

constexpr double kDegree = M_PI / 180.0;

std::string formatNumbers(const char* pattern, double a, double b) {
  char text[256];
  std::snprintf(text, sizeof text, pattern, a, b);
  return text;
}

}  // namespace

std::string scenarioFormat(const std::string& file_name) {
  const YamlField root = loadYamlFile(file_name);
  if (!root.node().IsMap() || !root.has("format")) return "";
  return root["format"].string();
}

LoadedCaptureScenario loadCaptureScenarioFile(const std::string& file_name) {
  const YamlField root = loadYamlFile(file_name);
  root.allowOnly({"format", "name", "description", "robot", "target", "initial_state", "phases"});
  const YamlField format = root["format"];
  if (format.string() != "srw-capture-scenario/1")
    format.fail("unsupported format '" + format.string() + "' (expected srw-capture-scenario/1)");
  CaptureScenario scenario;
  scenario.source = file_name;
  scenario.name = root.has("name") ? root["name"].string() : std::filesystem::path(file_name).stem().string();
  scenario.robot_file = existingFile(file_name, root["robot"]);
  scenario.target_file = existingFile(file_name, root["target"]);
  Model model = loadRobotFile(scenario.robot_file);

  const YamlField phases = root["phases"];
  phases.allowOnly({"drift", "approach", "capture", "detumble"});
  if (!phases.has("capture") || !phases.has("detumble"))
    phases.fail("needs the phases capture and detumble (drift or approach before them is optional), in that "
                "order of events");
  if (auto approach = phases.optional("approach")) {
    if (phases.has("drift"))
      (*approach).fail("drift and approach exclude each other (the target drifts during the approach)");
    if (root.has("initial_state"))
      root["initial_state"].fail("with an approach phase the approach scenario gives the initial state");
    approach->allowOnly({"scenario"});
    const YamlField field = (*approach)["scenario"];
    CaptureApproach phase;
    phase.scenario_file = existingFile(file_name, field);
    LoadedScenario run = loadScenarioFile(phase.scenario_file);
    std::error_code ignored;
    if (!std::filesystem::equivalent(run.scenario.robot_file, scenario.robot_file, ignored))
      field.fail("its robot file '" + run.scenario.robot_file + "' is not this scenario's '" + scenario.robot_file +
                 "'");
    if (!run.scenario.reference.isTrajectory())
      field.fail("its reference is a set-point; an approach tracks a trajectory (srplan's execute.yaml)");
    if (run.scenario.simulation.plant != PlantKind::FullNonlinear)
      field.fail("its plant is the control model; the approach runs on the full plant");
    phase.scenario = std::move(run.scenario);
    phase.trajectory_end = phase.scenario.reference.trajectoryData()->endTime();
    scenario.initial_state = phase.scenario.initial_state;
    scenario.approach = std::move(phase);
  } else {
    scenario.initial_state = readRobotState(model, root["initial_state"]);
  }
  if (scenario.initial_state.u.norm() != 0.0)
    (scenario.approach ? phases["approach"]["scenario"] : root["initial_state"])
        .fail("the robot must start at rest");
  if (auto drift = phases.optional("drift")) {
    drift->allowOnly({"duration"});
    scenario.drift_duration = (*drift)["duration"].nonNegativeNumber();
  }
  CaptureDetumbleSettings& s = scenario.settings;
  const YamlField capture = phases["capture"];
  capture.allowOnly({"time", "closing_interval", "closing_time", "position_tolerance", "rotation_tolerance_deg",
                     "velocity_tolerance"});
  if (auto f = capture.optional("closing_time")) s.closing_time = f->positiveNumber();
  if (auto f = capture.optional("closing_interval")) s.closing_interval = f->nonNegativeNumber();
  if (auto f = capture.optional("time")) {
    if (!scenario.approach)
      f->fail("a scheduled closing needs an approach phase (without one the grasps close at the end of the drift)");
    scenario.capture_time = f->nonNegativeNumber();
    Scenario& run = scenario.approach->scenario;
    if (scenario.capture_time < scenario.approach->trajectory_end - 1e-9)
      f->fail(formatNumbers("%.6g s is before the approach ends (its trajectory ends at %.6g s)", scenario.capture_time,
                     scenario.approach->trajectory_end));
    // The approach runs until the closing; the tracking law holds the
    // trajectory's last knot after its end.
    run.simulation.duration = scenario.capture_time;
    try {
      validateScenario(model, run);
    } catch (const InputError& error) {
      f->fail("the approach cannot run until then: " + error.problem());
    }
  }
  if (auto f = capture.optional("position_tolerance")) s.capture_position_tolerance = f->positiveNumber();
  if (auto f = capture.optional("rotation_tolerance_deg")) s.capture_rotation_tolerance = f->positiveNumber() * kDegree;
  if (auto f = capture.optional("velocity_tolerance")) s.capture_velocity_tolerance = f->positiveNumber();

  const YamlField detumble = phases["detumble"];
  detumble.allowOnly({"duration", "period", "output_interval", "base_attitude_rpy_deg", "gains", "torque_limits",
                      "tolerances"});
  s.duration = detumble["duration"].positiveNumber();
  if (auto f = detumble.optional("period")) s.period = f->positiveNumber();
  if (auto f = detumble.optional("output_interval")) s.output_interval = f->positiveNumber();
  if (s.output_interval < s.period) detumble["output_interval"].fail("must not be shorter than the period");
  if (s.duration < s.period) detumble["duration"].fail("must be at least one period");
  if (auto f = detumble.optional("base_attitude_rpy_deg")) s.rpy_setpoint = f->vec3() * kDegree;
  if (auto gains = detumble.optional("gains")) {
    gains->allowOnly({"k_linear", "k_angular", "K", "Lambda", "self_motion_damping", "squeeze_force"});
    if (auto f = gains->optional("k_linear")) s.gains.k_linear = f->positiveNumber();
    if (auto f = gains->optional("k_angular")) s.gains.k_angular = f->positiveNumber();
    if (auto f = gains->optional("K")) s.gains.K.setConstant(f->positiveNumber());
    if (auto f = gains->optional("Lambda")) s.gains.Lambda.setConstant(f->positiveNumber());
    if (auto f = gains->optional("self_motion_damping")) s.gains.self_motion_damping = f->nonNegativeNumber();
    if (auto f = gains->optional("squeeze_force")) s.gains.squeeze_force = f->nonNegativeNumber();
  }
  if (auto limits = detumble.optional("torque_limits")) {
    limits->allowOnly({"base", "joints"});
    if (auto f = limits->optional("base")) {
      s.limits.base_torque = f->vec3();
      for (int k = 0; k < 3; ++k)
        if (!(s.limits.base_torque[k] > 0.0)) f->fail("base torque limits must be > 0");
    }
    if (auto f = limits->optional("joints")) s.limits.joint_torque = f->positiveNumber();
  }
  if (s.closing_interval > 0.0) {
    const double period_count = s.closing_interval / s.period;
    if (std::abs(period_count - std::round(period_count)) > 1e-9 * std::max(1.0, period_count))
      capture["closing_interval"].fail("must be a whole number of control periods (detumble.period)");
    // The grasps close in the target file's handle order (at most one per
    // arm); the last one must close inside the detumble.
    if ((static_cast<double>(model.arms.size()) - 1.0) * s.closing_interval >= s.duration)
      capture["closing_interval"].fail("the grasps would not all have closed before the detumble ends");
  }
  if (auto tolerances = detumble.optional("tolerances")) {
    tolerances->allowOnly({"rate", "attitude"});
    if (auto f = tolerances->optional("rate")) s.rate_tolerance = f->positiveNumber();
    if (auto f = tolerances->optional("attitude")) s.attitude_tolerance = f->positiveNumber();
  }
  return {std::move(model), std::move(scenario)};
}

std::string captureHistoryCsv(const std::vector<DetumbleSample>& before, const CaptureDetumbleResult& result,
                              double capture_time, int welds, int before_phase) {
  std::ostringstream out;
  out << "time,phase,target_rate,relative_rate,relative_speed,target_roll,target_pitch,target_yaw,base_roll,"
         "base_pitch,base_yaw,base_torque_x,base_torque_y,base_torque_z,peak_joint_torque";
  for (int i = 0; i < welds; ++i) out << ",grasp_force_" << i + 1;
  for (int i = 0; i < welds; ++i) out << ",internal_force_" << i + 1;
  out << ",position_drift,rotation_drift,linear_momentum_x,linear_momentum_y,linear_momentum_z,angular_momentum_x,"
         "angular_momentum_y,angular_momentum_z,angular_balance_x,angular_balance_y,angular_balance_z,"
         "kinetic_energy,grasp_gap\n";
  char number[40];
  const auto put = [&](double value) {
    std::snprintf(number, sizeof number, ",%.12g", value);
    out << number;
  };
  const auto row = [&](const DetumbleSample& s, double offset, int phase) {
    std::snprintf(number, sizeof number, "%.6f,%d", s.time + offset, phase);
    out << number;
    for (double v : {s.target_rate, s.relative_rate, s.relative_speed}) put(v);
    for (int k = 0; k < 3; ++k) put(s.target_rpy[k]);
    for (int k = 0; k < 3; ++k) put(s.base_rpy[k]);
    for (int k = 0; k < 3; ++k) put(s.base_torque[k]);
    put(s.peak_joint_torque);
    for (int i = 0; i < welds; ++i) put(i < static_cast<int>(s.grasp_force.size()) ? s.grasp_force[i] : 0.0);
    for (int i = 0; i < welds; ++i) put(i < static_cast<int>(s.internal_force.size()) ? s.internal_force[i] : 0.0);
    put(s.position_drift);
    put(s.rotation_drift);
    for (int k = 0; k < 3; ++k) put(s.linear_momentum[k]);
    for (int k = 0; k < 3; ++k) put(s.angular_momentum[k]);
    for (int k = 0; k < 3; ++k) put(s.angular_balance[k]);
    put(s.kinetic_energy);
    put(s.grasp_gap);
    out << "\n";
  };
  for (const DetumbleSample& s : before) row(s, 0.0, before_phase);
  for (const DetumbleSample& s : result.history) row(s, capture_time, 2);
  return out.str();
}

nlohmann::json captureSummaryJson(const CaptureScenario& scenario, const CaptureDetumbleResult& result, int welds,
                                  const ApproachResult* approach) {
  nlohmann::json j;
  j["scenario"] = scenario.name;
  j["status"] = statusName(result.status);
  j["message"] = result.message;
  j["drift_duration_s"] = scenario.drift_duration;
  if (approach) {
    nlohmann::json a;
    a["scenario"] = scenario.approach->scenario_file;
    a["trajectory_end_s"] = scenario.approach->trajectory_end;
    a["closing"] = approach->trigger;
    a["within_tolerances"] = approach->within_tolerances;
    a["tracking_status"] = statusName(approach->run.status);
    a["final_tracking_error_rad"] = approach->run.tracking.max_final_error;
    a["peak_base_torque_N_m"] = 0.0;
    a["peak_joint_torque_N_m"] = 0.0;
    for (std::size_t i = 0; i < approach->run.torques.actuators.size(); ++i) {
      const char* key = i < 3 ? "peak_base_torque_N_m" : "peak_joint_torque_N_m";
      a[key] = std::max(a[key].get<double>(), approach->run.torques.actuators[i].peak_applied);
    }
    a["limits_respected"] = approach->run.torques.limits_respected;
    a["wall_time_s"] = approach->run.cost.wall_time;
    j["approach"] = a;
  }
  nlohmann::json capture;
  capture["time_s"] = approach ? approach->capture_time : scenario.drift_duration;
  capture["energy_lost_J"] = result.capture.energy_lost;
  capture["linear_momentum_change_kg_m_s"] = result.capture.linear_momentum_change;
  capture["angular_momentum_change_kg_m2_s"] = result.capture.angular_momentum_change;
  capture["impulse_force_N_s"] = result.capture.impulse_force;
  capture["impulse_torque_N_m_s"] = result.capture.impulse_torque;
  capture["position_gap_m"] = result.capture.position_gap;
  capture["rotation_gap_rad"] = result.capture.rotation_gap;
  capture["closing_speed_m_s"] = result.capture.closing_speed;
  capture["closing_interval_s"] = scenario.settings.closing_interval;
  // The holding figure (capture_detumble.hpp, CaptureReport): the impulse
  // spread over the gripper's closing time and the joint torques that
  // transmit it, against the joint limit.
  capture["closing_time_s"] = scenario.settings.closing_time;
  capture["closing_mean_force_N"] = result.capture.closing_force;
  capture["closing_mean_torque_N_m"] = result.capture.closing_torque;
  capture["closing_joint_torque_N_m"] = result.capture.closing_joint_torque;
  capture["peak_closing_joint_torque_N_m"] = result.capture.peak_closing_joint_torque;
  capture["closing_within_joint_limits"] = result.capture.closing_within_limits;
  nlohmann::json closings = nlohmann::json::array();
  for (const GraspClosing& c : result.capture.closings)
    closings.push_back({{"time_after_capture_s", c.time},
                        {"arms", c.arms},
                        {"grasps_closed", c.closed},
                        {"energy_lost_J", c.energy_lost},
                        {"kinetic_energy_before_J", c.kinetic_energy_before},
                        {"kinetic_energy_after_J", c.kinetic_energy_after},
                        {"linear_momentum_change_kg_m_s", c.linear_momentum_change},
                        {"angular_momentum_change_kg_m2_s", c.angular_momentum_change}});
  capture["closings"] = closings;
  j["capture"] = capture;
  nlohmann::json detumble;
  detumble["detumbled"] = result.status == CaptureDetumbleResult::Status::Detumbled;
  detumble["detumble_time_s"] = result.detumble_time;  // since the capture; -1: not reached
  detumble["rate_tolerance_rad_s"] = scenario.settings.rate_tolerance;
  detumble["attitude_tolerance_rad"] = scenario.settings.attitude_tolerance;
  detumble["final_target_rate_rad_s"] = result.final_target_rate;
  detumble["final_attitude_error_rad"] = result.final_attitude_error;
  detumble["peak_joint_torque_N_m"] = result.peak_joint_torque;
  detumble["peak_base_torque_N_m"] = result.peak_base_torque;
  detumble["peak_grasp_force_N"] = result.peak_grasp_force;
  detumble["peak_internal_force_N"] = result.peak_internal_force;
  detumble["limits_respected"] = result.limits_respected;
  detumble["saturated_fraction"] = result.saturated_fraction;
  detumble["max_position_drift_m"] = result.max_position_drift;
  detumble["max_rotation_drift_rad"] = result.max_rotation_drift;
  detumble["linear_momentum_drift_kg_m_s"] = result.linear_momentum_drift;
  detumble["angular_momentum_balance_kg_m2_s"] = result.angular_momentum_drift;
  detumble["wall_time_s"] = result.wall_time;
  detumble["real_time_factor"] = result.real_time_factor;
  j["detumble"] = detumble;
  j["welds"] = welds;
  return j;
}

std::string capturePlotScript(const std::string& directory, const std::string& history, int welds) {
  std::ostringstream s;
  const std::string data = "'" + directory + "/" + history + "'";
  s << "set terminal pngcairo size 1000,620 font 'sans,11' linewidth 1.5\n"
       "set datafile separator ','\nset grid\nset key right top box opaque\nset xlabel 'time [s]'\n";
  const auto plot = [&](const std::string& file, const std::string& title, const std::string& ylabel,
                        const std::string& series, bool log) {
    s << "set output '" << directory << "/" << file << "'\nset title '" << title << "'\nset ylabel '" << ylabel
      << "'\n"
      << (log ? "set logscale y\n" : "unset logscale y\n") << "plot " << series << "\n";
  };
  const auto column = [&](int c, const std::string& name) {
    return data + " using 1:" + std::to_string(c) + " with lines title '" + name + "'";
  };
  plot("target_rate.png", "Target angular rate (absolute and relative to the base)", "rate [rad/s]",
       column(3, "|w_T|") + ", " + column(4, "|w_T - w_B|"), true);
  plot("target_attitude.png", "Target attitude (roll, pitch, yaw)", "angle [rad]",
       column(6, "roll") + ", " + column(7, "pitch") + ", " + column(8, "yaw"), false);
  plot("base_attitude.png", "Base attitude (roll, pitch, yaw)", "angle [rad]",
       column(9, "roll") + ", " + column(10, "pitch") + ", " + column(11, "yaw"), false);
  plot("base_torque.png", "Base torque (applied, base axes)", "torque [N m]",
       column(12, "x") + ", " + column(13, "y") + ", " + column(14, "z"), false);
  plot("joint_torque.png", "Largest applied joint torque", "torque [N m]", column(15, "max |tau|"), false);
  std::string grasp, internal;
  for (int i = 0; i < welds; ++i) {
    grasp += (i ? ", " : "") + column(16 + i, "arm " + std::to_string(i + 1));
    internal += (i ? ", " : "") + column(16 + welds + i, "arm " + std::to_string(i + 1));
  }
  if (welds > 0) {
    plot("grasp_force.png", "Grasp force per arm (realised)", "force [N]", grasp, false);
    plot("internal_force.png", "Internal (squeeze) force per arm", "force [N]", internal, false);
  }
  const int drift = 16 + 2 * welds;
  plot("constraint_drift.png", "Loop-closure drift (after projection)", "error [m, rad]",
       column(drift, "position [m]") + ", " + column(drift + 1, "rotation [rad]"), false);
  plot("momentum_balance.png", "Angular momentum balance L(t) - L(0) - integral of base torque", "[kg m^2/s]",
       column(drift + 8, "x") + ", " + column(drift + 9, "y") + ", " + column(drift + 10, "z"), false);
  return s.str();
}

}  // namespace srw

namespace srw {

ApproachResult runApproach(const ClosedChainModel& model, const FreeBodyState& target_start,
                           const CaptureScenario& scenario, const std::function<void(double)>& progress) {
  if (!scenario.approach) throw std::invalid_argument("runApproach: the scenario has no approach phase");
  const CaptureApproach& approach = *scenario.approach;
  const CaptureDetumbleSettings& settings = scenario.settings;
  const Model& robot = model.robot;
  ApproachResult result;
  ClosedChainData data(model);
  VecX q = VecX::Zero(model.nq), u = VecX::Zero(model.nv);
  // The target's free motion, advanced from one control instant to the next
  // (a triaxial body's splitting scheme then costs one short step each).
  FreeBodyState target = target_start;
  double target_time = 0.0;
  Vec3 L_start = Vec3::Zero();
  const double interval = settings.output_interval;
  const bool scheduled = scenario.capture_time >= 0.0;
  bool within = false;

  RunOptions options;
  options.progress = progress;
  options.on_control_instant = [&](double t, const ConstVectorRef& q_robot, const ConstVectorRef& u_robot,
                                   const VecX& applied, const Vec3& angular_impulse) {
    if (t > target_time) {
      target = torqueFreeMotion(model.target, target, t - target_time).state;
      target_time = t;
    }
    q.head(robot.nq) = q_robot;
    u.head(robot.nv) = u_robot;
    setTargetState(model, target, q, u);
    weldKinematics(model, data, q, u);
    const VecX closing = data.J * u;
    within = true;
    double gap = 0.0;
    for (int r = 0; r < model.nc; r += 6) {
      gap = std::max(gap, data.error.segment<3>(r).norm());
      within = within && data.error.segment<3>(r).norm() <= settings.capture_position_tolerance &&
               data.error.segment<3>(r + 3).norm() <= settings.capture_rotation_tolerance &&
               closing.segment<3>(r).norm() <= settings.capture_velocity_tolerance &&
               closing.segment<3>(r + 3).norm() <= settings.capture_velocity_tolerance;
    }
    const bool close_now = !scheduled && within && t >= approach.trajectory_end - 1e-9;
    const long k = std::lround(t / interval);
    if (close_now || std::abs(t - k * interval) < 1e-9 * std::max(1.0, t)) {
      DetumbleSample sample;
      sample.time = t;
      sample.q_robot = q_robot;
      sample.target_rate = target.w_IT_T.norm();
      const Vec6 relative = targetRelativeTwist(model, data, q, u);
      sample.relative_rate = relative.tail<3>().norm();
      sample.relative_speed = relative.head<3>().norm();
      sample.target_rpy = rollPitchYawFromRotation(target.R_IT);
      sample.X_IT = target.framePose(model.target);
      sample.base_rpy = rollPitchYawFromRotation(data.robot.R_IL[0]);
      sample.base_torque = applied.head<3>();
      sample.peak_joint_torque = robot.nj ? applied.tail(robot.nj).cwiseAbs().maxCoeff() : 0.0;
      const Momentum now = closedChainMomentum(model, data, q, u);
      if (result.history.empty()) L_start = now.angular_about_com;
      sample.linear_momentum = now.linear;
      sample.angular_momentum = now.angular_about_com;
      sample.angular_balance = now.angular_about_com - L_start - angular_impulse;
      sample.kinetic_energy = closedChainKineticEnergy(model, data, q, u);
      sample.grasp_gap = gap;
      result.history.push_back(std::move(sample));
    }
    return close_now;
  };
  Scenario run = approach.scenario;
  result.run = simulate(robot, run, options);
  if (result.run.final_state.q.size() != robot.nq || !result.run.final_state.q.allFinite() ||
      !result.run.final_state.u.allFinite())
    throw std::runtime_error("runApproach: the approach run ended without a finite state (" + result.run.message +
                             ")");
  result.capture_time = result.run.end_time;
  result.within_tolerances = within;
  result.trigger = scheduled ? "scheduled" : result.run.stopped_on_request ? "tolerances" : "deadline";
  result.q = q;
  result.u = u;
  return result;
}

}  // namespace srw
