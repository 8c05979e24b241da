#include "campaign/campaign_sample.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "collision/collision_model.hpp"
#include "core/free_floating.hpp"
#include "core/output_file.hpp"
#include "core/rotation.hpp"
#include "planning/execution_check.hpp"

namespace srw {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

// A sample past its wall-time budget (thrown from the progress callbacks,
// caught by runSample).
class SampleTimedOut : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::uint64_t splitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }
json vector(const VecX& v) {
  json out = json::array();
  for (int i = 0; i < v.size(); ++i) out.push_back(number(v[i]));
  return out;
}

Vec3 draw3(const std::optional<Distribution>& d, std::mt19937_64& random) {
  Vec3 v = Vec3::Zero();
  if (d)
    for (int i = 0; i < 3; ++i) v[i] = d->sample(random);
  return v;
}

// The base case moved by the draw: the target (plan modes).
CaptureTarget perturbedTarget(const CaptureTarget& nominal, const SampleDraw& draw) {
  CaptureTarget target = nominal;
  Eigen::Isometry3d& X_IT = target.geometry.X_IT;
  X_IT.translation() += draw.target_position_offset;
  const double angle = draw.target_rotation_vector.norm();
  if (angle > 0.0) X_IT.linear() = X_IT.linear() * Eigen::AngleAxisd(angle, draw.target_rotation_vector / angle).toRotationMatrix();
  for (std::size_t h = 0; h < target.handles.size(); ++h) target.handles[h].p_TG += draw.handle_offsets[h];
  target.mass *= draw.target_mass_scale;
  target.I_Cm_T *= draw.target_inertia_scale;
  return target;
}

// The start attitude moved by the draw (roll, pitch, yaw added), at rest.
RobotState withAttitudeOffset(const RobotState& nominal, const Vec3& offset) {
  RobotState state = nominal;
  if (offset.isZero()) return state;
  const Eigen::Quaterniond q0(nominal.q[3], nominal.q[4], nominal.q[5], nominal.q[6]);
  const Vec3 rpy = rollPitchYawFromRotation(q0.normalized().toRotationMatrix()) + offset;
  state.q.segment<4>(3) = quaternionFromRotation(rotationFromRollPitchYaw(rpy));
  return state;
}

// Where the plant really starts: the joints offset and the base turning,
// with zero linear momentum (nothing pushed the system's centre of mass).
RobotState plantStart(const Model& model, const RobotState& planned, const SampleDraw& draw) {
  RobotState state = planned;
  state.q.tail(model.nj) += draw.joint_angle_offsets;
  if (!draw.start_angular_velocity.isZero()) {
    Data data(model);
    VecX nu = VecX::Zero(model.nv - 3);
    nu.head<3>() = draw.start_angular_velocity;
    nu.tail(model.nj) = planned.u.tail(model.nj);
    state.u = zeroLinearMomentumSpeeds(model, data, state.q, nu);
  }
  return state;
}

json parameters(const SampleDraw& draw) {
  double handle = 0.0;
  for (const Vec3& h : draw.handle_offsets) handle = std::max(handle, h.norm());
  const double scale = draw.sensor_actuator.torque_scale.size() ? (draw.sensor_actuator.torque_scale.array() - 1.0).abs().maxCoeff() : 0.0;
  return {{"target_position_offset_m", draw.target_position_offset.norm()},
          {"target_attitude_offset_rad", draw.target_rotation_vector.norm()},
          {"handle_offset_m", handle},
          {"target_mass_scale", draw.target_mass_scale},
          {"target_inertia_scale", draw.target_inertia_scale},
          {"start_attitude_offset_rad", draw.start_attitude_offset.norm()},
          {"start_attitude_rate_rad_s", draw.start_angular_velocity.norm()},
          {"joint_angle_offset_rad", draw.joint_angle_offsets.size() ? draw.joint_angle_offsets.cwiseAbs().maxCoeff() : 0.0},
          {"torque_scale_error", scale},
          {"control_delay_s", draw.control_delay}};
}

json dispersed(const SampleDraw& draw) {
  json handles = json::array();
  for (const Vec3& h : draw.handle_offsets) handles.push_back(vector(h));
  return {{"target_position_offset_m", vector(draw.target_position_offset)},
          {"target_rotation_vector_rad", vector(draw.target_rotation_vector)},
          {"handle_offsets_m", handles},
          {"start_attitude_offset_rad", vector(draw.start_attitude_offset)},
          {"start_angular_velocity_rad_s", vector(draw.start_angular_velocity)},
          {"joint_angle_offsets_rad", vector(draw.joint_angle_offsets)},
          {"torque_scale", vector(draw.sensor_actuator.torque_scale)},
          {"control_delay_periods", draw.sensor_actuator.delay_periods},
          {"noise_seed", draw.sensor_actuator.noise_seed}};
}

// The figures every record has (null until computed), so percentiles and
// sensitivities see the same keys in every record.
json emptyFigures() {
  json f = json::object();
  for (const char* key : {"plan_duration_s", "planned_final_drift_rad", "planned_min_clearance_m",
                          "executed_min_clearance_m", "final_position_error_m", "final_angle_error_rad",
                          "final_drift_rad", "settling_time_s", "peak_joint_torque_Nm", "peak_base_torque_Nm",
                          "peak_tracking_error_rad", "saturated_fraction", "sign_changes"})
    f[key] = nullptr;
  return f;
}

}  // namespace

std::uint64_t sampleSeed(std::uint64_t campaign_seed, std::uint64_t index) {
  std::uint64_t state = campaign_seed;
  const std::uint64_t a = splitMix64(state);
  state = a ^ index;
  splitMix64(state);  // decorrelates neighbouring indices
  return splitMix64(state);
}

SampleDraw drawSample(const Campaign& campaign, int index) {
  const Model& model = campaign.model;
  const Dispersions& d = campaign.dispersions;
  SampleDraw draw;
  draw.seed = sampleSeed(campaign.seed, static_cast<std::uint64_t>(index));
  std::mt19937_64 random(draw.seed);
  // Fixed order; an absent dispersion draws nothing.
  draw.target_position_offset = draw3(d.target_position, random);
  draw.target_rotation_vector = draw3(d.target_attitude, random);
  const std::size_t handles = campaign.target ? campaign.target->handles.size() : 0;
  for (std::size_t h = 0; h < handles; ++h) draw.handle_offsets.push_back(draw3(d.handle_offset, random));
  if (d.target_mass) draw.target_mass_scale = 1.0 + d.target_mass->sample(random);
  if (d.target_inertia) draw.target_inertia_scale = 1.0 + d.target_inertia->sample(random);
  draw.start_attitude_offset = draw3(d.start_attitude, random);
  draw.start_angular_velocity = draw3(d.start_attitude_rate, random);
  draw.joint_angle_offsets = VecX::Zero(model.nj);
  if (d.joint_angle_offset)
    for (int j = 0; j < model.nj; ++j) draw.joint_angle_offsets[j] = d.joint_angle_offset->sample(random);
  SensorActuatorModel& sa = draw.sensor_actuator;
  sa.angle_noise = d.angle_noise;
  sa.rate_noise = d.rate_noise;
  sa.noise_seed = random();
  if (d.torque_scale_error) {
    sa.torque_scale.resize(3 + model.nj);
    for (int i = 0; i < sa.torque_scale.size(); ++i) sa.torque_scale[i] = 1.0 + d.torque_scale_error->sample(random);
  }
  if (d.control_delay) {
    draw.control_delay = d.control_delay->sample(random);
    const double period = campaign.scenario ? campaign.scenario->controller.period : campaign.planner.execution.period;
    sa.delay_periods = static_cast<int>(std::lround(draw.control_delay / period));
  }
  return draw;
}

json runSample(const Campaign& campaign, int index, SampleDetails* details) {
  const auto start_time = Clock::now();
  const auto deadline = start_time + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>(campaign.sample_time_budget));
  const Model& model = campaign.model;
  json record = {{"sample", index}, {"outcome", "error"}, {"reason", ""}, {"failed", json::array()}};
  json figures = emptyFigures();
  std::vector<std::string> failed;
  auto fail = [&](const std::string& criterion, const std::string& why) {
    failed.push_back(criterion);
    if (record["reason"].get<std::string>().empty()) record["reason"] = criterion + ": " + why;
  };
  std::string stage = "draw";
  try {
    const SampleDraw draw = drawSample(campaign, index);
    record["seed"] = draw.seed;
    record["parameters"] = parameters(draw);
    record["dispersed"] = dispersed(draw);
    auto checkBudget = [&] {
      if (Clock::now() > deadline)
        throw SampleTimedOut("over its time budget of " + std::to_string(campaign.sample_time_budget) + " s (in " +
                             stage + ")");
    };
    const RobotState planned_start = withAttitudeOffset(campaign.start, draw.start_attitude_offset);
    const RobotState plant_start = plantStart(model, planned_start, draw);
    if (details) {
      details->plan_start = planned_start;
      details->plant_start = plant_start;
    }
    std::optional<Scenario> scenario;
    std::optional<CaptureTarget> target;
    std::shared_ptr<CapturePlan> plan;
    if (campaign.mode != CampaignMode::ExecuteOnly) {
      target = perturbedTarget(*campaign.target, draw);
      if (details) details->target = target;
      stage = "planning";
      CapturePlannerOptions options = campaign.planner;
      options.progress = [&](const std::string& planner_stage) {
        stage = "planning: " + planner_stage;
        checkBudget();
      };
      plan = std::make_shared<CapturePlan>(planCapture(model, *target, planned_start, options));
      if (details) details->plan = plan;
      json plan_record = {{"status", planStatusName(plan->status)}, {"message", plan->message}};
      if (plan->trajectory) {
        figures["plan_duration_s"] = number(plan->trajectory->duration());
        figures["planned_final_drift_rad"] = number(plan->plan_figures.final_drift);
        figures["planned_min_clearance_m"] = number(plan->plan_clearance.overall_minimum);
      }
      record["plan"] = plan_record;
      if (plan->status != PlanStatus::Success) {
        fail("plan", std::string(planStatusName(plan->status)) + (plan->message.empty() ? "" : ": " + plan->message));
      } else if (campaign.mode == CampaignMode::PlanAndExecute) {
        scenario = plan->execution_scenario;
      }
    } else {
      scenario = *campaign.scenario;
    }
    checkBudget();
    if (scenario) {
      stage = "execution";
      scenario->initial_state = plant_start;
      scenario->controller.sensor_actuator = draw.sensor_actuator;
      RunOptions run;
      run.record_history = true;
      run.conservation_checks = details != nullptr;  // the full srexec summary needs them
      run.progress = [&](double) { checkBudget(); };
      SimulationResult result = simulate(model, *scenario, run);
      stage = "verification";
      ExecutionCheck check;
      const ExecutionOptions& execution = campaign.planner.execution;
      if (target) {
        const CollisionModel full(model, {targetWorldObject(target->geometry)});
        std::vector<std::pair<std::string, std::string>> touching;
        for (const Handle& h : target->handles)
          touching.emplace_back(model.bodies[model.arms[h.arm].bodies.back()].name, target->geometry.name);
        const CollisionModel grasp = full.withAllowedPairs(touching);
        std::vector<GraspGoal> goals;
        for (const Handle& h : target->handles) goals.push_back({h.arm, target->graspPose(h)});
        check = checkExecutedMotion(model, result, full, grasp, plan->pregrasp_time, campaign.planner.margin,
                                    campaign.planner.resolution, goals, execution);
      } else {
        const CollisionModel self(model);
        check = checkExecutedMotion(model, result, self, self, scenario->simulation.duration, campaign.criteria.margin,
                                    campaign.planner.resolution, {}, execution);
      }
      double peak_joint = 0.0, peak_base = 0.0;
      for (std::size_t a = 0; a < result.torques.actuators.size(); ++a)
        (a < 3 ? peak_base : peak_joint) =
            std::max(a < 3 ? peak_base : peak_joint, result.torques.actuators[a].peak_applied);
      figures["executed_min_clearance_m"] = number(check.clearance.overall_minimum);
      figures["final_position_error_m"] = target ? number(check.final_position_error) : json(nullptr);
      figures["final_angle_error_rad"] = target ? number(check.final_angle_error) : json(nullptr);
      figures["final_drift_rad"] = number(check.final_drift);
      figures["settling_time_s"] = number(result.tracking.settling_time);
      figures["peak_joint_torque_Nm"] = peak_joint;
      figures["peak_base_torque_Nm"] = peak_base;
      figures["peak_tracking_error_rad"] = number(check.peak_tracking_error);
      figures["saturated_fraction"] = result.torques.saturated_fraction;
      figures["sign_changes"] = result.torques.sign_changes;
      record["execution"] = {{"status", statusName(result.status)}, {"message", result.message},
                             {"problem", check.problem}};
      if (result.status != SimulationResult::Status::Completed) {
        fail("execution_status", std::string(statusName(result.status)) + ": " + result.message);
      } else {
        if (!check.clearance.clear) fail("clearance", "not clear by the margin: " + check.clearance.violation);
        if (target && (check.final_position_error > execution.position_tolerance ||
                       check.final_angle_error > execution.angle_tolerance))
          fail("grasp", "ends " + std::to_string(check.final_position_error * 1e3) + " mm and " +
                            std::to_string(check.final_angle_error * 180.0 / 3.14159265358979323846) +
                            " deg from a grasp frame");
        if (!result.torques.limits_respected) fail("torque_limits", "an applied torque exceeds its limit");
        if (peak_joint > campaign.criteria.max_peak_joint_torque)
          fail("peak_joint_torque", std::to_string(peak_joint) + " N m");
        if (!(check.final_drift <= campaign.criteria.max_base_drift))
          fail("base_drift", std::to_string(check.final_drift) + " rad");
        if (std::isfinite(campaign.criteria.max_settling_time) &&
            !(result.tracking.settling_time <= campaign.criteria.max_settling_time))
          fail("settling", std::isnan(result.tracking.settling_time)
                               ? std::string("never settles in the band")
                               : std::to_string(result.tracking.settling_time) + " s");
      }
      if (details) {
        details->scenario = std::move(scenario);
        details->run = std::move(result);
      }
    }
    record["outcome"] = failed.empty() ? "success" : "failure";
  } catch (const SampleTimedOut& error) {
    record["outcome"] = "timed_out";
    record["reason"] = error.what();
    failed.push_back("time_budget");
  } catch (const std::exception& error) {
    record["outcome"] = "error";
    record["reason"] = "threw in " + stage + ": " + error.what();
    failed.push_back("error");
  }
  record["failed"] = failed;
  record["figures"] = figures;
  record["wall_time_s"] = std::chrono::duration<double>(Clock::now() - start_time).count();
  return record;
}

std::string recordLine(const nlohmann::json& record) {
  const std::string what = "the record of sample " + std::to_string(record.value("sample", -1));
  try {
    return finiteJsonText(record, what, -1);
  } catch (const NonFiniteOutput& error) {
    nlohmann::json failed;
    failed["sample"] = record.value("sample", -1);
    if (record.contains("seed")) failed["seed"] = record["seed"];
    failed["outcome"] = "error";
    failed["reason"] = error.what();
    return finiteJsonText(failed, what, -1);
  }
}

}  // namespace srw
