// The MJCF and URDF exports, read back with a small XML reader: the element
// tree is balanced, every body, joint and tool point appears once with the
// right parent, and every number reads back to the model's value (masses,
// inertias, offsets, axes and limits to 1e-15 relative; orientations through
// their rotation matrices). MuJoCo's own numeric cross-check lives elsewhere.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/model_export.hpp"
#include "core/robot_file.hpp"
#include <algorithm>
#include "tests/support/temporary_directory.hpp"

namespace srw {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------
// A minimal XML reader: elements, attributes, nesting. Fails the test on
// unbalanced tags, malformed attributes or characters XML forbids unescaped.

struct Element {
  std::string tag;
  std::map<std::string, std::string> attributes;
  int parent = -1;
  std::vector<int> children;

  bool has(const std::string& key) const { return attributes.count(key) > 0; }
  std::string get(const std::string& key) const {
    const auto it = attributes.find(key);
    EXPECT_NE(it, attributes.end()) << "<" << tag << "> has no attribute " << key;
    return it == attributes.end() ? "" : it->second;
  }
  std::vector<double> numbers(const std::string& key) const {
    std::istringstream in(get(key));
    std::vector<double> values;
    double value;
    while (in >> value) values.push_back(value);
    EXPECT_TRUE(in.eof()) << "<" << tag << " " << key << "=\"" << get(key) << "\">: not a list of numbers";
    return values;
  }
  double number(const std::string& key) const {
    const std::vector<double> values = numbers(key);
    EXPECT_EQ(values.size(), 1u) << "<" << tag << " " << key << ">";
    return values.empty() ? NAN : values[0];
  }
  Vec3 vec3(const std::string& key) const {
    const std::vector<double> values = numbers(key);
    EXPECT_EQ(values.size(), 3u) << "<" << tag << " " << key << ">";
    return values.size() == 3 ? Vec3(values[0], values[1], values[2]) : Vec3::Constant(NAN);
  }
};

struct XmlDocument {
  std::vector<Element> elements;  // elements[0]: the root
  const Element& operator[](int k) const { return elements[k]; }
  std::vector<int> all(const std::string& tag) const {
    std::vector<int> found;
    for (std::size_t k = 0; k < elements.size(); ++k)
      if (elements[k].tag == tag) found.push_back(static_cast<int>(k));
    return found;
  }
  std::vector<int> children(int k, const std::string& tag) const {
    std::vector<int> found;
    for (int c : elements[k].children)
      if (elements[c].tag == tag) found.push_back(c);
    return found;
  }
  int onlyChild(int k, const std::string& tag) const {
    const std::vector<int> found = children(k, tag);
    EXPECT_EQ(found.size(), 1u) << "<" << elements[k].tag << "> should have one <" << tag << ">";
    return found.empty() ? -1 : found[0];
  }
};

XmlDocument parseXml(const std::string& text) {
  XmlDocument document;
  std::vector<int> open;
  // Attribute values: no '<', and '&' only in an entity reference.
  const std::regex attribute(R"re(\s*([A-Za-z_][-A-Za-z0-9_.:]*)="((?:[^"<&]|&(?:amp|lt|gt|quot|apos|#[0-9]+);)*)")re");
  std::size_t at = 0;
  bool root_closed = false;
  while (at < text.size()) {
    const std::size_t lt = text.find('<', at);
    const std::string between = text.substr(at, lt == std::string::npos ? std::string::npos : lt - at);
    EXPECT_EQ(between.find_first_of("&>"), std::string::npos) << "stray character in text: " << between;
    if (lt == std::string::npos) break;
    if (text.compare(lt, 4, "<!--") == 0) {
      const std::size_t end = text.find("-->", lt + 4);
      EXPECT_NE(end, std::string::npos) << "unterminated comment";
      if (end == std::string::npos) break;
      EXPECT_EQ(text.substr(lt + 4, end - lt - 4).find("--"), std::string::npos) << "'--' inside a comment";
      at = end + 3;
      continue;
    }
    if (text.compare(lt, 2, "<?") == 0) {
      EXPECT_TRUE(document.elements.empty()) << "declaration after the root";
      at = text.find("?>", lt) + 2;
      continue;
    }
    const std::size_t gt = text.find('>', lt);
    EXPECT_NE(gt, std::string::npos) << "unterminated tag";
    if (gt == std::string::npos) break;
    std::string inside = text.substr(lt + 1, gt - lt - 1);
    at = gt + 1;
    if (!inside.empty() && inside[0] == '/') {
      const std::string tag = inside.substr(1);
      EXPECT_FALSE(open.empty()) << "</" << tag << "> closes nothing";
      if (open.empty()) break;
      EXPECT_EQ(document.elements[open.back()].tag, tag) << "mismatched closing tag";
      open.pop_back();
      root_closed = open.empty();
      continue;
    }
    EXPECT_FALSE(root_closed) << "a second root element <" << inside << ">";
    const bool empty_element = !inside.empty() && inside.back() == '/';
    if (empty_element) inside.pop_back();
    Element element;
    const std::size_t name_end = inside.find_first_of(" \t\n");
    element.tag = inside.substr(0, name_end);
    std::string rest = name_end == std::string::npos ? "" : inside.substr(name_end);
    std::smatch match;
    while (std::regex_search(rest, match, attribute) && match.position(0) == 0) {
      EXPECT_TRUE(element.attributes.emplace(match[1], match[2]).second)
          << "attribute " << match[1] << " repeated in <" << element.tag << ">";
      rest = match.suffix();
    }
    EXPECT_EQ(rest.find_first_not_of(" \t\n"), std::string::npos)
        << "malformed attributes in <" << element.tag << ">: '" << rest << "'";
    element.parent = open.empty() ? -1 : open.back();
    const int index = static_cast<int>(document.elements.size());
    if (element.parent >= 0) document.elements[element.parent].children.push_back(index);
    document.elements.push_back(element);
    if (!empty_element) open.push_back(index);
    root_closed = open.empty();
  }
  EXPECT_TRUE(open.empty()) << "unclosed <" << (open.empty() ? "" : document.elements[open.back()].tag) << ">";
  EXPECT_FALSE(document.elements.empty()) << "no root element";
  return document;
}

// ---------------------------------------------------------------------------

std::string xmlName(const std::string& name) {
  std::string out = name;
  for (char& c : out)
    if (c == '/') c = '_';
  return out;
}

// |a - b| <= 1e-15 |b| (exact for zeros), elementwise.
void expectRoundTrip(double read, double expected, const std::string& what) {
  EXPECT_LE(std::abs(read - expected), 1e-15 * std::abs(expected)) << what << ": read " << read << ", model "
                                                                    << expected;
}
void expectRoundTrip(const Vec3& read, const Vec3& expected, const std::string& what) {
  for (int i = 0; i < 3; ++i) expectRoundTrip(read[i], expected[i], what + "[" + std::to_string(i) + "]");
}

// URDF's rpy (fixed axes x, y, z): R = Rz(y) Ry(p) Rx(r).
Mat3 rotationFromUrdfRpy(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy[2], Vec3::UnitZ()) * Eigen::AngleAxisd(rpy[1], Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy[0], Vec3::UnitX()))
      .toRotationMatrix();
}

// A robot that exercises what he2013 does not: full inertia matrices, rotated
// and quaternion mounts, oblique axes, position and rate limits, arms of
// different lengths, every collision shape.
const char* const kVariedRobot = R"(format: srw-robot/1
name: varied
base:
  mass: 500.0
  com: [0, 0, 0]
  inertia: {about: com, matrix: [[100, 3, -2], [3, 120, 1.5], [-2, 1.5, 140]]}
  collision:
    - {shape: cylinder, radius: 0.6, length: 1.2, center: [0.1, 0, 0], axis: [1, 0, 0]}
    - {shape: box, size: [0.4, 0.3, 0.2], center: [0, 0.5, 0], rpy_deg: [10, 20, 30]}
arms:
  - name: left
    mount: {position: [0.6, 0.2, 0.1], rpy_deg: [30, -45, 60]}
    tool_point: [0.05, 0.01, -0.2]
    joint_limits: {torque: 40.0, rate_deg: 90}
    links:
      - name: shoulder
        joint: {offset: [0.01, 0.02, 0.03], axis: [0.3, -0.4, 1.2], limits: {position_deg: [-170, 170]}}
        mass: 3.25
        com: [0.011, -0.023, 0.12]
        inertia: {about: com, matrix: [[0.031, 0.002, -0.001], [0.002, 0.029, 0.0015], [-0.001, 0.0015, 0.012]]}
        collision: [{shape: capsule, radius: 0.05, from: [0, 0, 0], to: [0, 0, 0.3]}]
      - name: elbow
        joint: {offset: [0, 0, 0.3], axis: [0, 1, 0], limits: {position: [-2.5, 0.25]}}
        mass: 1.7
        static_moment: [0.34, 0.0017, -0.0034]
        inertia: {about: origin, diagonal: [0.002, 0.09, 0.09]}
        collision: [{shape: sphere, radius: 0.07, center: [0.2, 0, 0]}]
  - name: right
    mount: {position: [-0.6, -0.2, 0.1], quaternion: [0.9, 0.1, -0.3, 0.2]}
    tool_point: [0.2, 0, 0]
    links:
      - name: l1
        joint: {offset: [0, 0, 0], axis: [1, 0, 0]}
        mass: 0.9
        com: [0.1, 0, 0]
        inertia: {about: com, diagonal: [0.001, 0.003, 0.003]}
)";

using testing::TemporaryDirectory;

std::vector<Model> testRobots() {
  TemporaryDirectory directory;
  return {loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml"),
          loadRobotFile(directory.write("varied.yaml", kVariedRobot))};
}

int collisionElementsOf(const Body& body) {
  int count = 0;
  for (const CollisionShape& shape : body.collision)
    count += shape.type == CollisionShape::Type::Capsule ? ((shape.to - shape.from).norm() > 0 ? 3 : 2) : 1;
  return count;
}

// ---------------------------------------------------------------------------
// URDF

void checkUrdf(const Model& model) {
  SCOPED_TRACE(model.name);
  const XmlDocument urdf = parseXml(exportUrdf(model));
  ASSERT_FALSE(urdf.elements.empty());
  ASSERT_EQ(urdf[0].tag, "robot");
  EXPECT_EQ(urdf[0].get("name"), model.name);

  // One <link> per body plus one per tool point; one <joint> per joint plus
  // a fixed one per tool point; all directly under <robot>.
  const std::vector<int> links = urdf.children(0, "link"), joints = urdf.children(0, "joint");
  EXPECT_EQ(links.size(), model.bodies.size() + model.arms.size());
  EXPECT_EQ(joints.size(), static_cast<std::size_t>(model.nj) + model.arms.size());
  EXPECT_EQ(urdf.all("link").size(), links.size());
  EXPECT_EQ(urdf.all("joint").size(), joints.size());
  std::map<std::string, int> link_by_name, joint_by_name;
  for (int k : links) EXPECT_TRUE(link_by_name.emplace(urdf[k].get("name"), k).second) << urdf[k].get("name");
  for (int k : joints) EXPECT_TRUE(joint_by_name.emplace(urdf[k].get("name"), k).second) << urdf[k].get("name");

  // A tree rooted at the base: every other link is the child of one joint,
  // and every joint's parent is a link.
  std::map<std::string, int> child_count;
  for (int k : joints) {
    ++child_count[urdf[urdf.onlyChild(k, "child")].get("link")];
    EXPECT_TRUE(link_by_name.count(urdf[urdf.onlyChild(k, "parent")].get("link")));
  }
  for (const auto& [name, k] : link_by_name)
    EXPECT_EQ(child_count[name], name == xmlName(model.bodies[0].name) ? 0 : 1) << name;

  int revolute = 0, continuous = 0, fixed = 0;
  for (int k : joints) {
    const std::string type = urdf[k].get("type");
    revolute += type == "revolute";
    continuous += type == "continuous";
    fixed += type == "fixed";
  }
  EXPECT_EQ(revolute + continuous, model.nj);
  EXPECT_EQ(fixed, static_cast<int>(model.arms.size()));

  for (const Body& body : model.bodies) {
    SCOPED_TRACE(body.name);
    const std::string name = xmlName(body.name);
    ASSERT_TRUE(link_by_name.count(name));
    const int link = link_by_name[name];
    const int inertial = urdf.onlyChild(link, "inertial");
    ASSERT_GE(inertial, 0);
    expectRoundTrip(urdf[urdf.onlyChild(inertial, "mass")].number("value"), body.mass, "mass");
    const int origin = urdf.onlyChild(inertial, "origin");
    expectRoundTrip(urdf[origin].vec3("xyz"), body.p_LCm, "centre of mass");
    EXPECT_EQ(urdf[origin].vec3("rpy"), Vec3::Zero()) << "inertia axes are the link's";
    const Element& inertia = urdf[urdf.onlyChild(inertial, "inertia")];
    const Mat3& I = body.I_Cm_L;
    const double scale = I.cwiseAbs().maxCoeff();
    const std::pair<const char*, double> entries[] = {{"ixx", I(0, 0)}, {"iyy", I(1, 1)}, {"izz", I(2, 2)},
                                                      {"ixy", I(0, 1)}, {"ixz", I(0, 2)}, {"iyz", I(1, 2)}};
    for (const auto& [key, value] : entries)
      EXPECT_LE(std::abs(inertia.number(key) - value), 1e-15 * scale) << key;
    EXPECT_EQ(static_cast<int>(urdf.children(link, "collision").size()), collisionElementsOf(body));

    if (body.parent < 0) continue;
    // Joint k of an arm is "<arm>_joint<k>", never a link's name.
    const Arm& arm = model.arms[body.arm];
    const int k = static_cast<int>(std::find(arm.bodies.begin(), arm.bodies.end(), &body - model.bodies.data()) -
                                   arm.bodies.begin());
    const std::string joint_name = xmlName(arm.name) + "_joint" + std::to_string(k + 1);
    ASSERT_TRUE(joint_by_name.count(joint_name)) << joint_name;
    EXPECT_FALSE(link_by_name.count(joint_name)) << "a joint named like a link";
    const int joint = joint_by_name[joint_name];
    const bool bounded = body.limits.position_min && body.limits.position_max;
    EXPECT_EQ(urdf[joint].get("type"), bounded ? "revolute" : "continuous");
    EXPECT_EQ(urdf[urdf.onlyChild(joint, "parent")].get("link"), xmlName(model.bodies[body.parent].name));
    EXPECT_EQ(urdf[urdf.onlyChild(joint, "child")].get("link"), name);
    const Element& joint_origin = urdf[urdf.onlyChild(joint, "origin")];
    expectRoundTrip(joint_origin.vec3("xyz"), body.p_PJ, "joint offset");
    EXPECT_LT((rotationFromUrdfRpy(joint_origin.vec3("rpy")) - body.R_PJ).cwiseAbs().maxCoeff(), 1e-14);
    expectRoundTrip(urdf[urdf.onlyChild(joint, "axis")].vec3("xyz"), body.axis_L, "axis");
    const std::vector<int> limit = urdf.children(joint, "limit");
    // urdfdom refuses a <limit> without both effort and velocity.
    for (int l : limit) {
      EXPECT_TRUE(urdf[l].has("effort") && urdf[l].has("velocity"));
      if (!body.limits.torque) EXPECT_EQ(urdf[l].number("effort"), kUrdfUnknownLimit);
      if (!body.limits.rate) EXPECT_EQ(urdf[l].number("velocity"), kUrdfUnknownLimit);
    }
    EXPECT_EQ(limit.size(), bounded || body.limits.torque || body.limits.rate ? 1u : 0u);
    EXPECT_EQ(urdf.children(link, "visual").size(), urdf.children(link, "collision").size());
    if (bounded) {
      ASSERT_EQ(limit.size(), 1u);
      expectRoundTrip(urdf[limit[0]].number("lower"), *body.limits.position_min, "lower");
      expectRoundTrip(urdf[limit[0]].number("upper"), *body.limits.position_max, "upper");
    }
    if (body.limits.torque) {
      ASSERT_EQ(limit.size(), 1u);
      expectRoundTrip(urdf[limit[0]].number("effort"), *body.limits.torque, "effort");
    }
    if (body.limits.rate) {
      ASSERT_EQ(limit.size(), 1u);
      expectRoundTrip(urdf[limit[0]].number("velocity"), *body.limits.rate, "velocity");
    }
  }

  // The tool frame is the child of the one fixed joint on the arm's last
  // link (its name is <arm>_tool unless a link already took that name).
  for (const Arm& arm : model.arms) {
    SCOPED_TRACE(arm.name);
    const std::string last_link = xmlName(model.bodies[arm.bodies.back()].name);
    std::vector<int> tool_joints;
    for (int k : joints)
      if (urdf[k].get("type") == "fixed" && urdf[urdf.onlyChild(k, "parent")].get("link") == last_link)
        tool_joints.push_back(k);
    ASSERT_EQ(tool_joints.size(), 1u);
    const int joint = tool_joints[0];
    const std::string name = urdf[urdf.onlyChild(joint, "child")].get("link");
    EXPECT_EQ(name.rfind(xmlName(arm.name) + "_tool", 0), 0u) << name;
    EXPECT_EQ(urdf[joint].get("name"), name + "_joint");
    ASSERT_TRUE(link_by_name.count(name));
    // A zero-mass inertial (without one, DART gives the link 1 kg).
    const int inertial = urdf.onlyChild(link_by_name[name], "inertial");
    ASSERT_GE(inertial, 0);
    EXPECT_EQ(urdf[urdf.onlyChild(inertial, "mass")].number("value"), 0.0);
    expectRoundTrip(urdf[urdf.onlyChild(joint, "origin")].vec3("xyz"), arm.p_LTool, "tool point");
  }
}

TEST(ModelExport, UrdfHasEveryBodyJointAndToolWithExactNumbers) {
  for (const Model& model : testRobots()) checkUrdf(model);
}

// A capsule becomes a cylinder between two spheres, in the link's frame.
TEST(ModelExport, UrdfCapsuleIsACylinderBetweenTwoSpheres) {
  const Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  const XmlDocument urdf = parseXml(exportUrdf(model));
  const Body& body = model.bodies[model.arms[0].bodies[1]];  // link 2: [0 0 0] -> [1 0 0.12]
  const CollisionShape& capsule = body.collision.at(0);
  for (int link : urdf.children(0, "link")) {
    if (urdf[link].get("name") != xmlName(body.name)) continue;
    const std::vector<int> collisions = urdf.children(link, "collision");
    ASSERT_EQ(collisions.size(), 3u);
    int cylinders = 0, spheres = 0;
    for (int c : collisions) {
      const int geometry = urdf.onlyChild(c, "geometry");
      const Element& origin = urdf[urdf.onlyChild(c, "origin")];
      if (!urdf.children(geometry, "cylinder").empty()) {
        ++cylinders;
        const Element& cylinder = urdf[urdf.onlyChild(geometry, "cylinder")];
        expectRoundTrip(cylinder.number("radius"), capsule.radius, "radius");
        EXPECT_NEAR(cylinder.number("length"), (capsule.to - capsule.from).norm(), 1e-15);
        EXPECT_LT((origin.vec3("xyz") - 0.5 * (capsule.from + capsule.to)).norm(), 1e-15);
        // The cylinder's z axis runs along the segment.
        const Vec3 z = rotationFromUrdfRpy(origin.vec3("rpy")).col(2);
        EXPECT_LT((z - (capsule.to - capsule.from).normalized()).norm(), 1e-14);
      } else {
        ++spheres;
        const Element& sphere = urdf[urdf.onlyChild(geometry, "sphere")];
        expectRoundTrip(sphere.number("radius"), capsule.radius, "radius");
        const Vec3 at = origin.vec3("xyz");
        EXPECT_TRUE(at == capsule.from || at == capsule.to) << at.transpose();
      }
    }
    EXPECT_EQ(cylinders, 1);
    EXPECT_EQ(spheres, 2);
    return;
  }
  ADD_FAILURE() << "no link " << xmlName(body.name);
}

// ---------------------------------------------------------------------------
// MJCF

void checkMjcf(const Model& model) {
  SCOPED_TRACE(model.name);
  const XmlDocument mjcf = parseXml(exportMjcf(model));
  ASSERT_FALSE(mjcf.elements.empty());
  ASSERT_EQ(mjcf[0].tag, "mujoco");
  EXPECT_EQ(mjcf[0].get("model"), model.name);
  const Element& option = mjcf[mjcf.onlyChild(0, "option")];
  EXPECT_EQ(option.vec3("gravity"), Vec3::Zero());
  EXPECT_EQ(mjcf[mjcf.onlyChild(mjcf.onlyChild(0, "option"), "flag")].get("contact"), "disable");

  const int world = mjcf.onlyChild(0, "worldbody");
  ASSERT_GE(world, 0);
  ASSERT_EQ(mjcf.children(world, "body").size(), 1u) << "the base is the only body under the world";

  const std::vector<int> bodies = mjcf.all("body");
  EXPECT_EQ(bodies.size(), model.bodies.size());
  EXPECT_EQ(mjcf.all("freejoint").size(), 1u);
  std::vector<int> hinges;
  for (int k : mjcf.all("joint"))
    if (mjcf[k].get("type") == "hinge") hinges.push_back(k);
  EXPECT_EQ(hinges.size(), static_cast<std::size_t>(model.nj)) << "one hinge per joint";
  EXPECT_EQ(mjcf.all("joint").size(), hinges.size());
  EXPECT_EQ(mjcf.all("site").size(), model.arms.size());

  std::map<std::string, int> body_by_name;
  for (int k : bodies) EXPECT_TRUE(body_by_name.emplace(mjcf[k].get("name"), k).second) << mjcf[k].get("name");

  for (const Body& body : model.bodies) {
    SCOPED_TRACE(body.name);
    const std::string name = xmlName(body.name);
    ASSERT_TRUE(body_by_name.count(name));
    const int k = body_by_name[name];
    // Nesting follows the model's tree.
    const int parent = mjcf[k].parent;
    if (body.parent < 0) {
      EXPECT_EQ(parent, world);
      EXPECT_EQ(mjcf.children(k, "freejoint").size(), 1u);
      EXPECT_TRUE(mjcf.children(k, "joint").empty());
    } else {
      ASSERT_EQ(mjcf[parent].tag, "body");
      EXPECT_EQ(mjcf[parent].get("name"), xmlName(model.bodies[body.parent].name));
      const int hinge = mjcf.onlyChild(k, "joint");
      ASSERT_GE(hinge, 0);
      EXPECT_EQ(mjcf[hinge].get("type"), "hinge");
      expectRoundTrip(mjcf[hinge].vec3("axis"), body.axis_L, "axis");
    }
    expectRoundTrip(mjcf[k].vec3("pos"), body.p_PJ, "body position");
    const std::vector<double> quat = mjcf[k].numbers("quat");
    ASSERT_EQ(quat.size(), 4u);
    const Mat3 R = Eigen::Quaterniond(quat[0], quat[1], quat[2], quat[3]).normalized().toRotationMatrix();
    EXPECT_LT((R - body.R_PJ).cwiseAbs().maxCoeff(), 1e-15);

    const Element& inertial = mjcf[mjcf.onlyChild(k, "inertial")];
    expectRoundTrip(inertial.number("mass"), body.mass, "mass");
    expectRoundTrip(inertial.vec3("pos"), body.p_LCm, "centre of mass");
    // Principal frame and moments: R diag(moments) R^T gives the inertia back.
    const std::vector<double> principal_quat = inertial.numbers("quat");
    const std::vector<double> moments = inertial.numbers("diaginertia");
    ASSERT_EQ(principal_quat.size(), 4u);
    ASSERT_EQ(moments.size(), 3u);
    const Mat3 R_LP = Eigen::Quaterniond(principal_quat[0], principal_quat[1], principal_quat[2], principal_quat[3])
                          .normalized()
                          .toRotationMatrix();
    const Mat3 I = R_LP * Vec3(moments[0], moments[1], moments[2]).asDiagonal() * R_LP.transpose();
    EXPECT_LE((I - body.I_Cm_L).cwiseAbs().maxCoeff(), 1e-14 * body.I_Cm_L.cwiseAbs().maxCoeff());
    EXPECT_EQ(mjcf.children(k, "geom").size(), body.collision.size());
  }

  for (const Arm& arm : model.arms) {
    SCOPED_TRACE(arm.name);
    const int last = body_by_name[xmlName(model.bodies[arm.bodies.back()].name)];
    bool found = false;
    for (int site : mjcf.children(last, "site")) {
      if (mjcf[site].get("name") != xmlName(arm.name) + "_tool") continue;
      found = true;
      expectRoundTrip(mjcf[site].vec3("pos"), arm.p_LTool, "tool point");
    }
    EXPECT_TRUE(found) << "no tool site in the arm's last body";
  }

  // One motor per hinge, naming it.
  std::set<std::string> hinge_names;
  for (int k : hinges) hinge_names.insert(mjcf[k].get("name"));
  EXPECT_EQ(hinge_names.size(), hinges.size()) << "joint names repeat";
  const std::vector<int> motors = mjcf.all("motor");
  EXPECT_EQ(motors.size(), hinges.size());
  std::set<std::string> driven;
  for (int k : motors) driven.insert(mjcf[k].get("joint"));
  EXPECT_EQ(driven, hinge_names);
}

TEST(ModelExport, MjcfHasOneHingePerJointAndExactNumbers) {
  for (const Model& model : testRobots()) checkMjcf(model);
}

// The exports are pure functions of the model.
TEST(ModelExport, ExportsAreDeterministic) {
  for (const Model& model : testRobots()) {
    EXPECT_EQ(exportUrdf(model), exportUrdf(model));
    EXPECT_EQ(exportMjcf(model), exportMjcf(model));
  }
}

// ---------------------------------------------------------------------------
// Known export bugs (see the report of issue 2's loader tests). Enable when fixed.

// A last link named "tool" becomes "<arm>_tool", the name of the tool link.
TEST(ModelExport, LinkNamedToolKeepsNamesUnique) {
  std::string text = kVariedRobot;
  text.replace(text.find("name: l1"), 8, "name: tool");
  TemporaryDirectory directory;
  const Model model = loadRobotFile(directory.write("tool.yaml", text));
  checkUrdf(model);
}

// Names are written into attributes unescaped.
TEST(ModelExport, NamesAreXmlEscaped) {
  std::string text = kVariedRobot;
  text.replace(text.find("name: varied"), 12, "name: \"R&D <1>\"");
  TemporaryDirectory directory;
  const Model model = loadRobotFile(directory.write("escaped.yaml", text));
  parseXml(exportUrdf(model));
  parseXml(exportMjcf(model));
}

}  // namespace
}  // namespace srw
