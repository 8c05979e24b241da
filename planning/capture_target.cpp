#include "planning/capture_target.hpp"

#include <cmath>

#include "core/input_bounds.hpp"
#include "core/robot_file.hpp"
#include "core/yaml_field.hpp"

namespace srw {
namespace {

// Inertia like a robot file's body: `about: com | origin`, `diagonal` or
// `matrix`; returned about the centre of mass.
Mat3 readInertia(const YamlField& field, double mass, const Vec3& p_TCm) {
  field.allowOnly({"about", "diagonal", "matrix"});
  bool about_origin = false;
  if (auto about = field.optional("about")) {
    const std::string value = about->string();
    if (value != "com" && value != "origin") about->fail("expected 'com' or 'origin'");
    about_origin = value == "origin";
  }
  if (field.has("diagonal") == field.has("matrix")) field.fail("give one of 'diagonal' or 'matrix'");
  Mat3 I = Mat3::Zero();
  if (auto diagonal = field.optional("diagonal")) {
    I.diagonal() = diagonal->vec3Within(bounds::kMaxInertia, "kg m^2");
  } else {
    const YamlField matrix = field["matrix"];
    if (matrix.size() != 3) matrix.fail("expected 3 rows");
    for (int r = 0; r < 3; ++r) I.row(r) = matrix.at(r).vec3Within(bounds::kMaxInertia, "kg m^2").transpose();
  }
  return centralInertia(mass, p_TCm, I, about_origin, field.file(), field.path());
}

Vec3 unitVector(const YamlField& field) {
  const Vec3 v = field.vec3();
  if (!(v.norm() > 1e-9)) field.fail("must be a non-zero direction");
  return v.normalized();
}

}  // namespace

const Handle* CaptureTarget::handleOfArm(int arm) const {
  for (const Handle& h : handles)
    if (h.arm == arm) return &h;
  return nullptr;
}

Eigen::Isometry3d CaptureTarget::graspPose(const Handle& handle) const {
  Eigen::Isometry3d X_TG = Eigen::Isometry3d::Identity();
  X_TG.linear() = handle.R_TG;
  X_TG.translation() = handle.p_TG;
  return geometry.X_IT * X_TG;
}

Eigen::Isometry3d CaptureTarget::preGraspPose(const Handle& handle) const {
  Eigen::Isometry3d X_IG = graspPose(handle);
  X_IG.translation() -= handle.standoff * approachDirection(handle);
  return X_IG;
}

Vec3 CaptureTarget::approachDirection(const Handle& handle) const {
  return geometry.X_IT.linear() * handle.approach_T;
}

CaptureTarget loadCaptureTarget(const Model& model, const std::string& file_name) {
  const YamlField root = loadYamlFile(file_name);
  root.allowOnly({"format", "name", "pose", "box", "mass", "com", "inertia", "handles", "twist"});
  checkFormat(root, "srw-target/1", FormatHeader::Required);

  CaptureTarget target;
  target.geometry = readTargetGeometry(root);
  target.mass = root["mass"].numberWithin(bounds::kMinMass, bounds::kMaxMass, "kg");
  if (auto com = root.optional("com")) target.p_TCm = com->vec3Within(bounds::kMaxBodyOffset, "m");
  target.I_Cm_T = readInertia(root["inertia"], target.mass, target.p_TCm);

  if (auto twist = root.optional("twist")) {
    // Numbers are finite by YamlField; the angular rate comes in one unit.
    if (!twist->node().IsMap()) twist->fail("must be a map {linear: [m/s], angular: [rad/s] | angular_deg: [deg/s]}");
    twist->allowOnly({"linear", "angular", "angular_deg"});
    if (auto linear = twist->optional("linear")) target.v_ICm = linear->vec3();
    if (twist->has("angular") && twist->has("angular_deg")) twist->fail("give angular or angular_deg, not both");
    if (auto angular = twist->optional("angular")) target.w_IT_I = angular->vec3();
    if (auto angular = twist->optional("angular_deg")) target.w_IT_I = angular->vec3() * (M_PI / 180.0);
  }

  const YamlField handles = root["handles"];
  if (handles.size() == 0) handles.fail("at least one handle is needed");
  for (std::size_t i = 0; i < handles.size(); ++i) {
    const YamlField entry = handles.at(i);
    entry.allowOnly({"arm", "point", "approach", "tool_x", "standoff"});
    Handle handle;
    const YamlField arm = entry["arm"];
    handle.arm_name = arm.string();
    for (std::size_t a = 0; a < model.arms.size(); ++a)
      if (model.arms[a].name == handle.arm_name) handle.arm = static_cast<int>(a);
    if (handle.arm < 0) arm.fail("no arm named '" + handle.arm_name + "' in the robot " + model.name);
    if (target.handleOfArm(handle.arm)) arm.fail("a second handle for arm '" + handle.arm_name + "'");
    handle.p_TG = entry["point"].vec3Within(bounds::kMaxBodyOffset, "m");
    handle.approach_T = unitVector(entry["approach"]);
    const YamlField tool_x = entry["tool_x"];
    Vec3 x = tool_x.vec3();
    x -= x.dot(handle.approach_T) * handle.approach_T;
    if (!(x.norm() > 1e-6 * std::max(1.0, tool_x.vec3().norm())))
      tool_x.fail("must not be parallel to the approach direction (and not zero)");
    x.normalize();
    const Vec3 z = -handle.approach_T;
    handle.R_TG.col(0) = x;
    handle.R_TG.col(1) = z.cross(x);
    handle.R_TG.col(2) = z;
    handle.standoff = entry["standoff"].numberWithin(0.0, bounds::kMaxGeometrySize, "m");
    target.handles.push_back(handle);
  }
  return target;
}

}  // namespace srw
