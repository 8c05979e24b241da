#include "core/model_export.hpp"

#include <sstream>

#include "core/rotation.hpp"

namespace srw {
namespace {

std::string xmlName(const std::string& name) {
  std::string out = name;
  for (char& c : out)
    if (c == '/') c = '_';
  return out;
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

std::string fullInertia(const Mat3& I) {
  return numbers({I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)});
}

void mjcfBody(std::ostringstream& out, const Model& model, int k, int depth) {
  const Body& body = model.bodies[k];
  const std::string indent(2 * depth, ' ');
  const Eigen::Vector4d q = quaternionFromRotation(body.R_PJ);
  out << indent << "<body name=\"" << xmlName(body.name) << "\" pos=\"" << vec(body.p_PJ) << "\" quat=\""
      << numbers({q[0], q[1], q[2], q[3]}) << "\">\n";
  const std::string inner(2 * depth + 2, ' ');
  if (k == 0)
    out << inner << "<freejoint name=\"" << xmlName(body.name) << "\"/>\n";
  else
    out << inner << "<joint name=\"" << xmlName(body.name) << "\" type=\"hinge\" axis=\"" << vec(body.axis_L)
        << "\"/>\n";
  out << inner << "<inertial pos=\"" << vec(body.p_LCm) << "\" mass=\"" << numbers({body.mass})
      << "\" fullinertia=\"" << fullInertia(body.I_Cm_L) << "\"/>\n";
  mjcfGeoms(out, body, inner);
  for (const Arm& arm : model.arms)
    if (arm.bodies.back() == k)
      out << inner << "<site name=\"" << xmlName(arm.name) << "_tool\" pos=\"" << vec(arm.p_LTool) << "\"/>\n";
  for (std::size_t c = 0; c < model.bodies.size(); ++c)
    if (model.bodies[c].parent == k) mjcfBody(out, model, static_cast<int>(c), depth + 1);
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
  out << "<!-- Exported by the space-robot workbench from " << model.source << ". SI units. -->\n"
      << "<mujoco model=\"" << model.name << "\">\n"
      << "  <compiler angle=\"radian\" inertiafromgeom=\"false\" balanceinertia=\"false\" boundmass=\"0\" "
         "boundinertia=\"0\"/>\n"
      << "  <option gravity=\"0 0 0\" timestep=\"0.001\" integrator=\"RK4\">\n"
      << "    <flag contact=\"disable\"/>\n  </option>\n"
      << "  <worldbody>\n";
  mjcfBody(out, model, 0, 2);
  out << "  </worldbody>\n  <actuator>\n";
  for (std::size_t k = 1; k < model.bodies.size(); ++k)
    out << "    <motor name=\"" << xmlName(model.bodies[k].name) << "\" joint=\"" << xmlName(model.bodies[k].name)
        << "\" gear=\"1\"/>\n";
  out << "  </actuator>\n</mujoco>\n";
  return out.str();
}

std::string exportUrdf(const Model& model) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n<!-- Exported by the space-robot workbench from " << model.source
      << ". SI units. The base is free-floating: add a floating root joint in the consuming tool. -->\n"
      << "<robot name=\"" << model.name << "\">\n";
  for (const Body& body : model.bodies) {
    out << "  <link name=\"" << xmlName(body.name) << "\">\n";
    urdfInertial(out, body);
    urdfGeoms(out, body);
    out << "  </link>\n";
    if (body.parent < 0) continue;
    const JointLimits& limits = body.limits;
    const bool bounded = limits.position_min && limits.position_max;
    out << "  <joint name=\"" << xmlName(body.name) << "\" type=\"" << (bounded ? "revolute" : "continuous")
        << "\">\n    <parent link=\"" << xmlName(model.bodies[body.parent].name) << "\"/>\n    <child link=\""
        << xmlName(body.name) << "\"/>\n    <origin xyz=\"" << vec(body.p_PJ) << "\" rpy=\""
        << vec(rollPitchYawFromRotation(body.R_PJ)) << "\"/>\n    <axis xyz=\"" << vec(body.axis_L) << "\"/>\n";
    if (bounded || limits.torque || limits.rate) {
      out << "    <limit";
      if (bounded) out << " lower=\"" << numbers({*limits.position_min}) << "\" upper=\"" << numbers({*limits.position_max}) << "\"";
      out << " effort=\"" << numbers({limits.torque.value_or(0.0)}) << "\" velocity=\""
          << numbers({limits.rate.value_or(0.0)}) << "\"/>\n";
    }
    out << "  </joint>\n";
  }
  for (const Arm& arm : model.arms) {
    out << "  <link name=\"" << xmlName(arm.name) << "_tool\"/>\n  <joint name=\"" << xmlName(arm.name)
        << "_tool\" type=\"fixed\">\n    <parent link=\"" << xmlName(model.bodies[arm.bodies.back()].name)
        << "\"/>\n    <child link=\"" << xmlName(arm.name) << "_tool\"/>\n    <origin xyz=\"" << vec(arm.p_LTool)
        << "\" rpy=\"0 0 0\"/>\n  </joint>\n";
  }
  out << "</robot>\n";
  return out.str();
}

}  // namespace srw
