#include "collision/target_file.hpp"

#include "core/input_bounds.hpp"
#include "core/rotation.hpp"

namespace srw {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

Mat3 readAttitude(const YamlField& pose) {
  const int given = pose.has("attitude_quaternion") + pose.has("attitude_rpy") + pose.has("attitude_rpy_deg");
  if (given > 1) pose.fail("give one of attitude_quaternion, attitude_rpy, attitude_rpy_deg");
  if (auto quat = pose.optional("attitude_quaternion")) {
    const std::vector<double> v = quat->numbers(4);
    const Eigen::Quaterniond q(v[0], v[1], v[2], v[3]);
    if (!(q.coeffs().stableNorm() > 1e-12)) quat->fail("quaternion [w, x, y, z] must be non-zero");
    return Eigen::Quaterniond(q.coeffs().stableNormalized()).toRotationMatrix();
  }
  if (auto rpy = pose.optional("attitude_rpy")) return rotationFromRollPitchYaw(rpy->vec3());
  if (auto rpy = pose.optional("attitude_rpy_deg")) return rotationFromRollPitchYaw(rpy->vec3() * kDegree);
  return Mat3::Identity();
}

}  // namespace

Target readTargetGeometry(const YamlField& root) {
  Target target;
  target.source = root.file();
  if (auto name = root.optional("name")) {
    target.name = name->string();
    if (target.name.empty()) name->fail("must not be empty");
  }
  const YamlField pose = root["pose"];
  pose.allowOnly({"position", "attitude_quaternion", "attitude_rpy", "attitude_rpy_deg"});
  target.X_IT.translation() = pose["position"].vec3Within(bounds::kMaxPosition, "m");
  target.X_IT.linear() = readAttitude(pose);
  const YamlField box = root["box"];
  box.allowOnly({"size", "center"});
  const YamlField size = box["size"];
  target.box_size = size.vec3();
  if (!(target.box_size.minCoeff() > 0.0)) size.fail("box edge lengths must be positive");
  for (int i = 0; i < 3; ++i) size.at(i).numberWithin(bounds::kMinGeometrySize, bounds::kMaxGeometrySize, "m");
  if (auto center = box.optional("center")) target.p_TBox = center->vec3Within(bounds::kMaxBodyOffset, "m");
  return target;
}

Target loadTargetFile(const std::string& file_name) {
  const YamlField root = loadYamlFile(file_name);
  // mass, com, inertia, handles: the capture extension (planning/), read there.
  root.allowOnly({"format", "name", "pose", "box", "mass", "com", "inertia", "handles", "twist"});
  checkFormat(root, "srw-target/1", FormatHeader::Required);
  return readTargetGeometry(root);
}

WorldObject targetWorldObject(const Target& target) {
  WorldObject object;
  object.name = target.name;
  object.shape.type = CollisionShape::Type::Box;
  object.shape.size = target.box_size;
  object.shape.center = target.X_IT * target.p_TBox;
  object.shape.R_BodyShape = target.X_IT.linear();
  return object;
}

}  // namespace srw
