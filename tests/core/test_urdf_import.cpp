// URDF/SRDF export checked by urdfdom, the parser of ROS, MoveIt and DART
// (and by Debian's check_urdf when installed), and the URDF importer:
// export -> import round trips of every shipped and test robot give the same
// dynamics, the hand-written third-party arm imports with what it should
// keep and drop, and bad URDFs are refused with the file, the link or joint
// and the problem. MuJoCo's reading of the same URDF is compared in
// test_mujoco_urdf_import.cpp.
#include <gtest/gtest.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "core/dynamics.hpp"
#include "core/input_error.hpp"
#include "core/kinematics.hpp"
#include "core/model_export.hpp"
#include "core/robot_file.hpp"
#include "core/robot_file_export.hpp"
#include "core/urdf_import.hpp"
#include "tests/support/random_state.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"

namespace srw {
namespace {

using testing::TemporaryDirectory;

// One arm whose eight joints take every combination of position, rate and
// torque limits given or absent (bit 0: position, 1: rate, 2: torque), with
// rotated joint frames and oblique axes.
std::string limitCombinationsRobot() {
  std::string text = R"(format: srw-robot/1
name: limit_combinations
base:
  mass: 300.0
  com: [0, 0, 0]
  inertia: {about: com, matrix: [[40, 1, 0.5], [1, 50, -0.7], [0.5, -0.7, 60]]}
  collision: [{shape: box, size: [0.8, 0.6, 0.6], center: [0, 0, 0], rpy_deg: [5, 10, 15]}]
arms:
  - name: arm
    mount: {position: [0.4, 0.1, 0.3], rpy_deg: [10, 20, -30]}
    tool_point: [0.03, -0.01, 0.12]
    allowed_collisions: [[l1, l3], [l2, l8]]
    links:
)";
  for (int k = 0; k < 8; ++k) {
    std::string limits;
    if (k & 1) limits += "position: [" + std::to_string(-1.0 - 0.1 * k) + ", " + std::to_string(0.5 + 0.2 * k) + "]";
    if (k & 2) limits += std::string(limits.empty() ? "" : ", ") + "rate: " + std::to_string(1.0 + k);
    if (k & 4) limits += std::string(limits.empty() ? "" : ", ") + "torque: " + std::to_string(10.0 + k);
    const std::string n = std::to_string(k + 1);
    text += "      - name: l" + n + "\n        joint: {offset: [0.02, 0.01, " + std::to_string(0.1 + 0.01 * k) +
            "], rpy_deg: [" + std::to_string(7 * k) + ", " + std::to_string(-5 * k) + ", 30], axis: [0.1, " +
            std::to_string(0.2 * k) + ", 1]" + (limits.empty() ? "" : ", limits: {" + limits + "}") + "}\n" +
            "        mass: " + std::to_string(1.0 + 0.3 * k) + "\n        com: [0.01, -0.02, 0.05]\n" +
            "        inertia: {about: com, matrix: [[0.02, 0.001, -0.002], [0.001, 0.03, 0.0015], [-0.002, 0.0015, 0.025]]}\n" +
            "        collision: [{shape: capsule, radius: 0.03, from: [0, 0, 0], to: [0, 0.01, 0.1]}, "
            "{shape: cylinder, radius: 0.02, length: 0.05, center: [0.01, 0, 0.05], axis: [1, 1, 0]}, "
            "{shape: sphere, radius: 0.025, center: [0, 0, 0.1]}]\n";
  }
  return text;
}

struct RobotFiles {
  TemporaryDirectory directory;
  std::vector<std::string> paths;
  RobotFiles() {
    paths = {SRW_DATA_DIR "/robots/he2013.yaml", SRW_TEST_DATA_DIR "/robots/one_arm.yaml",
             SRW_TEST_DATA_DIR "/robots/two_arm.yaml", SRW_TEST_DATA_DIR "/robots/third_party_mounted.yaml",
             directory.write("limit_combinations.yaml", limitCombinationsRobot())};
  }
};

std::string xmlName(const std::string& name) {
  std::string out = name;
  for (char& c : out)
    if (c == '/') c = '_';
  return out;
}

// ---------------------------------------------------------------------------
// urdfdom reads the export

TEST(UrdfExport, UrdfdomParsesEveryRobotWithEveryLimitCombination) {
  const RobotFiles robots;
  for (const std::string& path : robots.paths) {
    const Model model = loadRobotFile(path);
    SCOPED_TRACE(model.name);
    const std::string text = exportUrdf(model);
    const urdf::ModelInterfaceSharedPtr parsed = urdf::parseURDF(text);
    ASSERT_TRUE(parsed) << "urdfdom refused the export";
    EXPECT_EQ(parsed->getRoot()->name, xmlName(model.bodies[0].name));
    std::vector<urdf::LinkSharedPtr> links;
    parsed->getLinks(links);
    EXPECT_EQ(links.size(), model.bodies.size() + model.arms.size());
    for (const Arm& arm : model.arms)
      for (std::size_t j = 0; j < arm.bodies.size(); ++j) {
        const Body& body = model.bodies[arm.bodies[j]];
        const urdf::JointConstSharedPtr joint = parsed->getJoint(xmlName(arm.name) + "_joint" + std::to_string(j + 1));
        ASSERT_TRUE(joint) << body.name;
        EXPECT_EQ(joint->child_link_name, xmlName(body.name));
        EXPECT_EQ(parsed->getLink(joint->name), nullptr) << "joint and link share a name";
        const JointLimits& limits = body.limits;
        const bool bounded = limits.position_min.has_value();
        EXPECT_EQ(joint->type, bounded ? urdf::Joint::REVOLUTE : urdf::Joint::CONTINUOUS) << body.name;
        if (!bounded && !limits.rate && !limits.torque) {
          EXPECT_FALSE(joint->limits) << body.name;
          continue;
        }
        ASSERT_TRUE(joint->limits) << body.name;
        if (bounded) {
          EXPECT_EQ(joint->limits->lower, *limits.position_min);
          EXPECT_EQ(joint->limits->upper, *limits.position_max);
        }
        EXPECT_EQ(joint->limits->effort, limits.torque.value_or(kUrdfUnknownLimit)) << body.name;
        EXPECT_EQ(joint->limits->velocity, limits.rate.value_or(kUrdfUnknownLimit)) << body.name;
      }
    for (const Arm& arm : model.arms) {
      const urdf::LinkConstSharedPtr tool = parsed->getLink(xmlName(arm.name) + "_tool");
      ASSERT_TRUE(tool);
      ASSERT_TRUE(tool->inertial);
      EXPECT_EQ(tool->inertial->mass, 0.0);
      EXPECT_EQ(tool->parent_joint->type, urdf::Joint::FIXED);
    }
  }
}

TEST(UrdfExport, CheckUrdfAcceptsEveryRobot) {
  const std::string check_urdf = SRW_CHECK_URDF;
  if (check_urdf.empty()) GTEST_SKIP() << "check_urdf (liburdfdom-tools) not installed";
  const RobotFiles robots;
  for (const std::string& path : robots.paths) {
    const Model model = loadRobotFile(path);
    const std::string file = robots.directory.write(model.name + ".urdf", exportUrdf(model));
    const testing::CommandResult result = testing::runCommand(check_urdf, {file}, robots.directory.path());
    EXPECT_EQ(result.exit_code, 0) << model.name << ": " << result.out << result.err;
  }
}

// The SRDF is well-formed XML naming only links and joints of the URDF.
TEST(UrdfExport, SrdfNamesOnlyLinksOfTheUrdf) {
  const RobotFiles robots;
  for (const std::string& path : robots.paths) {
    const Model model = loadRobotFile(path);
    SCOPED_TRACE(model.name);
    const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(exportUrdf(model));
    ASSERT_TRUE(urdf_model);
    TiXmlDocument srdf;
    srdf.Parse(exportSrdf(model).c_str());
    ASSERT_FALSE(srdf.Error()) << srdf.ErrorDesc();
    const TiXmlElement* robot = srdf.RootElement();
    ASSERT_TRUE(robot);
    EXPECT_STREQ(robot->Value(), "robot");
    EXPECT_EQ(std::string(robot->Attribute("name")), model.name);
    const auto isLink = [&](const char* name) { return name && urdf_model->getLink(name) != nullptr; };
    int virtual_joints = 0, groups = 0, disabled = 0;
    std::set<std::pair<std::string, std::string>> pairs;
    for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string tag = e->Value();
      if (tag == "virtual_joint") {
        ++virtual_joints;
        EXPECT_STREQ(e->Attribute("type"), "floating");
        EXPECT_STREQ(e->Attribute("child_link"), urdf_model->getRoot()->name.c_str());
        EXPECT_FALSE(isLink(e->Attribute("name")));
        EXPECT_FALSE(urdf_model->getJoint(e->Attribute("name")));
      } else if (tag == "group") {
        ++groups;
        const TiXmlElement* chain = e->FirstChildElement("chain");
        ASSERT_TRUE(chain);
        EXPECT_TRUE(isLink(chain->Attribute("base_link")));
        EXPECT_TRUE(isLink(chain->Attribute("tip_link")));
      } else if (tag == "disable_collisions") {
        ++disabled;
        EXPECT_TRUE(isLink(e->Attribute("link1"))) << e->Attribute("link1");
        EXPECT_TRUE(isLink(e->Attribute("link2"))) << e->Attribute("link2");
        pairs.emplace(e->Attribute("link1"), e->Attribute("link2"));
      } else {
        ADD_FAILURE() << "unexpected <" << tag << ">";
      }
    }
    EXPECT_EQ(virtual_joints, 1);
    EXPECT_EQ(groups, static_cast<int>(model.arms.size()));
    std::size_t allowed = 0;
    for (const Arm& arm : model.arms) {
      allowed += arm.allowed_collisions.size();
      for (const auto& [a, b] : arm.allowed_collisions)
        EXPECT_TRUE(pairs.count({xmlName(arm.name + "/" + a), xmlName(arm.name + "/" + b)})) << a << " " << b;
    }
    EXPECT_EQ(disabled, model.nj + static_cast<int>(allowed));
  }
}

// ---------------------------------------------------------------------------
// Round trip: export -> import

void expectSameDynamics(const Model& expected, const Model& actual, unsigned seed) {
  ASSERT_EQ(actual.nq, expected.nq);
  ASSERT_EQ(actual.arms.size(), expected.arms.size());
  Data data_expected(expected), data_actual(actual);
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 10; ++trial) {
    SCOPED_TRACE("state " + std::to_string(trial));
    const VecX q = testing::randomConfiguration(expected, rng);
    const VecX u = testing::randomSpeeds(expected, rng);
    const MatX M_expected = massMatrix(expected, data_expected, q);
    const MatX M_actual = massMatrix(actual, data_actual, q);
    double worst = 0.0;  // |dM_ij| / sqrt(M_ii M_jj): sees a wrist entry next to the base's
    for (int i = 0; i < expected.nv; ++i)
      for (int j = 0; j < expected.nv; ++j)
        worst = std::max(worst, std::abs(M_actual(i, j) - M_expected(i, j)) /
                                    std::sqrt(M_expected(i, i) * M_expected(j, j)));
    EXPECT_LT(worst, 1e-12);
    const VecX Q_expected = nonlinearEffects(expected, data_expected, q, u);
    const VecX Q_actual = nonlinearEffects(actual, data_actual, q, u);
    EXPECT_LT((Q_actual - Q_expected).norm(), 1e-12 * Q_expected.norm());
    const Momentum h_expected = momentum(expected, data_expected, q, u);
    const Momentum h_actual = momentum(actual, data_actual, q, u);
    EXPECT_LT((h_actual.linear - h_expected.linear).norm(), 1e-12 * h_expected.linear.norm());
    EXPECT_LT((h_actual.angular_about_com - h_expected.angular_about_com).norm(),
              1e-12 * h_expected.angular_about_com.norm());
    forwardKinematics(expected, data_expected, q);
    forwardKinematics(actual, data_actual, q);
    for (std::size_t a = 0; a < expected.arms.size(); ++a) {
      const Eigen::Isometry3d X_expected = toolPose(expected, data_expected, static_cast<int>(a));
      const Eigen::Isometry3d X_actual = toolPose(actual, data_actual, static_cast<int>(a));
      EXPECT_LT((X_actual.translation() - X_expected.translation()).norm(), 1e-12);
      EXPECT_LT((X_actual.linear() - X_expected.linear()).norm(), 1e-12);
    }
  }
}

void expectSameDescription(const Model& expected, const Model& actual) {
  ASSERT_EQ(actual.bodies.size(), expected.bodies.size());
  for (std::size_t a = 0; a < expected.arms.size(); ++a) EXPECT_EQ(actual.arms[a].name, xmlName(expected.arms[a].name));
  for (std::size_t k = 0; k < expected.bodies.size(); ++k) {
    const Body &b = expected.bodies[k], &c = actual.bodies[k];
    SCOPED_TRACE(b.name);
    if (k > 0) {
      const std::string link = b.name.substr(b.name.find('/') + 1);
      EXPECT_EQ(c.name, xmlName(expected.arms[b.arm].name) + "/" + xmlName(link));
    }
    EXPECT_EQ(c.parent, b.parent);
    EXPECT_EQ(c.limits.position_min, b.limits.position_min);
    EXPECT_EQ(c.limits.position_max, b.limits.position_max);
    EXPECT_EQ(c.limits.rate, b.limits.rate);
    EXPECT_EQ(c.limits.torque, b.limits.torque);
    ASSERT_EQ(c.collision.size(), b.collision.size());
    for (std::size_t s = 0; s < b.collision.size(); ++s) {
      EXPECT_EQ(c.collision[s].type, b.collision[s].type);
      EXPECT_NEAR(c.collision[s].radius, b.collision[s].radius, 1e-15);
    }
  }
}

TEST(UrdfImport, ExportedUrdfOfEveryRobotImportsToTheSameDynamics) {
  const RobotFiles robots;
  unsigned seed = 1201;
  for (const std::string& path : robots.paths) {
    const Model model = loadRobotFile(path);
    SCOPED_TRACE(model.name);
    const std::string file = robots.directory.write(model.name + ".urdf", exportUrdf(model));
    const UrdfRobot imported = importUrdfRobot(file);
    EXPECT_TRUE(imported.warnings.empty()) << imported.warnings.front();
    expectSameDescription(model, imported.model);
    expectSameDynamics(model, imported.model, seed++);
    // And through the robot file srmodel --import-urdf writes.
    const Model reloaded =
        loadRobotFile(robots.directory.write(model.name + "_imported.yaml", exportRobotFile(imported.model)));
    expectSameDescription(model, reloaded);
    expectSameDynamics(model, reloaded, seed++);
  }
}

// A "world" root with a floating joint to the base (how some files mark a
// free-flyer) is dropped; a mimic joint imports as independent, with a note.
TEST(UrdfImport, WorldFloatingRootAndMimicJoint) {
  TemporaryDirectory directory;
  const Model model = loadRobotFile(SRW_TEST_DATA_DIR "/robots/one_arm.yaml");
  std::string text = exportUrdf(model);
  const std::size_t robot_end = text.find('>', text.find("<robot ")) + 1;
  text.insert(robot_end, "\n  <link name=\"world\"/>\n  <joint name=\"world_to_base\" type=\"floating\">\n"
                         "    <parent link=\"world\"/>\n    <child link=\"servicer\"/>\n  </joint>");
  const std::size_t joint2 = text.find("<joint name=\"manipulator_joint2\"");
  ASSERT_NE(joint2, std::string::npos);
  text.insert(text.find("</joint>", joint2), "  <mimic joint=\"manipulator_joint1\" multiplier=\"2\"/>\n  ");
  const UrdfRobot imported = importUrdfRobot(directory.write("world.urdf", text));
  EXPECT_EQ(imported.model.bodies[0].name, "servicer");
  expectSameDynamics(model, imported.model, 1231);
  std::string all;
  for (const std::string& warning : imported.warnings) all += warning + "\n";
  EXPECT_NE(all.find("floating joint 'world_to_base' dropped"), std::string::npos) << all;
  EXPECT_NE(all.find("mimics 'manipulator_joint1'"), std::string::npos) << all;
}

// ---------------------------------------------------------------------------
// The hand-written third-party arm

TEST(UrdfImport, ThirdPartyArmMergesFixedLinksAndDropsWhatItCannotKeep) {
  const std::string urdf = SRW_TEST_DATA_DIR "/robots/third_party_arm.urdf";
  const UrdfChain chain = readUrdfChain(urdf, "base_link", "tool0");
  ASSERT_EQ(chain.links.size(), 5u);
  const std::vector<std::string> names = {"shoulder_link", "upper_arm_link", "forearm_link", "wrist_link", "hand_link"};
  double mass = 0.0;
  for (std::size_t k = 0; k < names.size(); ++k) {
    EXPECT_EQ(chain.links[k].name, names[k]);
    EXPECT_EQ(chain.links[k].parent, static_cast<int>(k) - 1);
    mass += chain.links[k].mass;
  }
  // Elbow housing into the upper arm, camera into the forearm; the 4 kg
  // base_link stays with the mount.
  EXPECT_NEAR(chain.links[1].mass, 4.7 + 1.3, 1e-15);
  EXPECT_NEAR(chain.links[2].mass, 2.4 + 0.35, 1e-15);
  EXPECT_NEAR(mass, 3.1 + 4.7 + 1.3 + 2.4 + 0.35 + 0.9 + 0.6, 1e-13);
  // Continuous joint: rate and torque only; revolute: all four.
  EXPECT_FALSE(chain.links[3].limits.position_min);
  EXPECT_EQ(chain.links[3].limits.torque, 15.0);
  EXPECT_EQ(chain.links[0].limits.position_min, -2.9);
  EXPECT_EQ(chain.links[0].limits.rate, 2.2);
  // The elbow axis (0 1 0.2) normalised.
  EXPECT_LT((chain.links[2].axis_L - Vec3(0, 1, 0.2).normalized()).norm(), 1e-15);
  // Forearm: the mesh skipped, the sphere kept.
  ASSERT_EQ(chain.links[2].collision.size(), 1u);
  EXPECT_EQ(chain.links[2].collision[0].type, CollisionShape::Type::Sphere);
  std::string all;
  for (const std::string& warning : chain.warnings) all += warning + "\n";
  for (const char* expected : {"forearm.stl", "<transmission>", "<gazebo>", "4 kg", "damping"})
    EXPECT_NE(all.find(expected), std::string::npos) << expected << " not in:\n" << all;
}

// The tool point: tool0's origin, two fixed joints beyond the hand link,
// composed by hand from the file's numbers.
TEST(UrdfImport, ToolPointIsTheTipLinkOrigin) {
  const UrdfChain chain = readUrdfChain(SRW_TEST_DATA_DIR "/robots/third_party_arm.urdf", "base_link", "tool0");
  const Mat3 R_HandFlange = Eigen::AngleAxisd(0.785, Vec3::UnitZ()).toRotationMatrix();
  const Vec3 expected = Vec3(0, 0, 0.1) + R_HandFlange * Vec3(0.01, 0, 0.04);
  EXPECT_LT((chain.p_LastTip - expected).norm(), 1e-15);
}

// `text` with the first `from` replaced by `to` (which must be there).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// A <capsule> collision (a URDF extension urdfdom 3 drops silently) is read
// from the XML: its cylindrical part along the collision frame's z.
TEST(UrdfImport, CapsuleCollisionIsKept) {
  TemporaryDirectory directory;
  std::string text = testing::readFile(SRW_TEST_DATA_DIR "/robots/third_party_arm.urdf");
  const std::string sphere = "<origin xyz=\"0.32 0 0\" rpy=\"0 0 0\"/>\n      <geometry><sphere radius=\"0.045\"/>";
  ASSERT_NE(text.find(sphere), std::string::npos);
  text.replace(text.find(sphere), sphere.size(),
               "<origin xyz=\"0.32 0 0\" rpy=\"0 1.5707963267948966 0\"/>\n      <geometry><capsule radius=\"0.045\" "
               "length=\"0.1\"/>");
  const UrdfChain chain = readUrdfChain(directory.write("capsule.urdf", text), "base_link", "tool0");
  ASSERT_EQ(chain.links[2].collision.size(), 1u);
  const CollisionShape& capsule = chain.links[2].collision[0];
  EXPECT_EQ(capsule.type, CollisionShape::Type::Capsule);
  EXPECT_EQ(capsule.radius, 0.045);
  // z of the rotated frame is the link's x: the segment runs 0.27 -> 0.37.
  EXPECT_LT((capsule.from - Vec3(0.27, 0, 0)).norm(), 1e-15);
  EXPECT_LT((capsule.to - Vec3(0.37, 0, 0)).norm(), 1e-15);

  // A geometry nobody knows (here a typo) is dropped by urdfdom; we say so.
  const std::string typo = replaced(text, "<capsule radius", "<capsul radius");
  const UrdfChain dropped = readUrdfChain(directory.write("typo.urdf", typo), "base_link", "tool0");
  EXPECT_TRUE(dropped.links[2].collision.empty());
  std::string all;
  for (const std::string& warning : dropped.warnings) all += warning + "\n";
  EXPECT_NE(all.find("unknown geometry <capsul>"), std::string::npos) << all;
}

// ---------------------------------------------------------------------------
// Bad URDFs

std::string thirdPartyText() { return testing::readFile(SRW_TEST_DATA_DIR "/robots/third_party_arm.urdf"); }

struct BadUrdf {
  const char* label;
  std::string from, to;
  const char* field;    // the link or joint the error names
  const char* problem;  // part of the message
};

TEST(UrdfImport, BadUrdfsAreRefusedNamingFileLinkOrJoint) {
  const std::vector<BadUrdf> cases = {
      {"prismatic", "name=\"elbow\" type=\"revolute\"", "name=\"elbow\" type=\"prismatic\"", "joint 'elbow'",
       "prismatic"},
      {"floating", "name=\"wrist_roll\" type=\"continuous\"", "name=\"wrist_roll\" type=\"floating\"",
       "joint 'wrist_roll'", "floating"},
      {"reversed_limits", "lower=\"-2.6\" upper=\"2.6\"", "lower=\"2.6\" upper=\"-2.6\"", "joint 'elbow'",
       "lower < upper"},
      {"negative_mass", "<mass value=\"2.4\"/>", "<mass value=\"-2.4\"/>", "link 'forearm_link'", "mass"},
      {"triangle", "ixx=\"0.0042\" ixy=\"0.0011\" ixz=\"-0.0006\" iyy=\"0.041\" iyz=\"-0.0004\" izz=\"0.039\"",
       "ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.001\" iyz=\"0\" izz=\"0.039\"", "link 'forearm_link' <inertia>",
       "triangle inequality"},
      {"not_positive_definite", "ixx=\"0.0011\" ixy=\"0.00013\"", "ixx=\"-0.0011\" ixy=\"0.00013\"",
       "link 'wrist_link' <inertia>", "positive definite"},
      {"massless_moving_link",
       "<mass value=\"0.9\"/>\n      <inertia ixx=\"0.0011\" ixy=\"0.00013\" ixz=\"0.00007\" iyy=\"0.0010\" "
       "iyz=\"-0.00009\" izz=\"0.0006\"/>",
       "<mass value=\"0\"/>\n      <inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/>",
       "link 'wrist_link'", "no mass"},
      {"zero_sphere", "<sphere radius=\"0.045\"/>", "<sphere radius=\"0\"/>", "link 'forearm_link' <collision>",
       "sphere radius"},
      {"branch", "name=\"camera_mount\" type=\"fixed\"", "name=\"camera_mount\" type=\"revolute\"",
       "joint 'camera_mount'", "serial chain"},
      // urdfdom's own refusal, its message carried over.
      {"no_velocity", "effort=\"80\" velocity=\"2.2\"/>\n  </joint>\n  <link name=\"shoulder_link\">",
       "effort=\"80\"/>\n  </joint>\n  <link name=\"shoulder_link\">", "", "velocity"},
  };
  TemporaryDirectory directory;
  for (const BadUrdf& bad : cases) {
    SCOPED_TRACE(bad.label);
    std::string text = thirdPartyText();
    if (std::string(bad.label) == "branch")  // a revolute joint needs a <limit>
      text = replaced(text, "rpy=\"0 -0.5 1.2\"/>", "rpy=\"0 -0.5 1.2\"/>\n    <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>");
    const std::string file = directory.write(std::string(bad.label) + ".urdf", replaced(text, bad.from, bad.to));
    try {
      readUrdfChain(file, "base_link", "tool0");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), file);
      EXPECT_EQ(e.field(), bad.field) << e.what();
      EXPECT_NE(e.problem().find(bad.problem), std::string::npos) << e.what();
    }
  }
}

TEST(UrdfImport, ChainEndsMustExistAndBeOrdered) {
  const std::string urdf = SRW_TEST_DATA_DIR "/robots/third_party_arm.urdf";
  EXPECT_THROW(readUrdfChain(urdf, "no_such_link", "tool0"), InputError);
  EXPECT_THROW(readUrdfChain(urdf, "tool0", "base_link"), InputError);  // reversed
  EXPECT_THROW(readUrdfChain(urdf, "hand_link", "tool0"), InputError);  // no joint between
  EXPECT_THROW(readUrdfChain(SRW_TEST_DATA_DIR "/robots/missing.urdf", "base_link", "tool0"), InputError);
}

// In a robot file: the URDF path is relative to the robot file, tool_point
// is in the tip frame, and `links` and `urdf` exclude each other.
TEST(UrdfImport, RobotFileArmFromUrdf) {
  TemporaryDirectory directory;
  const std::string urdf = directory.write("arm.urdf", thirdPartyText());
  const std::string base = R"(format: srw-robot/1
name: t
base: {mass: 100.0, com: [0, 0, 0], inertia: {about: com, diagonal: [10, 11, 12]}}
arms:
  - name: a
    mount: {position: [0.5, 0, 0]}
)";
  const Model with_tool = loadRobotFile(
      directory.write("t1.yaml", base + "    tool_point: [0, 0, 0.1]\n    urdf: {file: arm.urdf, base_link: base_link, tip_link: tool0}\n"));
  const Model without = loadRobotFile(
      directory.write("t2.yaml", base + "    urdf: {file: arm.urdf, base_link: base_link, tip_link: tool0}\n"));
  const UrdfChain chain = readUrdfChain(urdf, "base_link", "tool0");
  EXPECT_LT((with_tool.arms[0].p_LTool - (chain.p_LastTip + chain.R_LastTip * Vec3(0, 0, 0.1))).norm(), 1e-15);
  EXPECT_LT((without.arms[0].p_LTool - chain.p_LastTip).norm(), 1e-15);
  EXPECT_EQ(with_tool.bodies[1].name, "a/shoulder_link");
  try {
    loadRobotFile(directory.write(
        "t3.yaml", base + "    urdf: {file: arm.urdf, base_link: base_link, tip_link: tool0}\n    links: []\n"));
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("either 'links' or 'urdf'"), std::string::npos) << e.what();
  }
}

// srmodel --import-urdf writes a robot file that loads to the same model;
// a bad URDF exits 2 and writes nothing.
TEST(UrdfImport, SrmodelImportUrdf) {
  TemporaryDirectory directory;
  const Model model = loadRobotFile(SRW_TEST_DATA_DIR "/robots/two_arm.yaml");
  const std::string urdf = directory.write("two_arm.urdf", exportUrdf(model));
  const std::string output = directory.file("two_arm.yaml");
  const testing::CommandResult ok =
      testing::runCommand(SRW_APPS_DIR "/srmodel", {"--import-urdf", urdf, "--output", output}, directory.path());
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  expectSameDynamics(model, loadRobotFile(output), 1299);

  const std::string bad = directory.write("bad.urdf", replaced(exportUrdf(model), "<robot", "<robt"));
  const std::string bad_output = directory.file("bad.yaml");
  const testing::CommandResult refused =
      testing::runCommand(SRW_APPS_DIR "/srmodel", {"--import-urdf", bad, "--output", bad_output}, directory.path());
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("bad.urdf"), std::string::npos) << refused.err;
  EXPECT_FALSE(std::filesystem::exists(bad_output));
}

}  // namespace
}  // namespace srw
