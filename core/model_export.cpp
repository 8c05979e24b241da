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

// Exported names (one mapping for URDF, SRDF and MJCF, see the README):
// body "arm1/link1" -> link "arm1_link1" ('/' becomes '_': ROS tools and
// SDFormat read '/' as a namespace separator), its joint "arm1_joint1"
// (k-th joint of the arm, 1-based), tool point "arm1_tool" with joint
// "arm1_tool_joint" (the tool link's name + "_joint"). Links and joints
// share one name space (SDFormat refuses a joint named like a link), made
// unique by a numeric suffix where the mapping would merge two names;
// escaped for XML attributes.
struct ExportNames {
  std::vector<std::string> body;        ///< per body: its link (MJCF body)
  std::vector<std::string> joint;       ///< per body: its joint (empty for the base)
  std::vector<std::string> tool;        ///< per arm: the tool link (MJCF site)
  std::vector<std::string> tool_joint;  ///< per arm: the fixed joint of the tool link
  std::string virtual_joint;            ///< SRDF's floating joint of the base
};

ExportNames exportNames(const Model& model) {
  std::set<std::string> taken;
  auto uniqueRaw = [&taken](std::string name) {
    for (char& c : name)
      if (c == '/') c = '_';
    std::string candidate = name;
    for (int suffix = 2; !taken.insert(candidate).second; ++suffix) candidate = name + "_" + std::to_string(suffix);
    return candidate;
  };
  auto unique = [&uniqueRaw](const std::string& name) { return escapeXml(uniqueRaw(name)); };
  ExportNames names;
  // Links first, so a link keeps its name when a joint name would collide.
  for (const Body& body : model.bodies) names.body.push_back(unique(body.name));
  std::vector<std::string> raw_tool;
  for (const Arm& arm : model.arms) raw_tool.push_back(uniqueRaw(arm.name + "_tool"));
  for (const std::string& tool : raw_tool) names.tool.push_back(escapeXml(tool));
  names.joint.assign(model.bodies.size(), "");
  for (const Arm& arm : model.arms)
    for (std::size_t j = 0; j < arm.bodies.size(); ++j)
      names.joint[arm.bodies[j]] = unique(arm.name + "_joint" + std::to_string(j + 1));
  for (const std::string& tool : raw_tool) names.tool_joint.push_back(unique(tool + "_joint"));
  names.virtual_joint = unique("floating_base");
  return names;
}

// The pairs the collision checker never tests (collision/collision_model.hpp):
// bodies sharing a joint, and each arm's allowed pairs. Body indices.
std::vector<std::pair<int, int>> neverCheckedPairs(const Model& model) {
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t k = 1; k < model.bodies.size(); ++k) pairs.emplace_back(model.bodies[k].parent, static_cast<int>(k));
  for (const Arm& arm : model.arms)
    for (const auto& [first, second] : arm.allowed_collisions)
      pairs.emplace_back(model.bodyIndex(arm.name + "/" + first), model.bodyIndex(arm.name + "/" + second));
  return pairs;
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
  {
    out << inner << "<joint name=\"" << names.joint[k] << "\" type=\"hinge\" axis=\"" << vec(body.axis_L) << "\"";
    // Written explicitly: MuJoCo 2.2.2 ignores a range unless limited="true".
    if (body.limits.position_min && body.limits.position_max)
      out << " limited=\"true\" range=\"" << numbers({*body.limits.position_min, *body.limits.position_max}) << "\"";
    out << "/>\n";
  }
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

// `element` is "collision" or "visual" (the same shapes, in a plain material).
void urdfShape(std::ostringstream& out, const std::string& element, const Vec3& origin, const Mat3& R,
               const std::string& geometry) {
  out << "    <" << element << ">\n      <origin xyz=\"" << vec(origin) << "\" rpy=\"" << vec(rollPitchYawFromRotation(R))
      << "\"/>\n      <geometry>" << geometry << "</geometry>\n"
      << (element == "visual" ? "      <material name=\"srw_body\"/>\n" : "") << "    </" << element << ">\n";
}

void urdfGeoms(std::ostringstream& out, const Body& body, const std::string& element) {
  for (const CollisionShape& shape : body.collision) {
    switch (shape.type) {
      case CollisionShape::Type::Capsule: {
        const Vec3 segment = shape.to - shape.from;
        const std::string sphere = "<sphere radius=\"" + numbers({shape.radius}) + "\"/>";
        if (segment.norm() > 0)
          urdfShape(out, element, 0.5 * (shape.from + shape.to), zOnto(segment),
                        "<cylinder radius=\"" + numbers({shape.radius}) + "\" length=\"" +
                            numbers({segment.norm()}) + "\"/>");
        urdfShape(out, element, shape.from, Mat3::Identity(), sphere);
        urdfShape(out, element, shape.to, Mat3::Identity(), sphere);
        break;
      }
      case CollisionShape::Type::Cylinder:
        urdfShape(out, element, shape.center, zOnto(shape.axis),
                      "<cylinder radius=\"" + numbers({shape.radius}) + "\" length=\"" +
                          numbers({shape.length}) + "\"/>");
        break;
      case CollisionShape::Type::Box:
        urdfShape(out, element, shape.center, shape.R_BodyShape, "<box size=\"" + vec(shape.size) + "\"/>");
        break;
      case CollisionShape::Type::Sphere:
        urdfShape(out, element, shape.center, Mat3::Identity(), "<sphere radius=\"" + numbers({shape.radius}) + "\"/>");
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
  out << "  </worldbody>\n";
  // Never-checked pairs as excludes, so enabling contacts keeps the
  // collision checker's pairs (MuJoCo already skips parent-child pairs;
  // they are written anyway so the list is complete).
  out << "  <contact>\n";
  for (const auto& [first, second] : neverCheckedPairs(model))
    out << "    <exclude body1=\"" << names.body[first] << "\" body2=\"" << names.body[second] << "\"/>\n";
  out << "  </contact>\n  <actuator>\n";
  for (std::size_t k = 1; k < model.bodies.size(); ++k) {
    out << "    <motor name=\"" << names.joint[k] << "\" joint=\"" << names.joint[k] << "\" gear=\"1\"";
    if (const auto& torque = model.bodies[k].limits.torque)
      out << " ctrllimited=\"true\" ctrlrange=\"" << numbers({-*torque, *torque}) << "\" forcelimited=\"true\" forcerange=\""
          << numbers({-*torque, *torque}) << "\"";
    out << "/>\n";
  }
  out << "  </actuator>\n</mujoco>\n";
  return out.str();
}

std::string exportUrdf(const Model& model) {
  std::ostringstream out;
  const ExportNames names = exportNames(model);
  out << "<?xml version=\"1.0\"?>\n<!-- Exported by the space-robot workbench from " << escapeXml(model.source)
      << ". SI units.\n"
         "     The root link '" << names.body[0] << "' is the FREE-FLYING spacecraft base. URDF has no floating root\n"
         "     joint: MuJoCo, KDL and MoveIt without a virtual joint fix it to the world. The SRDF exported with\n"
         "     this file declares the floating virtual joint '" << names.virtual_joint << "'.\n"
         "     Names: body 'arm/link' is link 'arm_link', its joint 'arm_jointK' (K-th joint of the arm), the\n"
         "     tool point link 'arm_tool' (zero mass) on joint 'arm_tool_joint'.\n"
         "     Limits: an effort or velocity the robot file does not give is written as "
      << numbers({kUrdfUnknownLimit}) << " (urdfdom needs both, and cannot read inf). -->\n"
      << "<robot name=\"" << escapeXml(model.name) << "\">\n"
      << "  <material name=\"srw_body\">\n    <color rgba=\"0.7 0.7 0.75 1\"/>\n  </material>\n";
  for (std::size_t k = 0; k < model.bodies.size(); ++k) {
    const Body& body = model.bodies[k];
    out << "  <link name=\"" << names.body[k] << "\">\n";
    urdfInertial(out, body);
    urdfGeoms(out, body, "visual");
    urdfGeoms(out, body, "collision");
    out << "  </link>\n";
    if (body.parent < 0) continue;
    const JointLimits& limits = body.limits;
    const bool bounded = limits.position_min && limits.position_max;
    out << "  <joint name=\"" << names.joint[k] << "\" type=\"" << (bounded ? "revolute" : "continuous")
        << "\">\n    <parent link=\"" << names.body[body.parent] << "\"/>\n    <child link=\""
        << names.body[k] << "\"/>\n    <origin xyz=\"" << vec(body.p_PJ) << "\" rpy=\""
        << vec(rollPitchYawFromRotation(body.R_PJ)) << "\"/>\n    <axis xyz=\"" << vec(body.axis_L) << "\"/>\n";
    // urdfdom refuses a <limit> without both effort and velocity, and a
    // revolute joint without a <limit>; an unknown one is written large.
    if (bounded || limits.torque || limits.rate) {
      out << "    <limit";
      if (bounded) out << " lower=\"" << numbers({*limits.position_min}) << "\" upper=\"" << numbers({*limits.position_max}) << "\"";
      out << " effort=\"" << numbers({limits.torque.value_or(kUrdfUnknownLimit)}) << "\" velocity=\""
          << numbers({limits.rate.value_or(kUrdfUnknownLimit)}) << "\"/>\n";
    }
    out << "  </joint>\n";
  }
  for (std::size_t a = 0; a < model.arms.size(); ++a) {
    const Arm& arm = model.arms[a];
    // A zero inertial: without one DART gives the link 1 kg.
    out << "  <link name=\"" << names.tool[a] << "\">\n    <inertial>\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n"
        << "      <mass value=\"0\"/>\n      <inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/>\n"
        << "    </inertial>\n  </link>\n  <joint name=\"" << names.tool_joint[a]
        << "\" type=\"fixed\">\n    <parent link=\"" << names.body[arm.bodies.back()]
        << "\"/>\n    <child link=\"" << names.tool[a] << "\"/>\n    <origin xyz=\"" << vec(arm.p_LTool)
        << "\" rpy=\"0 0 0\"/>\n  </joint>\n";
  }
  out << "</robot>\n";
  return out.str();
}

std::string exportSrdf(const Model& model) {
  std::ostringstream out;
  const ExportNames names = exportNames(model);
  out << "<?xml version=\"1.0\"?>\n<!-- Exported by the space-robot workbench from " << escapeXml(model.source)
      << ": the semantic description (MoveIt) of the URDF exported with it. -->\n"
      << "<robot name=\"" << escapeXml(model.name) << "\">\n"
      << "  <!-- The base is free-flying in orbit. -->\n"
      << "  <virtual_joint name=\"" << names.virtual_joint << "\" type=\"floating\" parent_frame=\"world\" child_link=\""
      << names.body[0] << "\"/>\n";
  for (std::size_t a = 0; a < model.arms.size(); ++a)
    out << "  <group name=\"" << escapeXml(model.arms[a].name) << "\">\n    <chain base_link=\"" << names.body[0]
        << "\" tip_link=\"" << names.tool[a] << "\"/>\n  </group>\n";
  for (const auto& [first, second] : neverCheckedPairs(model)) {
    const bool adjacent = model.bodies[second].parent == first || model.bodies[first].parent == second;
    out << "  <disable_collisions link1=\"" << names.body[first] << "\" link2=\"" << names.body[second]
        << "\" reason=\"" << (adjacent ? "Adjacent" : "User") << "\"/>\n";
  }
  out << "</robot>\n";
  return out.str();
}

}  // namespace srw
