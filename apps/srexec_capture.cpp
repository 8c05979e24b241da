// srexec's capture scenarios (control/capture_scenario.hpp): the target
// drifts, the grasps close, the arms detumble it. This file is glue: the
// target file and the inverse kinematics come from planning, the run from
// control, the files are written here.
#include "apps/srexec_capture.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>

#include "apps/support/app_main.hpp"
#include "apps/support/gnuplot.hpp"
#include "control/capture_scenario.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/output_file.hpp"
#include "core/rotation.hpp"
#include "planning/capture_target.hpp"
#include "planning/capture_start.hpp"
#include "view/scene_view.hpp"

namespace srw::apps {
namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

int executeCaptureScenario(const std::string& scenario_file, const std::string& output_dir, bool quiet,
                           const std::function<void(double)>& progress, bool view) {
  const LoadedCaptureScenario loaded = loadCaptureScenarioFile(scenario_file);
  const Model& model = loaded.model;
  const CaptureScenario& scenario = loaded.scenario;
  const CaptureTarget target = loadCaptureTarget(model, scenario.target_file);
  const CaptureSetup setup = captureSetup(target);
  const FreeBody& body = setup.body;
  const FreeBodyState& start = setup.start;
  const std::vector<GraspWeld>& welds = setup.welds;
  const ClosedChainModel closed(model, body, welds);
  VecX q = VecX::Zero(closed.nq), u = VecX::Zero(closed.nv);
  std::vector<DetumbleSample> before;
  std::optional<ApproachResult> approach;
  double capture_time = scenario.drift_duration;
  FreeBodyState at_capture;
  Data data(model);

  if (scenario.approach) {
    // Approach: the tracking law flies the arms along the trajectory on the
    // full plant while the target moves; the grasps close at the schedule
    // or when the tools are on their handles.
    approach = runApproach(closed, start, scenario, progress);
    before = approach->history;
    capture_time = approach->capture_time;
    q = approach->q;
    u = approach->u;
    at_capture = targetState(closed, q, u);
  } else {
    // Drift: the target's free motion (exact), the robot waiting at rest.
    const RobotState& robot_start = scenario.initial_state;
    const Momentum robot_momentum = momentum(model, data, robot_start.q, robot_start.u);
    forwardKinematics(model, data, robot_start.q);
    const Vec3 base_rpy = rollPitchYawFromRotation(data.R_IL[0]);
    const double interval = scenario.settings.output_interval;
    for (int k = 0; k * interval < scenario.drift_duration - 1e-12; ++k) {
      const FreeBodyState state = torqueFreeMotion(body, start, k * interval).state;
      DetumbleSample sample;
      sample.time = k * interval;
      sample.q_robot = robot_start.q;
      sample.target_rate = sample.relative_rate = state.w_IT_T.norm();
      sample.relative_speed = state.v_ICm.norm();
      sample.target_rpy = rollPitchYawFromRotation(state.R_IT);
      sample.X_IT = state.framePose(body);
      sample.base_rpy = base_rpy;
      const double mass = model.total_mass + body.mass;
      const Vec3 com = (model.total_mass * robot_momentum.com + body.mass * state.p_ICm) / mass;
      sample.linear_momentum = robot_momentum.linear + body.mass * state.v_ICm;
      sample.angular_momentum = robot_momentum.angular_about_com + angularMomentum(body, state) +
                                (state.p_ICm - com).cross(body.mass * state.v_ICm);
      sample.kinetic_energy = kineticEnergy(body, state);
      before.push_back(sample);
    }
    at_capture = torqueFreeMotion(body, start, scenario.drift_duration).state;

    // The arms wait at the grasp frames the handles reach at the capture
    // (inverse kinematics, base held), instead of a simulated approach.
    const ArmsAtHandles arms = armsAtHandles(model, target, setup, at_capture, robot_start.q);
    if (!arms.reached) {
      std::fprintf(stderr, "srexec: %s: arm %s cannot reach its handle at the capture (%.3g m, %.3g rad off)\n",
                   scenario.name.c_str(), arms.failed_arm.c_str(), arms.position_error, arms.angle_error);
      return kExitOutcome;
    }
    q.head(model.nq) = arms.q_robot;
    u.head(model.nv) = robot_start.u;
    setTargetState(closed, at_capture, q, u);
  }

  const CaptureDetumbleResult result = captureAndDetumble(
      closed, q, u, scenario.settings, [&](double t) {
        if (progress) progress(capture_time + t);
      });

  const int n = static_cast<int>(welds.size());
  StagedDirectory out(output_dir);
  writeFileAtomically(out.file("history.csv"),
                      captureHistoryCsv(before, result, capture_time, n, approach ? 1 : 0));
  writeJsonAtomically(out.file("summary.json"),
                      captureSummaryJson(scenario, result, n, approach ? &*approach : nullptr));
  writeFileAtomically(out.file("scenario.yaml"), readText(scenario_file));
  if (view) {
    // The target's box and grasp frames are given at its pose at the
    // capture and moved per frame by D = X_IT(t) X_IT(capture)^-1: its free
    // motion before, carried by the grasps after (the page's clearance is
    // against the box at the capture pose: scene_view.hpp).
    ConfigurationSamples samples;
    std::vector<Eigen::Isometry3d> motion;
    const Eigen::Isometry3d capture_inverse = at_capture.framePose(body).inverse();
    const auto add = [&](const DetumbleSample& s, double offset) {
      if (s.q_robot.size() != model.nq) return;
      samples.time.push_back(s.time + offset);
      samples.q.push_back(s.q_robot);
      motion.push_back(s.X_IT * capture_inverse);
    };
    for (const DetumbleSample& s : before) add(s, 0.0);
    for (const DetumbleSample& s : result.history) add(s, capture_time);
    if (!samples.q.empty()) {
      ViewScene scene;
      scene.title = "srexec: " + scenario.name;
      scene.world_motion = std::move(motion);
      Target geometry = target.geometry;
      const Eigen::Isometry3d X_IT_capture = at_capture.framePose(body);
      const Eigen::Isometry3d moved = X_IT_capture * target.geometry.X_IT.inverse();
      geometry.X_IT = X_IT_capture;
      scene.world.push_back(targetWorldObject(geometry));
      for (const Handle& handle : target.handles)
        scene.grasps.push_back({handle.arm, moved * target.graspPose(handle), moved * target.preGraspPose(handle)});
      scene.samples = std::move(samples);
      writeFileAtomically(out.file("view.html"), viewPage(model, scene).html);
    }
  }
  std::string error = "nothing to plot (fewer than two recorded instants)";
  const bool plotted = before.size() + result.history.size() >= 2 &&
                       runGnuplot(capturePlotScript(out.path(), "history.csv", n), error);
  out.commit(OutputCommit::completes_the_run);

  if (!quiet) {
    std::printf("srexec: %s: %s", scenario.name.c_str(), statusName(result.status));
    if (result.detumble_time >= 0.0) std::printf(" %.2f s after the capture", result.detumble_time);
    std::printf(" (%.1f s simulated, real-time factor %.1f)\n", scenario.settings.duration, result.real_time_factor);
    if (!result.message.empty()) std::printf("srexec: %s\n", result.message.c_str());
    if (approach)
      std::printf(
          "srexec: approach along %s: tracking %s, error %.2e rad at the closing; grasps closed at t = %.2f s "
          "(%s), largest tool-handle gap %.2e m\n",
          scenario.approach->scenario_file.c_str(), statusName(approach->run.status),
          approach->run.tracking.max_final_error, capture_time, approach->trigger.c_str(),
          result.capture.position_gap.empty()
              ? 0.0
              : *std::max_element(result.capture.position_gap.begin(), result.capture.position_gap.end()));
    std::printf("srexec: capture at t = %.2f s: target rate %.3f deg/s, closing speed up to %.3f m/s, energy lost "
                "%.4g J, momentum change %.1e kg m/s, %.1e kg m^2/s\n",
                capture_time, at_capture.w_IT_T.norm() * 180.0 / M_PI,
                result.capture.closing_speed.empty()
                    ? 0.0
                    : *std::max_element(result.capture.closing_speed.begin(), result.capture.closing_speed.end()),
                result.capture.energy_lost, result.capture.linear_momentum_change,
                result.capture.angular_momentum_change);
    std::printf("srexec: final target rate %.2e rad/s (tolerance %.0e), base attitude error %.2e rad (%.0e); "
                "peak torque joints %.2f N m, base %.2f N m, limits %s; peak grasp force %.2f N, internal %.3f N\n",
                result.final_target_rate, scenario.settings.rate_tolerance, result.final_attitude_error,
                scenario.settings.attitude_tolerance, result.peak_joint_torque, result.peak_base_torque,
                result.limits_respected ? "respected" : "EXCEEDED", result.peak_grasp_force,
                result.peak_internal_force);
    std::printf("srexec: loop drift %.1e m, %.1e rad; momentum drift linear %.1e kg m/s, angular balance %.1e "
                "kg m^2/s\n",
                result.max_position_drift, result.max_rotation_drift, result.linear_momentum_drift,
                result.angular_momentum_drift);
    std::printf("srexec: results in %s/ (history.csv, summary.json%s)\n", output_dir.c_str(),
                plotted ? ", plots *.png" : "");
  }
  if (!plotted) std::fprintf(stderr, "srexec: no plots: %s\n", error.c_str());
  return result.status == CaptureDetumbleResult::Status::Detumbled ? kExitOk : kExitOutcome;
}

}  // namespace srw::apps
