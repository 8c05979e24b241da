#include "core/urdf_import.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/input_error.hpp"
#include "core/model_export.hpp"
#include "core/robot_file.hpp"

namespace srw {
namespace {

// A rigid transform T_AB: B's axes (R) and origin (p) in A.
struct Transform {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  Transform operator*(const Transform& B) const { return {R * B.R, R * B.p + p}; }
};

Transform fromPose(const urdf::Pose& pose) {
  const urdf::Rotation& r = pose.rotation;
  return {Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix(),
          Vec3(pose.position.x, pose.position.y, pose.position.z)};
}

Vec3 toVec(const urdf::Vector3& v) { return Vec3(v.x, v.y, v.z); }

// Collects urdfdom's messages (it reports through console_bridge, then
// returns null) so the InputError can carry them.
class CapturedMessages : public console_bridge::OutputHandler {
 public:
  CapturedMessages() : previous_(console_bridge::getOutputHandler()) { console_bridge::useOutputHandler(this); }
  ~CapturedMessages() override { console_bridge::useOutputHandler(previous_); }
  CapturedMessages(const CapturedMessages&) = delete;
  CapturedMessages& operator=(const CapturedMessages&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) text_ += (text_.empty() ? "" : "; ") + text;
  }
  const std::string& text() const { return text_; }

 private:
  console_bridge::OutputHandler* previous_;
  std::string text_;
};

// Mass properties of several parts in one frame, summed at the end.
struct MassParts {
  struct Part {
    double mass;
    Vec3 com;
    Mat3 I_com;
  };
  std::vector<Part> parts;
  double mass() const {
    double m = 0.0;
    for (const Part& part : parts) m += part.mass;
    return m;
  }
  Vec3 com() const {
    Vec3 first = Vec3::Zero();
    for (const Part& part : parts) first += part.mass * part.com;
    return first / mass();
  }
  // About the combined centre of mass (parallel-axis theorem per part).
  Mat3 inertia() const {
    const Vec3 c = com();
    Mat3 I = Mat3::Zero();
    for (const Part& part : parts) {
      const Vec3 d = part.com - c;
      I += part.I_com + part.mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
    }
    return I;
  }
};

// What a link and the links fixed to it contribute to one body.
struct MergedLinks {
  MassParts mass;
  std::vector<CollisionShape> shapes;
  std::map<std::string, Transform> T_BodyLink;  ///< every merged link
  /// Moving joints leaving the merged links, with their parent link's pose.
  std::vector<std::pair<urdf::JointConstSharedPtr, Transform>> moving;
  std::vector<std::string> leaves;  ///< merged links with no child joint, other than the first
};

class UrdfFile {
 public:
  explicit UrdfFile(const std::string& file_name) : file(file_name) {
    std::ifstream in(file_name);
    if (!in) throw InputError(file_name, "", "cannot open the file");
    std::stringstream text;
    text << in.rdbuf();
    const std::string xml = text.str();
    {
      const CapturedMessages messages;
      try {
        model = urdf::parseURDF(xml);
      } catch (const std::exception& e) {
        throw InputError(file_name, "", std::string("urdfdom refused the file: ") + e.what());
      }
      if (!model)
        throw InputError(file_name, "",
                         "urdfdom refused the file: " + (messages.text().empty() ? "no reason given" : messages.text()));
    }
    // urdfdom keeps joints in a map by name: document order comes from the
    // XML (tinyxml, which urdfdom itself uses), as do the tags it skips.
    TiXmlDocument document;
    document.Parse(xml.c_str());
    std::map<std::string, int> ignored;
    if (const TiXmlElement* robot = document.RootElement())
      for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
        const std::string tag = e->Value();
        if (tag == "joint" && e->Attribute("name"))
          joint_order.emplace(e->Attribute("name"), static_cast<int>(joint_order.size()));
        else if (tag == "link" && e->Attribute("name"))
          readCapsules(*e);
        else if (tag != "link" && tag != "material")
          ++ignored[tag];
      }
    for (const auto& [tag, count] : ignored)
      warnings.push_back(file + ": " + std::to_string(count) + " <" + tag + "> element" + (count > 1 ? "s" : "") +
                         " ignored (only links, joints and materials are read)");
  }

  InputError error(const std::string& where, const std::string& problem) const { return InputError(file, where, problem); }

  urdf::LinkConstSharedPtr link(const std::string& name, const std::string& role) const {
    const urdf::LinkConstSharedPtr found = model->getLink(name);
    if (!found) throw error("", role + ": no link named '" + name + "'");
    return found;
  }

  /// `link` and every link reached from it through fixed joints, in the
  /// frame of `link` (T_BodyLink of `link` given).
  MergedLinks merge(const urdf::Link& first, const Transform& T_BodyFirst) {
    MergedLinks merged;
    addLink(first, T_BodyFirst, merged, true);
    std::sort(merged.moving.begin(), merged.moving.end(), [this](const auto& a, const auto& b) {
      return order(a.first->name) < order(b.first->name);
    });
    return merged;
  }

  /// A moving body for `joint`, whose parent link has pose T_BodyParent in
  /// the previous body (or the mount).
  Body movingBody(const urdf::Joint& joint, const Transform& T_PreviousParent) const {
    const std::string where = "joint '" + joint.name + "'";
    if (joint.type != urdf::Joint::REVOLUTE && joint.type != urdf::Joint::CONTINUOUS) {
      const char* type = joint.type == urdf::Joint::PRISMATIC ? "prismatic"
                         : joint.type == urdf::Joint::PLANAR  ? "planar"
                         : joint.type == urdf::Joint::FLOATING ? "floating"
                                                               : "of unknown type";
      throw error(where, std::string("is ") + type +
                             ": an arm takes only revolute, continuous and fixed joints (make it fixed, or cut the "
                             "chain before it)");
    }
    Body body;
    body.name = joint.child_link_name;
    const Transform T = T_PreviousParent * fromPose(joint.parent_to_joint_origin_transform);
    body.p_PJ = T.p;
    body.R_PJ = T.R;
    const Vec3 axis = toVec(joint.axis);
    if (!(axis.norm() > 1e-12)) throw error(where, "axis must be non-zero");
    body.axis_L = axis / axis.norm();
    if (const urdf::JointLimitsSharedPtr& limits = joint.limits) {
      if (joint.type == urdf::Joint::REVOLUTE) {
        if (!(limits->lower < limits->upper))
          throw error(where, "revolute joint needs lower < upper, got lower " + number(limits->lower) + ", upper " +
                                 number(limits->upper) + " (use a fixed or continuous joint)");
        body.limits.position_min = limits->lower;
        body.limits.position_max = limits->upper;
      }
      body.limits.torque = rateOrEffort(limits->effort, where, "effort");
      body.limits.rate = rateOrEffort(limits->velocity, where, "velocity");
    }
    if (joint.mimic)
      warnings.push_back(file + ": " + where + " mimics '" + joint.mimic->joint_name +
                         "': imported as an independent joint");
    if (joint.dynamics && (joint.dynamics->damping != 0.0 || joint.dynamics->friction != 0.0))
      warnings.push_back(file + ": " + where + ": damping and friction dropped (the model has none)");
    return body;
  }

  /// Sets the body's mass properties and shapes from merged links.
  void finishBody(Body& body, const MergedLinks& merged) const {
    body.collision = merged.shapes;
    const std::string where = "link '" + body.name + "'";
    const double mass = merged.mass.mass();
    if (!(mass > 0.0))
      throw error(where, "has no mass (with the links fixed to it); every body of the model needs a positive mass");
    body.mass = mass;
    body.p_LCm = merged.mass.com();
    body.I_Cm_L = centralInertia(mass, body.p_LCm, merged.mass.inertia(), false, file,
                                 where + " (with the links fixed to it)");
  }

  void warnAboutMeshes() {
    if (meshes.empty()) return;
    std::string list;
    for (const std::string& mesh : meshes) list += (list.empty() ? "" : ", ") + mesh;
    warnings.push_back(file + ": mesh collision" + (meshes.size() > 1 ? "s" : "") +
                       " skipped (only box, cylinder and sphere are carried over): " + list);
  }

  const std::string file;
  urdf::ModelInterfaceSharedPtr model;
  mutable std::vector<std::string> warnings;

 private:
  static std::string number(double value) {
    std::ostringstream s;
    s.precision(17);
    s << value;
    return s.str();
  }

  std::optional<double> rateOrEffort(double value, const std::string& where, const std::string& what) const {
    if (!std::isfinite(value) || value < 0.0) throw error(where, what + " limit must be positive, got " + number(value));
    if (value == 0.0) {
      warnings.push_back(file + ": " + where + ": " + what + " 0 read as 'not given'");
      return std::nullopt;
    }
    if (value >= kUrdfUnknownLimit) return std::nullopt;
    return value;
  }

  int order(const std::string& joint_name) const {
    const auto it = joint_order.find(joint_name);
    return it == joint_order.end() ? static_cast<int>(joint_order.size()) : it->second;
  }

  void addLink(const urdf::Link& link, const Transform& T_BodyLink, MergedLinks& merged, bool first) {
    merged.T_BodyLink[link.name] = T_BodyLink;
    const std::string where = "link '" + link.name + "'";
    if (const urdf::InertialSharedPtr& inertial = link.inertial) {
      if (!std::isfinite(inertial->mass) || inertial->mass < 0.0)
        throw error(where, "mass must be positive, got " + number(inertial->mass));
      Mat3 I;
      I << inertial->ixx, inertial->ixy, inertial->ixz, inertial->ixy, inertial->iyy, inertial->iyz, inertial->ixz,
          inertial->iyz, inertial->izz;
      if (!I.allFinite()) throw error(where + " <inertia>", "entries must be finite numbers");
      if (inertial->mass > 0.0) {
        // Validated in the inertial frame, where the file gives it.
        centralInertia(inertial->mass, Vec3::Zero(), I, false, file, where + " <inertia>");
        const Transform T = T_BodyLink * fromPose(inertial->origin);
        merged.mass.parts.push_back({inertial->mass, T.p, T.R * I * T.R.transpose()});
      } else if (I.cwiseAbs().maxCoeff() > 0.0) {
        warnings.push_back(file + ": " + where + ": zero mass with a non-zero inertia; inertia ignored");
      }
    }
    addShapes(link, T_BodyLink, merged.shapes);
    if (!first && link.child_joints.empty()) merged.leaves.push_back(link.name);
    for (const urdf::JointSharedPtr& joint : link.child_joints) {
      if (joint->type == urdf::Joint::FIXED) {
        const urdf::LinkConstSharedPtr child = model->getLink(joint->child_link_name);
        addLink(*child, T_BodyLink * fromPose(joint->parent_to_joint_origin_transform), merged, false);
      } else {
        merged.moving.emplace_back(joint, T_BodyLink);
      }
    }
  }

  void addShapes(const urdf::Link& link, const Transform& T_BodyLink, std::vector<CollisionShape>& shapes) {
    const std::string where = "link '" + link.name + "' <collision>";
    std::vector<CollisionShape> own;
    std::vector<bool> plain_sphere;  // sphere with no rotation question: for capsule detection
    for (const urdf::CollisionSharedPtr& collision : link.collision_array) {
      if (!collision || !collision->geometry) continue;
      const Transform T = T_BodyLink * fromPose(collision->origin);
      CollisionShape shape;
      shape.center = T.p;
      switch (collision->geometry->type) {
        case urdf::Geometry::SPHERE: {
          const auto& sphere = static_cast<const urdf::Sphere&>(*collision->geometry);
          shape.type = CollisionShape::Type::Sphere;
          shape.radius = positive(sphere.radius, where, "sphere radius");
          break;
        }
        case urdf::Geometry::BOX: {
          const auto& box = static_cast<const urdf::Box&>(*collision->geometry);
          shape.type = CollisionShape::Type::Box;
          shape.size = Vec3(positive(box.dim.x, where, "box size x"), positive(box.dim.y, where, "box size y"),
                            positive(box.dim.z, where, "box size z"));
          shape.R_BodyShape = T.R;
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& cylinder = static_cast<const urdf::Cylinder&>(*collision->geometry);
          shape.type = CollisionShape::Type::Cylinder;
          shape.radius = positive(cylinder.radius, where, "cylinder radius");
          shape.length = positive(cylinder.length, where, "cylinder length");
          shape.axis = T.R.col(2);
          break;
        }
        case urdf::Geometry::MESH: {
          const auto& mesh = static_cast<const urdf::Mesh&>(*collision->geometry);
          meshes.push_back("link '" + link.name + "' (" + mesh.filename + ")");
          continue;
        }
      }
      own.push_back(shape);
    }
    // The exporter's capsule: a cylinder, then spheres of its radius on its
    // end-face centres.
    for (std::size_t i = 0; i < own.size(); ++i) {
      const CollisionShape& c = own[i];
      if (c.type == CollisionShape::Type::Cylinder && i + 2 < own.size()) {
        const CollisionShape &a = own[i + 1], &b = own[i + 2];
        const Vec3 half = 0.5 * c.length * c.axis;
        const double tolerance = 1e-12 * std::max(1.0, c.center.norm() + c.length);
        const auto near = [tolerance](const Vec3& x, const Vec3& y) { return (x - y).norm() <= tolerance; };
        if (a.type == CollisionShape::Type::Sphere && b.type == CollisionShape::Type::Sphere &&
            a.radius == c.radius && b.radius == c.radius && near(a.center, c.center - half) &&
            near(b.center, c.center + half)) {
          CollisionShape capsule;
          capsule.type = CollisionShape::Type::Capsule;
          capsule.radius = c.radius;
          capsule.from = a.center;
          capsule.to = b.center;
          shapes.push_back(capsule);
          i += 2;
          continue;
        }
      }
      shapes.push_back(c);
    }
    const auto found = capsules.find(link.name);
    if (found == capsules.end()) return;
    for (const Capsule& capsule : found->second) {
      const Transform T = T_BodyLink * capsule.T_LinkCapsule;
      CollisionShape shape;
      shape.type = CollisionShape::Type::Capsule;
      shape.radius = capsule.radius;
      shape.from = T.p - 0.5 * capsule.length * T.R.col(2);
      shape.to = T.p + 0.5 * capsule.length * T.R.col(2);
      shapes.push_back(shape);
    }
  }

  double positive(double value, const std::string& where, const std::string& what) const {
    if (!(value > 0.0) || !std::isfinite(value)) throw error(where, what + " must be positive, got " + number(value));
    return value;
  }

  // urdfdom 3 silently drops a <capsule> collision (a newer URDF extension:
  // radius, length of the cylindrical part along the collision frame's z);
  // read here from the XML and added to the link's shapes.
  void readCapsules(const TiXmlElement& link) {
    const std::string name = link.Attribute("name");
    for (const TiXmlElement* c = link.FirstChildElement("collision"); c; c = c->NextSiblingElement("collision")) {
      const TiXmlElement* geometry = c->FirstChildElement("geometry");
      const TiXmlElement* shape = geometry ? geometry->FirstChildElement() : nullptr;
      if (!shape) continue;
      const std::string kind = shape->Value();
      if (kind == "box" || kind == "cylinder" || kind == "sphere" || kind == "mesh") continue;
      if (kind != "capsule") {
        warnings.push_back(file + ": link '" + name + "': <collision> with unknown geometry <" + kind +
                           "> dropped (urdfdom skips it)");
        continue;
      }
      const TiXmlElement* capsule = shape;
      const std::string where = "link '" + name + "' <collision>";
      Transform T;
      if (const TiXmlElement* origin = c->FirstChildElement("origin")) {
        T.p = vector(origin->Attribute("xyz"), where + " <origin xyz>");
        const Vec3 rpy = vector(origin->Attribute("rpy"), where + " <origin rpy>");
        T.R = (Eigen::AngleAxisd(rpy[2], Vec3::UnitZ()) * Eigen::AngleAxisd(rpy[1], Vec3::UnitY()) *
               Eigen::AngleAxisd(rpy[0], Vec3::UnitX()))
                  .toRotationMatrix();
      }
      double radius = 0.0, length = 0.0;
      if (capsule->QueryDoubleAttribute("radius", &radius) != TIXML_SUCCESS ||
          capsule->QueryDoubleAttribute("length", &length) != TIXML_SUCCESS)
        throw error(where, "<capsule> needs numeric radius and length");
      positive(radius, where, "capsule radius");
      if (!(length >= 0.0) || !std::isfinite(length)) throw error(where, "capsule length must be >= 0, got " + number(length));
      capsules[name].push_back({T, radius, length});
    }
  }

  Vec3 vector(const char* text, const std::string& where) const {
    if (!text) return Vec3::Zero();
    std::istringstream in(text);
    Vec3 v;
    if (!(in >> v[0] >> v[1] >> v[2])) throw error(where, std::string("expected three numbers, got '") + text + "'");
    return v;
  }

  struct Capsule {
    Transform T_LinkCapsule;
    double radius, length;
  };
  std::map<std::string, std::vector<Capsule>> capsules;
  std::map<std::string, int> joint_order;
  std::vector<std::string> meshes;
};

}  // namespace

UrdfChain readUrdfChain(const std::string& urdf_file, const std::string& base_link, const std::string& tip_link) {
  UrdfFile urdf(urdf_file);
  const urdf::LinkConstSharedPtr base = urdf.link(base_link, "base_link");
  const urdf::LinkConstSharedPtr tip = urdf.link(tip_link, "tip_link");
  // The path tip -> base, through the parent pointers.
  std::vector<urdf::JointConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr at = tip; at != base; at = at->getParent()) {
    if (!at->parent_joint)
      throw urdf.error("", "tip_link '" + tip_link + "' is not below base_link '" + base_link + "'");
    path.push_back(at->parent_joint);
  }
  std::reverse(path.begin(), path.end());
  std::set<std::string> on_path;
  for (const auto& joint : path) on_path.insert(joint->name);

  UrdfChain chain;
  // Fixed joints between the mount and the first moving joint.
  Transform T_MountParent;
  double mount_mass = base->inertial ? base->inertial->mass : 0.0;
  std::size_t k = 0;
  for (; k < path.size() && path[k]->type == urdf::Joint::FIXED; ++k) {
    T_MountParent = T_MountParent * fromPose(path[k]->parent_to_joint_origin_transform);
    const urdf::LinkConstSharedPtr child = urdf.model->getLink(path[k]->child_link_name);
    if (child->inertial) mount_mass += child->inertial->mass;
  }
  if (k == path.size())
    throw urdf.error("", "no revolute or continuous joint between base_link '" + base_link + "' and tip_link '" +
                             tip_link + "'");
  if (mount_mass > 0.0) {
    std::ostringstream s;
    s << urdf_file << ": base_link '" << base_link << "' (and the links fixed to it before the first joint) carry "
      << mount_mass << " kg, not part of the arm: include it in the base";
    urdf.warnings.push_back(s.str());
  }
  urdf::JointConstSharedPtr joint = path[k];
  Transform T_PreviousParent = T_MountParent;
  while (true) {
    Body body = urdf.movingBody(*joint, T_PreviousParent);
    const MergedLinks merged = urdf.merge(*urdf.model->getLink(joint->child_link_name), Transform());
    urdf.finishBody(body, merged);
    body.parent = static_cast<int>(chain.links.size()) - 1;
    chain.links.push_back(body);
    urdf::JointConstSharedPtr next;
    for (const auto& [moving, T_BodyParent] : merged.moving) {
      if (!on_path.count(moving->name))
        throw urdf.error("joint '" + moving->name + "'",
                         "moves and branches off the chain '" + base_link + "' -> '" + tip_link +
                             "' (at link '" + moving->parent_link_name +
                             "'): an arm must be a serial chain; make it fixed or remove it");
      next = moving;
      T_PreviousParent = T_BodyParent;
    }
    if (!next) {
      const Transform& T_LastTip = merged.T_BodyLink.at(tip_link);
      chain.p_LastTip = T_LastTip.p;
      chain.R_LastTip = T_LastTip.R;
      break;
    }
    joint = next;
  }
  urdf.warnAboutMeshes();
  chain.warnings = urdf.warnings;
  return chain;
}

UrdfRobot importUrdfRobot(const std::string& urdf_file) {
  UrdfFile urdf(urdf_file);
  urdf::LinkConstSharedPtr root = urdf.model->getRoot();
  // A massless "world" root with one floating joint to the robot is how some
  // files mark a free-flyer: the base is that joint's child, free anyway.
  if (root->child_joints.size() == 1 && root->child_joints[0]->type == urdf::Joint::FLOATING &&
      (!root->inertial || root->inertial->mass == 0.0)) {
    urdf.warnings.push_back(urdf_file + ": link '" + root->name + "' and floating joint '" +
                            root->child_joints[0]->name + "' dropped: the base '" +
                            root->child_joints[0]->child_link_name + "' is free-flying anyway");
    root = urdf.model->getLink(root->child_joints[0]->child_link_name);
  }
  UrdfRobot result;
  Model& model = result.model;
  model.name = urdf.model->getName();
  model.source = urdf_file;

  // The base: the root and the links fixed to it, in a frame at their
  // centre of mass with the root's axes.
  const MergedLinks base_links = urdf.merge(*root, Transform());
  Body base;
  base.name = root->name;
  {
    Body tmp;
    tmp.name = root->name;
    urdf.finishBody(tmp, base_links);
    base.mass = tmp.mass;
    base.I_Cm_L = tmp.I_Cm_L;
    base.collision = tmp.collision;
    const Vec3 c = tmp.p_LCm;
    for (CollisionShape& shape : base.collision) {
      shape.center -= c;
      shape.from -= c;
      shape.to -= c;
    }
    model.bodies.push_back(base);
    Transform T_BaseRoot;
    T_BaseRoot.p = -c;

    std::set<std::string> arm_names;
    for (std::size_t a = 0; a < base_links.moving.size(); ++a) {
      Arm arm;
      arm.first_joint = static_cast<int>(model.bodies.size()) - 1;
      std::vector<Body> bodies;
      urdf::JointConstSharedPtr joint = base_links.moving[a].first;
      Transform T_PreviousParent = T_BaseRoot * base_links.moving[a].second;
      while (true) {
        Body body = urdf.movingBody(*joint, T_PreviousParent);
        const MergedLinks merged = urdf.merge(*urdf.model->getLink(joint->child_link_name), Transform());
        urdf.finishBody(body, merged);
        bodies.push_back(body);
        if (merged.moving.size() > 1)
          throw urdf.error("link '" + body.name + "'",
                           "two moving joints ('" + merged.moving[0].first->name + "', '" + merged.moving[1].first->name +
                               "') leave it: an arm must be a serial chain");
        if (merged.moving.empty()) {
          if (merged.leaves.size() == 1) {
            arm.p_LTool = merged.T_BodyLink.at(merged.leaves[0]).p;
          } else if (merged.leaves.size() > 1) {
            urdf.warnings.push_back(urdf_file + ": link '" + body.name + "' has " +
                                    std::to_string(merged.leaves.size()) +
                                    " fixed leaf links: the tool point is its origin");
          }
          std::vector<std::string> names;
          for (const Body& b : bodies) names.push_back(b.name);
          if (merged.leaves.size() == 1) names.push_back(merged.leaves[0]);
          // Common prefix ending in '_' or '/'.
          std::string prefix = names[0];
          for (const std::string& name : names) {
            std::size_t n = 0;
            while (n < prefix.size() && n < name.size() && prefix[n] == name[n]) ++n;
            prefix.resize(n);
          }
          const std::size_t cut = prefix.find_last_of("_/");
          prefix = cut == std::string::npos ? "" : prefix.substr(0, cut + 1);
          std::string arm_name = prefix.size() > 1 ? prefix.substr(0, prefix.size() - 1) : "";
          bool strip = !arm_name.empty() && !arm_names.count(arm_name);
          for (const Body& b : bodies) strip = strip && b.name.size() > prefix.size();
          if (!strip) {
            arm_name = "arm" + std::to_string(a + 1);
            for (int suffix = 2; arm_names.count(arm_name); ++suffix) arm_name = "arm" + std::to_string(a + 1) + "_" + std::to_string(suffix);
            prefix.clear();
          }
          arm_names.insert(arm_name);
          arm.name = arm_name;
          for (Body& b : bodies) b.name = arm_name + "/" + b.name.substr(prefix.size());
          break;
        }
        joint = merged.moving[0].first;
        T_PreviousParent = merged.moving[0].second;
      }
      const int arm_index = static_cast<int>(model.arms.size());
      for (std::size_t j = 0; j < bodies.size(); ++j) {
        Body& body = bodies[j];
        body.arm = arm_index;
        body.parent = j == 0 ? 0 : static_cast<int>(model.bodies.size()) - 1;
        arm.bodies.push_back(static_cast<int>(model.bodies.size()));
        model.bodies.push_back(body);
      }
      model.arms.push_back(arm);
    }
  }
  if (model.arms.empty())
    throw urdf.error("link '" + root->name + "'", "no revolute or continuous joint below the root: no arm to import");
  urdf.warnAboutMeshes();
  model.finalize();
  result.warnings = urdf.warnings;
  return result;
}

}  // namespace srw
