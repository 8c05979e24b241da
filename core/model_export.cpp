#include "core/model_export.hpp"

#include <Eigen/Eigenvalues>

#include <set>
#include <sstream>
#include <vector>

#include "core/rotation.hpp"

namespace srw {
namespace {

std::string escapeXml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Exported names: '/' becomes '_' (ROS tools dislike '/'), made unique by a
// numeric suffix where that mapping, or a link called "tool", would merge
// two names; escaped for XML attributes.
struct ExportNames {
  std::vector<std::string> body;  ///< per body (also its joint's name)
  std::vector<std::string> tool;  ///< per arm
};

ExportNames exportNames(const Model& model) {
  std::set<std::string> taken;
  auto unique = [&taken](std::string name) {
    for (char& c : name)
      if (c == '/') c = '_';
    std::string candidate = name;
    for (int suffix = 2; !taken.insert(candidate).second; ++suffix) candidate = name + "_" + std::to_string(suffix);
    return escapeXml(candidate);
  };
  ExportNames names;
  for (const Body& body : model.bodies) names.body.push_back(unique(body.name));
  for (const Arm& arm : model.arms) names.tool.push_back(unique(arm.name + "_tool"));
  return names;
}

std::string numbers(std::initializer_list<double> values) {
  std::ostringstream s;
  s.precision(17);
  bool first = true;
  for (double v : values) {
    s << (first ? "" : " ") << v;
    first = false;
  }
  return s.str();
}

std::string vec(const Vec3& v) { return numbers({v[0], v[1], v[2]}); }

// A rotation taking z onto `direction` (for cylinders along a segment).
Mat3 zOnto(const Vec3& direction) {
  return Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), direction.normalized()).toRotationMatrix();
}

void mjcfGeoms(std::ostringstream& out, const Body& body, const std::string& indent) {
  for (const CollisionShape& shape : body.collision) {
    out << indent;
    switch (shape.type) {
      case CollisionShape::Type::Capsule:
        out << "<geom type=\"capsule\" fromto=\"" << vec(shape.from) << " " << vec(shape.to) << "\" size=\""
            << numbers({shape.radius}) << "\"/>\n";
        break;
      case CollisionShape::Type::Cylinder: {
        const Vec3 half = 0.5 * shape.length * shape.axis;
        out << "<geom type=\"cylinder\" fromto=\"" << vec(shape.center - half) << " " << vec(shape.center + half)
            << "\" size=\"" << numbers({shape.radius}) << "\"/>\n";
        break;
      }
      case CollisionShape::Type::Box: {
        const Eigen::Vector4d q = quaternionFromRotation(shape.R_BodyShape);
        out << "<geom type=\"box\" pos=\"" << vec(shape.center) << "\" quat=\"" << numbers({q[0], q[1], q[2], q[3]})
            << "\" size=\"" << vec(0.5 * shape.size) << "\"/>\n";
        break;
      }
      case CollisionShape::Type::Sphere:
        out << "<geom type=\"sphere\" pos=\"" << vec(shape.center) << "\" size=\"" << numbers({shape.radius})
            << "\"/>\n";
        break;
    }
  }
}

// MJCF inertial attributes: principal frame (quat) and moments (diaginertia)
// from an exact eigen-decomposition. MuJoCo 2.2.2 diagonalises a
// `fullinertia` itself only to about 1e-6 relative.
std::string principalInertia(const Mat3& I) {
  const Eigen::SelfAdjointEigenSolver<Mat3> eigen(I);
  Mat3 R_BodyPrincipal = eigen.eigenvectors();
  if (R_BodyPrincipal.determinant() < 0) R_BodyPrincipal.col(2) *= -1.0;
  const Eigen::Vector4d q = quaternionFromRotation(R_BodyPrincipal);
  const Vec3 moments = eigen.eigenvalues();
  return "quat=\"" + numbers({q[0], q[1], q[2], q[3]}) + "\" diaginertia=\"" + vec(moments) + "\"";
}

void mjcfBody(std::ostringstream& out, const Model& model, const ExportNames& names, int k, int depth) {
  const Body& body = model.bodies[k];
  const std::string indent(2 * depth, ' ');
  const Eigen::Vector4d q = quaternionFromRotation(body.R_PJ);
  out << indent << "<body name=\"" << names.body[k] << "\" pos=\"" << vec(body.p_PJ) << "\" quat=\""
      << numbers({q[0], q[1], q[2], q[3]}) << "\">\n";
  const std::string inner(2 * depth + 2, ' ');
  if (k == 0)
    out << inner << "<freejoint name=\"" << names.body[k] << "\"/>\n";
  else
    out << inner << "<joint name=\"" << names.body[k] << "\" type=\"hinge\" axis=\"" << vec(body.axis_L)
        << "\"/>\n";
  out << inner << "<inertial pos=\"" << vec(body.p_LCm) << "\" mass=\"" << numbers({body.mass})
      << "\" " << principalInertia(body.I_Cm_L) << "/>\n";
  mjcfGeoms(out, body, inner);
  for (std::size_t a = 0; a < model.arms.size(); ++a)
    if (model.arms[a].bodies.back() == k)
      out << inner << "<site name=\"" << names.tool[a] << "\" pos=\"" << vec(model.arms[a].p_LTool) << "\"/>\n";
  for (std::size_t c = 0; c < model.bodies.size(); ++c)
    if (model.bodies[c].parent == k) mjcfBody(out, model, names, static_cast<int>(c), depth + 1);
  out << indent << "</body>\n";
}

void urdfInertial(std::ostringstream& out, const Body& body) {
  const Mat3& I = body.I_Cm_L;
  out << "    <inertial>\n      <origin xyz=\"" << vec(body.p_LCm) << "\" rpy=\"0 0 0\"/>\n"
      << "      <mass value=\"" << numbers({body.mass}) << "\"/>\n"
      << "      <inertia ixx=\"" << numbers({I(0, 0)}) << "\" ixy=\"" << numbers({I(0, 1)}) << "\" ixz=\""
      << numbers({I(0, 2)}) << "\" iyy=\"" << numbers({I(1, 1)}) << "\" iyz=\"" << numbers({I(1, 2)})
      << "\" izz=\"" << numbers({I(2, 2)}) << "\"/>\n    </inertial>\n";
}

void urdfCollision(std::ostringstream& out, const Vec3& origin, const Mat3& R, const std::string& geometry) {
  out << "    <collision>\n      <origin xyz=\"" << vec(origin) << "\" rpy=\"" << vec(rollPitchYawFromRotation(R))
      << "\"/>\n      <geometry>" << geometry << "</geometry>\n    </collision>\n";
}

void urdfGeoms(std::ostringstream& out, const Body& body) {
  for (const CollisionShape& shape : body.collision) {
    switch (shape.type) {
      case CollisionShape::Type::Capsule: {
        const Vec3 segment = shape.to - shape.from;
        const std::string sphere = "<sphere radius=\"" + numbers({shape.radius}) + "\"/>";
        if (segment.norm() > 0)
          urdfCollision(out, 0.5 * (shape.from + shape.to), zOnto(segment),
                        "<cylinder radius=\"" + numbers({shape.radius}) + "\" length=\"" +
                            numbers({segment.norm()}) + "\"/>");
        urdfCollision(out, shape.from, Mat3::Identity(), sphere);
        urdfCollision(out, shape.to, Mat3::Identity(), sphere);
        break;
      }
      case CollisionShape::Type::Cylinder:
        urdfCollision(out, shape.center, zOnto(shape.axis),
                      "<cylinder radius=\"" + numbers({shape.radius}) + "\" length=\"" +
                          numbers({shape.length}) + "\"/>");
        break;
      case CollisionShape::Type::Box:
        urdfCollision(out, shape.center, shape.R_BodyShape, "<box size=\"" + vec(shape.size) + "\"/>");
        break;
      case CollisionShape::Type::Sphere:
        urdfCollision(out, shape.center, Mat3::Identity(), "<sphere radius=\"" + numbers({shape.radius}) + "\"/>");
        break;
    }
  }
}

}  // namespace

std::string exportMjcf(const Model& model) {
  std::ostringstream out;
  out << "<!-- Exported by the space-robot workbench from " << escapeXml(model.source) << ". SI units. -->\n"
      << "<mujoco model=\"" << escapeXml(model.name) << "\">\n"
      << "  <compiler angle=\"radian\" inertiafromgeom=\"false\" balanceinertia=\"false\" boundmass=\"0\" "
         "boundinertia=\"0\"/>\n"
      << "  <option gravity=\"0 0 0\" timestep=\"0.001\" integrator=\"RK4\">\n"
      << "    <flag contact=\"disable\"/>\n  </option>\n"
      << "  <worldbody>\n";
  const ExportNames names = exportNames(model);
  mjcfBody(out, model, names, 0, 2);
  out << "  </worldbody>\n  <actuator>\n";
  for (std::size_t k = 1; k < model.bodies.size(); ++k)
    out << "    <motor name=\"" << names.body[k] << "\" joint=\"" << names.body[k]
        << "\" gear=\"1\"/>\n";
  out << "  </actuator>\n</mujoco>\n";
  return out.str();
}

std::string exportUrdf(const Model& model) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n<!-- Exported by the space-robot workbench from " << escapeXml(model.source)
      << ". SI units. The base is free-floating: add a floating root joint in the consuming tool. -->\n"
      << "<robot name=\"" << escapeXml(model.name) << "\">\n";
  const ExportNames names = exportNames(model);
  for (std::size_t k = 0; k < model.bodies.size(); ++k) {
    const Body& body = model.bodies[k];
    out << "  <link name=\"" << names.body[k] << "\">\n";
    urdfInertial(out, body);
    urdfGeoms(out, body);
    out << "  </link>\n";
    if (body.parent < 0) continue;
    const JointLimits& limits = body.limits;
    const bool bounded = limits.position_min && limits.position_max;
    out << "  <joint name=\"" << names.body[k] << "\" type=\"" << (bounded ? "revolute" : "continuous")
        << "\">\n    <parent link=\"" << names.body[body.parent] << "\"/>\n    <child link=\""
        << names.body[k] << "\"/>\n    <origin xyz=\"" << vec(body.p_PJ) << "\" rpy=\""
        << vec(rollPitchYawFromRotation(body.R_PJ)) << "\"/>\n    <axis xyz=\"" << vec(body.axis_L) << "\"/>\n";
    // Only the limits the robot file gives: URDF readers take a written 0 as
    // a real limit, so an unknown effort or velocity is left out.
    if (bounded || limits.torque || limits.rate) {
      out << "    <limit";
      if (bounded) out << " lower=\"" << numbers({*limits.position_min}) << "\" upper=\"" << numbers({*limits.position_max}) << "\"";
      if (limits.torque) out << " effort=\"" << numbers({*limits.torque}) << "\"";
      if (limits.rate) out << " velocity=\"" << numbers({*limits.rate}) << "\"";
      out << "/>\n";
    }
    out << "  </joint>\n";
  }
  for (std::size_t a = 0; a < model.arms.size(); ++a) {
    const Arm& arm = model.arms[a];
    out << "  <link name=\"" << names.tool[a] << "\"/>\n  <joint name=\"" << names.tool[a]
        << "\" type=\"fixed\">\n    <parent link=\"" << names.body[arm.bodies.back()]
        << "\"/>\n    <child link=\"" << names.tool[a] << "\"/>\n    <origin xyz=\"" << vec(arm.p_LTool)
        << "\" rpy=\"0 0 0\"/>\n  </joint>\n";
  }
  out << "</robot>\n";
  return out.str();
}

}  // namespace srw
