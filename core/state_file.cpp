#include "core/state_file.hpp"

#include "core/input_bounds.hpp"
#include "core/kinematics.hpp"
#include "core/rotation.hpp"

namespace srw {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

// Joint values given per arm ([[arm 1...], [arm 2...]]) or once for every
// arm (`all_arms: [...]`, for robots whose arms have equal joint counts).
void readJointValues(const Model& model, const YamlField& joints, const std::string& key,
                     double scale, double max_abs, const char* unit, Eigen::Ref<VecX> out) {
  // The bound applies in the file's unit: max_abs in SI, divided by scale.
  auto check = [&](const YamlField& list, std::size_t j) { list.at(j).numberWithin(-max_abs / scale, max_abs / scale, unit); };
  const std::string all_key = "all_arms_" + key;
  if (joints.has(key) && joints.has(all_key)) joints.fail("give '" + key + "' or '" + all_key + "', not both");
  if (auto per_arm = joints.optional(key)) {
    if (per_arm->size() != model.arms.size())
      per_arm->fail("expected one list per arm (" + std::to_string(model.arms.size()) + "), got " +
                    std::to_string(per_arm->size()));
    for (std::size_t a = 0; a < model.arms.size(); ++a) {
      const Arm& arm = model.arms[a];
      const std::vector<double> values = per_arm->at(a).numbers(static_cast<int>(arm.bodies.size()));
      for (std::size_t j = 0; j < values.size(); ++j) {
        check(per_arm->at(a), j);
        out[arm.first_joint + j] = values[j] * scale;
      }
    }
  } else if (auto all = joints.optional(all_key)) {
    for (const Arm& arm : model.arms)
      if (arm.bodies.size() != model.arms.front().bodies.size())
        all->fail("'" + all_key + "' needs arms with equal joint counts; give '" + key + "' per arm");
    for (const Arm& arm : model.arms) {
      const std::vector<double> values = all->numbers(static_cast<int>(arm.bodies.size()));
      for (std::size_t j = 0; j < values.size(); ++j) {
        check(*all, j);
        out[arm.first_joint + j] = values[j] * scale;
      }
    }
  }
}

}  // namespace

RobotState readRobotState(const Model& model, const YamlField& map) {
  RobotState state{neutralConfiguration(model), VecX::Zero(model.nv)};
  if (auto base = map.optional("base")) {
    base->allowOnly({"position", "attitude_quaternion", "attitude_rpy", "attitude_rpy_deg", "velocity",
                     "angular_velocity", "angular_velocity_deg"});
    if (auto p = base->optional("position")) state.q.head<3>() = p->vec3Within(bounds::kMaxPosition, "m");
    int attitudes = base->has("attitude_quaternion") + base->has("attitude_rpy") + base->has("attitude_rpy_deg");
    if (attitudes > 1) base->fail("give one of attitude_quaternion, attitude_rpy, attitude_rpy_deg");
    if (auto quat = base->optional("attitude_quaternion")) {
      const std::vector<double> v = quat->numbers(4);
      Eigen::Vector4d w_xyz(v[0], v[1], v[2], v[3]);
      if (!(w_xyz.stableNorm() > 1e-12)) quat->fail("quaternion [w, x, y, z] must be non-zero");
      state.q.segment<4>(3) = w_xyz.stableNormalized();
    }
    if (auto rpy = base->optional("attitude_rpy"))
      state.q.segment<4>(3) = quaternionFromRotation(rotationFromRollPitchYaw(rpy->vec3()));
    if (auto rpy = base->optional("attitude_rpy_deg"))
      state.q.segment<4>(3) = quaternionFromRotation(rotationFromRollPitchYaw(rpy->vec3() * kDegree));
    if (auto v = base->optional("velocity")) state.u.head<3>() = v->vec3Within(bounds::kMaxLinearVelocity, "m/s");
    if (base->has("angular_velocity") && base->has("angular_velocity_deg"))
      base->fail("give angular_velocity (rad/s) or angular_velocity_deg, not both");
    if (auto w = base->optional("angular_velocity"))
      state.u.segment<3>(3) = w->vec3Within(bounds::kMaxAngularRate, "rad/s");
    if (auto w = base->optional("angular_velocity_deg"))
      state.u.segment<3>(3) = w->vec3Within(bounds::kMaxAngularRate / kDegree, "deg/s") * kDegree;
  }
  if (auto joints = map.optional("joints")) {
    joints->allowOnly({"unit", "positions", "rates", "all_arms_positions", "all_arms_rates"});
    const YamlField unit_field = (*joints)["unit"];
    const std::string unit = unit_field.string();
    if (unit != "deg" && unit != "rad") unit_field.fail("expected 'deg' or 'rad', got '" + unit + "'");
    const double scale = unit == "deg" ? kDegree : 1.0;
    readJointValues(model, *joints, "positions", scale, bounds::kMaxJointAngle, unit == "deg" ? "deg" : "rad",
                    state.q.tail(model.nj));
    readJointValues(model, *joints, "rates", scale, bounds::kMaxAngularRate, unit == "deg" ? "deg/s" : "rad/s",
                    state.u.tail(model.nj));
  }
  return state;
}

RobotState loadStateFile(const Model& model, const std::string& file_name) {
  const YamlField root = loadYamlFile(file_name);
  root.allowOnly({"format", "base", "joints"});
  checkFormat(root, "srw-state/1", FormatHeader::Optional);
  return readRobotState(model, root);
}

}  // namespace srw
