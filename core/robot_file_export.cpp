#include "core/robot_file_export.hpp"

#include <charconv>
#include <sstream>

#include "core/rotation.hpp"

namespace srw {
namespace {

// Shortest text that reads back to the same double.
std::string number(double value) {
  if (value == 0.0) return "0";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string vec(const Vec3& v) { return "[" + number(v[0]) + ", " + number(v[1]) + ", " + number(v[2]) + "]"; }

std::string quaternion(const Mat3& R) {
  const Eigen::Vector4d q = quaternionFromRotation(R);
  return "[" + number(q[0]) + ", " + number(q[1]) + ", " + number(q[2]) + ", " + number(q[3]) + "]";
}

// Double-quoted YAML scalar.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string inertia(const Mat3& I) {
  return "{about: com, matrix: [" + vec(I.row(0).transpose()) + ", " + vec(I.row(1).transpose()) + ", " +
         vec(I.row(2).transpose()) + "]}";
}

void collision(std::ostringstream& out, const std::vector<CollisionShape>& shapes, const std::string& indent) {
  if (shapes.empty()) return;
  out << indent << "collision:\n";
  for (const CollisionShape& shape : shapes) {
    out << indent << "  - {";
    switch (shape.type) {
      case CollisionShape::Type::Capsule:
        out << "shape: capsule, radius: " << number(shape.radius) << ", from: " << vec(shape.from)
            << ", to: " << vec(shape.to);
        break;
      case CollisionShape::Type::Cylinder:
        out << "shape: cylinder, radius: " << number(shape.radius) << ", length: " << number(shape.length)
            << ", center: " << vec(shape.center) << ", axis: " << vec(shape.axis);
        break;
      case CollisionShape::Type::Box:
        out << "shape: box, size: " << vec(shape.size) << ", center: " << vec(shape.center)
            << ", quaternion: " << quaternion(shape.R_BodyShape);
        break;
      case CollisionShape::Type::Sphere:
        out << "shape: sphere, radius: " << number(shape.radius) << ", center: " << vec(shape.center);
        break;
    }
    out << "}\n";
  }
}

void massProperties(std::ostringstream& out, const Body& body, const std::string& indent) {
  out << indent << "mass: " << number(body.mass) << "\n"
      << indent << "com: " << vec(body.p_LCm) << "\n"
      << indent << "inertia: " << inertia(body.I_Cm_L) << "\n";
}

}  // namespace

std::string exportRobotFile(const Model& model, const std::vector<std::string>& notes) {
  std::ostringstream out;
  out << "# Written by the space-robot workbench from " << model.source << ".\n"
      << "# SI units, radians. Link frames: origin at the joint; the joint frame is the parent's\n"
      << "# rotated by the joint's quaternion [w, x, y, z], the axis is given in it.\n";
  for (const std::string& note : notes) out << "# note: " << note << "\n";
  out << "format: srw-robot/1\nname: " << quoted(model.name) << "\n";
  const Body& base = model.bodies[0];
  out << "base:\n  name: " << quoted(base.name) << "\n";
  massProperties(out, base, "  ");
  collision(out, base.collision, "  ");
  out << "arms:\n";
  for (const Arm& arm : model.arms) {
    const Body& first = model.bodies[arm.bodies.front()];
    out << "  - name: " << quoted(arm.name) << "\n"
        << "    mount: {position: " << vec(first.p_PJ) << ", quaternion: " << quaternion(first.R_PJ) << "}\n"
        << "    tool_point: " << vec(arm.p_LTool) << "\n    links:\n";
    for (std::size_t j = 0; j < arm.bodies.size(); ++j) {
      const Body& body = model.bodies[arm.bodies[j]];
      const std::string prefix = arm.name + "/";
      const std::string name = body.name.compare(0, prefix.size(), prefix) == 0 ? body.name.substr(prefix.size()) : body.name;
      out << "      - name: " << quoted(name) << "\n        joint: {offset: " << (j == 0 ? vec(Vec3::Zero()) : vec(body.p_PJ));
      if (j > 0 && !body.R_PJ.isIdentity(0.0)) out << ", quaternion: " << quaternion(body.R_PJ);
      out << ", axis: " << vec(body.axis_L);
      const JointLimits& limits = body.limits;
      std::string written;
      if (limits.position_min && limits.position_max)
        written += "position: [" + number(*limits.position_min) + ", " + number(*limits.position_max) + "]";
      if (limits.rate) written += (written.empty() ? "" : ", ") + std::string("rate: ") + number(*limits.rate);
      if (limits.torque) written += (written.empty() ? "" : ", ") + std::string("torque: ") + number(*limits.torque);
      if (!written.empty()) out << ", limits: {" << written << "}";
      out << "}\n";
      massProperties(out, body, "        ");
      collision(out, body.collision, "        ");
    }
    if (!arm.allowed_collisions.empty()) {
      out << "    allowed_collisions:\n";
      for (const auto& [a, b] : arm.allowed_collisions) out << "      - [" << quoted(a) << ", " << quoted(b) << "]\n";
    }
  }
  return out.str();
}

}  // namespace srw
