#include "core/robot_file.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>

#include "core/input_bounds.hpp"
#include "core/rotation.hpp"
#include "core/urdf_import.hpp"
#include "core/yaml_field.hpp"

namespace srw {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string formatMoments(const Vec3& m) {
  std::ostringstream s;
  s.precision(6);
  s << m[0] << ", " << m[1] << ", " << m[2];
  return s.str();
}

Mat3 readInertiaMatrix(const YamlField& inertia) {
  if (inertia.has("diagonal") == inertia.has("matrix"))
    inertia.fail("give exactly one of 'diagonal' [Ixx, Iyy, Izz] or 'matrix' (3 rows of 3)");
  if (auto diagonal = inertia.optional("diagonal"))
    return diagonal->vec3Within(bounds::kMaxInertia, "kg m^2").asDiagonal();
  const YamlField rows = inertia["matrix"];
  if (rows.size() != 3) rows.fail("expected 3 rows of 3 numbers");
  Mat3 I;
  for (int r = 0; r < 3; ++r) I.row(r) = rows.at(r).vec3Within(bounds::kMaxInertia, "kg m^2").transpose();
  return I;
}

Vec3 readAxis(const YamlField& field, const std::string& what) {
  const Vec3 axis = field.vec3();
  const double norm = axis.norm();
  if (!(norm > 1e-12)) field.fail(what + " must be non-zero");
  return axis / norm;
}

Mat3 readOrientation(const YamlField& map, const std::string& what) {
  const bool rpy = map.has("rpy_deg"), quat = map.has("quaternion");
  if (rpy && quat) map.fail(what + ": give either 'rpy_deg' or 'quaternion', not both");
  if (rpy) return rotationFromRollPitchYaw(map["rpy_deg"].vec3() * (kPi / 180.0));
  if (quat) {
    const YamlField field = map["quaternion"];
    const std::vector<double> v = field.numbers(4);
    Eigen::Quaterniond q(v[0], v[1], v[2], v[3]);
    if (!(q.coeffs().stableNorm() > 1e-12)) field.fail("quaternion [w, x, y, z] must be non-zero");
    return Eigen::Quaterniond(q.coeffs().stableNormalized()).toRotationMatrix();
  }
  return Mat3::Identity();
}

// A radius or length of a collision shape: positive, within the limits FCL
// computes honestly (core/input_bounds.hpp).
double geometrySize(const YamlField& field) {
  field.positiveNumber();
  return field.numberWithin(bounds::kMinGeometrySize, bounds::kMaxGeometrySize, "m");
}

std::vector<CollisionShape> readCollision(const YamlField& list) {
  std::vector<CollisionShape> shapes;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlField item = list.at(i);
    const std::string kind = item["shape"].string();
    CollisionShape shape;
    if (kind == "capsule") {
      item.allowOnly({"shape", "radius", "from", "to"});
      shape.type = CollisionShape::Type::Capsule;
      shape.radius = geometrySize(item["radius"]);
      shape.from = item["from"].vec3Within(bounds::kMaxBodyOffset, "m");
      shape.to = item["to"].vec3Within(bounds::kMaxBodyOffset, "m");
    } else if (kind == "cylinder") {
      item.allowOnly({"shape", "radius", "length", "center", "axis"});
      shape.type = CollisionShape::Type::Cylinder;
      shape.radius = geometrySize(item["radius"]);
      shape.length = geometrySize(item["length"]);
      shape.center = item.has("center") ? item["center"].vec3Within(bounds::kMaxBodyOffset, "m") : Vec3::Zero();
      shape.axis = item.has("axis") ? readAxis(item["axis"], "cylinder axis") : Vec3::UnitZ();
    } else if (kind == "box") {
      item.allowOnly({"shape", "size", "center", "rpy_deg", "quaternion"});
      shape.type = CollisionShape::Type::Box;
      const YamlField size = item["size"];
      shape.size = size.vec3();
      if (!(shape.size.minCoeff() > 0.0)) size.fail("box edge lengths must be positive");
      for (int k = 0; k < 3; ++k) size.at(k).numberWithin(bounds::kMinGeometrySize, bounds::kMaxGeometrySize, "m");
      shape.center = item.has("center") ? item["center"].vec3Within(bounds::kMaxBodyOffset, "m") : Vec3::Zero();
      shape.R_BodyShape = readOrientation(item, "box");
    } else if (kind == "sphere") {
      item.allowOnly({"shape", "radius", "center"});
      shape.type = CollisionShape::Type::Sphere;
      shape.radius = geometrySize(item["radius"]);
      shape.center = item.has("center") ? item["center"].vec3Within(bounds::kMaxBodyOffset, "m") : Vec3::Zero();
    } else {
      item["shape"].fail("unknown shape '" + kind + "' (expected capsule, cylinder, box or sphere)");
    }
    shapes.push_back(shape);
  }
  return shapes;
}

JointLimits readLimits(const YamlField& map, JointLimits limits) {
  map.allowOnly({"position", "position_deg", "rate", "rate_deg", "torque"});
  if (map.has("position") && map.has("position_deg"))
    map.fail("give either 'position' (rad) or 'position_deg', not both");
  for (const char* key : {"position", "position_deg"}) {
    if (auto field = map.optional(key)) {
      const std::vector<double> range = field->numbers(2);
      const double scale = std::string(key) == "position_deg" ? kPi / 180.0 : 1.0;
      if (!(range[0] < range[1]))
        field->fail("expected [min, max] with min < max, got [" + field->at(0).string() + ", " +
                    field->at(1).string() + "]");
      limits.position_min = range[0] * scale;
      limits.position_max = range[1] * scale;
    }
  }
  if (map.has("rate") && map.has("rate_deg")) map.fail("give either 'rate' (rad/s) or 'rate_deg', not both");
  if (auto field = map.optional("rate")) limits.rate = field->positiveNumber();
  if (auto field = map.optional("rate_deg")) limits.rate = field->positiveNumber() * kPi / 180.0;
  if (auto field = map.optional("torque")) limits.torque = field->positiveNumber();
  return limits;
}

// Mass, centre of mass and central inertia of a body map (base or link).
void readMassProperties(const YamlField& map, Body& body, bool default_about_origin) {
  body.mass = map["mass"].positiveNumber();
  map["mass"].numberWithin(bounds::kMinMass, bounds::kMaxMass, "kg");
  if (map.has("com") == map.has("static_moment"))
    map.fail("give exactly one of 'com' (m) or 'static_moment' (kg m)");
  body.p_LCm = map.has("com") ? map["com"].vec3Within(bounds::kMaxBodyOffset, "m")
                              : Vec3(map["static_moment"].vec3Within(bounds::kMaxBodyOffset * bounds::kMaxMass, "kg m") / body.mass);
  if (!map.has("com") && !(body.p_LCm.cwiseAbs().maxCoeff() <= bounds::kMaxBodyOffset))
    map["static_moment"].fail("puts the centre of mass beyond the workbench's limit of " +
                              std::to_string(bounds::kMaxBodyOffset) + " m (core/input_bounds.hpp)");
  const YamlField inertia = map["inertia"];
  inertia.allowOnly({"about", "diagonal", "matrix"});
  bool about_origin = default_about_origin;
  if (auto about = inertia.optional("about")) {
    const std::string where = about->string();
    if (where != "origin" && where != "com")
      about->fail("expected 'origin' (the body frame origin, a link's hinge) or 'com'");
    about_origin = where == "origin";
  }
  body.I_Cm_L = centralInertia(body.mass, body.p_LCm, readInertiaMatrix(inertia), about_origin,
                               inertia.file(), inertia.path());
}

// arms[i].urdf: {file, base_link, tip_link}: the arm's links from a URDF
// (core/urdf_import.hpp), base_link placed at the mount. The tool point, if
// given, is in the tip_link frame; the arm's joint_limits fill the limits
// the URDF does not give. Warnings (what the URDF loses) go to stderr.
void appendUrdfArm(const YamlField& urdf, const Vec3& p_BMount, const Mat3& R_BMount, const JointLimits& arm_limits,
                   const std::optional<YamlField>& tool_point, Model& model, Arm& arm, std::set<std::string>& link_names) {
  urdf.allowOnly({"file", "base_link", "tip_link"});
  std::filesystem::path file = urdf["file"].string();
  if (file.is_relative()) file = std::filesystem::path(urdf.file()).parent_path() / file;
  const UrdfChain chain = readUrdfChain(file.string(), urdf["base_link"].string(), urdf["tip_link"].string());
  for (const std::string& warning : chain.warnings) std::cerr << "warning: " << warning << "\n";
  const int first = static_cast<int>(model.bodies.size());
  for (const Body& link : chain.links) {
    Body body = link;
    link_names.insert(link.name);
    body.name = arm.name + "/" + link.name;
    body.arm = static_cast<int>(model.arms.size());
    body.parent = link.parent < 0 ? 0 : first + link.parent;
    if (link.parent < 0) {
      body.p_PJ = p_BMount + R_BMount * link.p_PJ;
      body.R_PJ = R_BMount * link.R_PJ;
    }
    JointLimits& limits = body.limits;
    if (!limits.position_min) limits.position_min = arm_limits.position_min;
    if (!limits.position_max) limits.position_max = arm_limits.position_max;
    if (!limits.rate) limits.rate = arm_limits.rate;
    if (!limits.torque) limits.torque = arm_limits.torque;
    arm.bodies.push_back(static_cast<int>(model.bodies.size()));
    model.bodies.push_back(body);
  }
  arm.p_LTool = chain.p_LastTip + chain.R_LastTip * (tool_point ? tool_point->vec3() : Vec3::Zero());
}

}  // namespace

Mat3 centralInertia(double mass, const Vec3& p_LCm, const Mat3& I, bool about_origin,
                    const std::string& file, const std::string& field) {
  const double scale = std::max(I.cwiseAbs().maxCoeff(), 1e-300);
  if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
    throw InputError(file, field, "inertia matrix is not symmetric");
  // Parallel-axis theorem: I_origin = I_com + m (|c|^2 1 - c c^T).
  const Mat3 shift = mass * (p_LCm.squaredNorm() * Mat3::Identity() - p_LCm * p_LCm.transpose());
  Mat3 central = about_origin ? Mat3(I - shift) : I;
  central = 0.5 * (central + central.transpose()).eval();
  // Solved on the matrix scaled to unit size: Eigen's 3x3 solver squares
  // entries, and 1e308 would overflow into NaN moments.
  const double magnitude = std::max(central.cwiseAbs().maxCoeff(), 1e-300);
  const Vec3 moments = magnitude * Eigen::SelfAdjointEigenSolver<Mat3>(central / magnitude).eigenvalues();
  const std::string where = about_origin ? " (about the centre of mass, from the given inertia about the origin)" : "";
  if (!(moments.minCoeff() > 0.0))
    throw InputError(file, field,
                     "inertia is not positive definite" + where + ": principal moments " +
                         formatMoments(moments) + " kg m^2");
  const double tolerance = 1e-9 * moments.sum();
  if (moments[2] > moments[0] + moments[1] + tolerance)
    throw InputError(file, field,
                     "inertia violates the triangle inequality" + where + ": principal moments " +
                         formatMoments(moments) + " kg m^2, the largest exceeds the sum of the others");
  return central;
}

Model loadRobotFile(const std::string& file_name) {
  const YamlField root = loadYamlFile(file_name);
  root.allowOnly({"format", "name", "base", "arms"});
  checkFormat(root, "srw-robot/1", FormatHeader::Optional);

  Model model;
  model.source = file_name;
  model.name = root["name"].string();

  const YamlField base = root["base"];
  base.allowOnly({"name", "mass", "com", "static_moment", "inertia", "collision"});
  Body base_body;
  base_body.name = base.has("name") ? base["name"].string() : "base";
  readMassProperties(base, base_body, /*default_about_origin=*/false);
  if (base_body.p_LCm.norm() > 1e-12)
    throw InputError(file_name, base.path() + (base.has("com") ? ".com" : ".static_moment"),
                     "the base frame's origin must be the base centre of mass (project convention): "
                     "give [0, 0, 0] and express the mount points relative to it");
  if (auto collision = base.optional("collision")) base_body.collision = readCollision(*collision);
  model.bodies.push_back(base_body);

  const YamlField arms = root["arms"];
  if (arms.size() == 0) arms.fail("a robot needs at least one arm");
  std::set<std::string> arm_names;
  for (std::size_t a = 0; a < arms.size(); ++a) {
    const YamlField arm_field = arms.at(a);
    arm_field.allowOnly({"name", "mount", "tool_point", "joint_limits", "allowed_collisions", "links", "urdf"});
    Arm arm;
    arm.name = arm_field["name"].string();
    if (!arm_names.insert(arm.name).second) arm_field["name"].fail("duplicate arm name '" + arm.name + "'");
    const YamlField mount = arm_field["mount"];
    mount.allowOnly({"position", "rpy_deg", "quaternion"});
    const Vec3 p_BMount = mount["position"].vec3Within(bounds::kMaxBodyOffset, "m");
    const Mat3 R_BMount = readOrientation(mount, "mount");
    arm.first_joint = static_cast<int>(model.bodies.size()) - 1;
    JointLimits arm_limits;
    if (auto limits = arm_field.optional("joint_limits")) arm_limits = readLimits(*limits, arm_limits);
    std::set<std::string> link_names;
    if (auto urdf = arm_field.optional("urdf")) {
      if (arm_field.has("links")) arm_field.fail("give either 'links' or 'urdf', not both");
      appendUrdfArm(*urdf, p_BMount, R_BMount, arm_limits, arm_field.optional("tool_point"), model, arm, link_names);
    } else {
      arm.p_LTool = arm_field["tool_point"].vec3Within(bounds::kMaxBodyOffset, "m");
      const YamlField links = arm_field["links"];
      if (links.size() == 0) links.fail("an arm needs at least one link");
      for (std::size_t j = 0; j < links.size(); ++j) {
        const YamlField link = links.at(j);
        link.allowOnly({"name", "joint", "mass", "com", "static_moment", "inertia", "collision"});
        Body body;
        const std::string link_name = link["name"].string();
        if (!link_names.insert(link_name).second) link["name"].fail("duplicate link name '" + link_name + "'");
        body.name = arm.name + "/" + link_name;
        body.arm = static_cast<int>(a);
        body.parent = j == 0 ? 0 : static_cast<int>(model.bodies.size()) - 1;
        const YamlField joint = link["joint"];
        joint.allowOnly({"offset", "axis", "limits", "rpy_deg", "quaternion"});
        const Vec3 offset = joint["offset"].vec3Within(bounds::kMaxBodyOffset, "m");
        // Optional: the joint frame's axes in the parent at q = 0 (a URDF
        // joint origin's rpy); the axis is given in that frame.
        const Mat3 R_joint = readOrientation(joint, "joint");
        body.p_PJ = j == 0 ? Vec3(p_BMount + R_BMount * offset) : offset;
        body.R_PJ = j == 0 ? Mat3(R_BMount * R_joint) : R_joint;
        body.axis_L = readAxis(joint["axis"], "joint axis");
        body.limits = joint.has("limits") ? readLimits(joint["limits"], arm_limits) : arm_limits;
        readMassProperties(link, body, /*default_about_origin=*/true);
        if (auto collision = link.optional("collision")) body.collision = readCollision(*collision);
        arm.bodies.push_back(static_cast<int>(model.bodies.size()));
        model.bodies.push_back(body);
      }
    }
    if (auto allowed = arm_field.optional("allowed_collisions")) {
      for (std::size_t p = 0; p < allowed->size(); ++p) {
        const YamlField pair = allowed->at(p);
        if (pair.size() != 2) pair.fail("expected a pair [link_a, link_b]");
        const std::string first = pair.at(0).string(), second = pair.at(1).string();
        for (const std::string& name : {first, second})
          if (!link_names.count(name)) pair.fail("no link named '" + name + "' in arm '" + arm.name + "'");
        if (first == second) pair.fail("a link cannot be paired with itself ('" + first + "')");
        arm.allowed_collisions.emplace_back(first, second);
      }
    }
    model.arms.push_back(arm);
  }
  model.finalize();
  return model;
}

}  // namespace srw
