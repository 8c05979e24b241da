// The robot-file loader: every kind of bad input is rejected with an
// InputError naming the file, the field path (indices from 0) and what is
// wrong; valid spellings of the same robot (com or static moment, inertia
// about the hinge or the centre of mass, unnormalised axes, YAML aliases)
// give the same model.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/dynamics.hpp"
#include "core/input_error.hpp"
#include "core/robot_file.hpp"
#include "tests/support/random_state.hpp"
#include "tests/support/temporary_directory.hpp"
#include "tests/support/test_names.hpp"

namespace srw {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;

// The valid robot every file of tests/data/robots/bad/ (but
// two_arms_bad_inertia.yaml) derives from by one defect. Link inertias are
// about the hinge (the default for links): l1 and l2 are diag(0.01, 0.06,
// 0.06) about the hinge, with m = 2 kg and c = [0.15, 0, 0] m, so about the
// centre of mass diag(0.01, 0.06 - 2 0.15^2, same) = diag(0.01, 0.015, 0.015).
const char* const kTinyRobot = R"(format: srw-robot/1
name: tiny
base:
  mass: 100.0
  com: [0, 0, 0]
  inertia: {about: com, diagonal: [10.0, 12.0, 14.0]}
  collision:
    - {shape: sphere, radius: 0.5}
arms:
  - name: arm
    mount: {position: [0.5, 0, 0]}
    tool_point: [0.3, 0, 0]
    allowed_collisions: [[l1, l3]]
    links:
      - name: l1
        joint: {offset: [0, 0, 0], axis: [0, 0, 1]}
        mass: 2.0
        com: [0.15, 0, 0]
        inertia: {diagonal: [0.01, 0.06, 0.06]}
        collision: [{shape: capsule, radius: 0.05, from: [0, 0, 0], to: [0.3, 0, 0]}]
      - name: l2
        joint: {offset: [0.3, 0, 0], axis: [0, 1, 0]}
        mass: 2.0
        static_moment: [0.3, 0, 0]
        inertia: {about: origin, diagonal: [0.01, 0.06, 0.06]}
      - name: l3
        joint: {offset: [0.3, 0, 0], axis: [0, 1, 0]}
        mass: 1.5
        com: [0.1, 0, 0]
        inertia: {diagonal: [0.005, 0.03, 0.03]}
)";

using testing::TemporaryDirectory;

// `text` with its only occurrence of `from` replaced (a test whose edit does
// not apply must fail, not silently test the unedited robot).
std::string replacedOnce(const std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the robot text";
  if (at == std::string::npos) return text;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << "'" << from << "' occurs more than once";
  return text.substr(0, at) + to + text.substr(at + from.size());
}

std::string formatExactly(double value) {
  std::ostringstream s;
  s << std::setprecision(17) << value;
  return s.str();
}

std::string matrixYaml(const Mat3& I) {
  std::string out = "[";
  for (int r = 0; r < 3; ++r) {
    out += r ? ", [" : "[";
    for (int c = 0; c < 3; ++c) out += (c ? ", " : "") + formatExactly(I(r, c));
    out += "]";
  }
  return out + "]";
}

double maxRelativeDifference(const MatX& a, const MatX& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1e-300, b.cwiseAbs().maxCoeff());
}

InputError expectInputError(const std::string& file) {
  try {
    loadRobotFile(file);
  } catch (const InputError& error) {
    return error;
  } catch (const std::exception& other) {
    ADD_FAILURE() << file << ": threw something else than InputError: " << other.what();
    return InputError(file, "<wrong exception>", other.what());
  }
  ADD_FAILURE() << file << ": loaded without error";
  return InputError(file, "<no error>", "");
}

std::string badFile(const std::string& name) { return SRW_TEST_DATA_DIR "/robots/bad/" + name; }

// ---------------------------------------------------------------------------
// Bad files: field path and words of the problem.

struct BadFile {
  const char* file;
  const char* field;
  std::vector<const char*> problem_words;  // each must appear in InputError::problem()
};

const std::vector<BadFile> kBadFiles = {
    {"malformed_indentation.yaml", "", {"malformed YAML", "line 7"}},
    {"malformed_unclosed_bracket.yaml", "", {"malformed YAML", "line"}},
    {"not_a_map.yaml", "", {"map"}},
    {"missing_name.yaml", "name", {"missing"}},
    {"missing_base_mass.yaml", "base.mass", {"missing"}},
    {"missing_arms.yaml", "arms", {"missing"}},
    {"missing_joint_axis.yaml", "arms[0].links[2].joint.axis", {"missing"}},
    {"missing_tool_point.yaml", "arms[0].tool_point", {"missing"}},
    {"no_arms.yaml", "arms", {"at least one arm"}},
    {"no_links.yaml", "arms[0].links", {"at least one link"}},
    {"negative_mass.yaml", "arms[0].links[1].mass", {"positive", "-2"}},
    {"zero_mass.yaml", "base.mass", {"positive", "0"}},
    {"nan_mass.yaml", "arms[0].links[2].mass", {"finite", ".nan"}},
    {"infinite_offset.yaml", "arms[0].links[1].joint.offset[0]", {"finite", ".inf"}},
    {"negative_infinite_inertia.yaml", "base.inertia.diagonal[1]", {"finite", "-.inf"}},
    {"wrong_vector_length.yaml", "arms[0].links[0].com", {"3 numbers", "got 2"}},
    {"unknown_key.yaml", "arms[0].links[1].static_momnet", {"unknown key", "static_moment"}},
    {"unknown_inertia_key.yaml", "base.inertia.diagonals", {"unknown key", "diagonal"}},
    {"com_and_static_moment.yaml", "arms[0].links[0]", {"exactly one", "com", "static_moment"}},
    {"inertia_diagonal_and_matrix.yaml", "base.inertia", {"exactly one", "diagonal", "matrix"}},
    {"inertia_about_unknown.yaml", "arms[0].links[1].inertia.about", {"origin", "com"}},
    {"inertia_not_symmetric.yaml", "arms[0].links[0].inertia", {"not symmetric"}},
    {"inertia_not_positive_definite.yaml", "base.inertia", {"not positive definite", "-10"}},
    {"inertia_not_positive_definite_about_com.yaml",
     "arms[0].links[0].inertia",
     {"not positive definite", "about the centre of mass", "-0.015"}},
    {"inertia_triangle_about_com.yaml",
     "arms[0].links[1].inertia",
     {"triangle inequality", "about the centre of mass", "0.01, 0.01, 0.05"}},
    {"inertia_triangle_given_about_com.yaml", "base.inertia", {"triangle inequality", "10, 12, 25"}},
    {"two_arms_bad_inertia.yaml", "arms[1].links[3].inertia", {"not positive definite"}},
    {"zero_axis.yaml", "arms[0].links[1].joint.axis", {"non-zero"}},
    {"unknown_collision_shape.yaml", "base.collision[0].shape", {"unknown shape", "cone"}},
    {"negative_capsule_radius.yaml", "arms[0].links[0].collision[0].radius", {"positive", "-0.05"}},
    {"box_zero_size.yaml", "base.collision[0].size", {"positive"}},
    {"cylinder_zero_axis.yaml", "base.collision[0].axis", {"non-zero"}},
    {"allowed_collisions_unknown_link.yaml", "arms[0].allowed_collisions[0]", {"no link named 'l9'"}},
    {"position_limits_reversed.yaml", "arms[0].links[1].joint.limits.position_deg", {"min < max"}},
    {"position_limits_equal.yaml", "arms[0].joint_limits.position", {"min < max"}},
    {"base_com_nonzero.yaml", "base.com", {"centre of mass"}},
    {"duplicate_link_names.yaml", "arms[0].links[2].name", {"duplicate link name", "l2"}},
    {"unsupported_format.yaml", "format", {"unsupported format", "srw-robot/2"}},
};

// Files of the folder that document a loader bug (see the  tests).
const std::set<std::string> kKnownBugFiles = {"duplicate_key.yaml"};

// Test names and failure messages show the file, not the struct's bytes.
void PrintTo(const BadFile& bad, std::ostream* out) { *out << bad.file; }

class BadRobotFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadRobotFile, ThrowsInputErrorNamingFileFieldAndProblem) {
  const BadFile& bad = GetParam();
  const std::string file = badFile(bad.file);
  const InputError error = expectInputError(file);
  EXPECT_EQ(error.file(), file);
  EXPECT_EQ(error.field(), bad.field) << error.what();
  for (const char* word : bad.problem_words)
    EXPECT_NE(error.problem().find(word), std::string::npos) << "'" << word << "' not in: " << error.what();
  // The message an app prints carries all three parts.
  const std::string message = error.what();
  EXPECT_EQ(message.find(file), 0u) << message;
  EXPECT_NE(message.find(error.problem()), std::string::npos) << message;
  if (!error.field().empty()) {
    EXPECT_NE(message.find(": " + error.field() + ": "), std::string::npos) << message;
  }
}

std::string testName(const ::testing::TestParamInfo<BadFile>& info) {
  return testing::testNameOfFile(info.param.file);
}

INSTANTIATE_TEST_SUITE_P(Loader, BadRobotFile, ::testing::ValuesIn(kBadFiles), testName);

TEST(BadRobotFiles, EveryFileOfTheFolderIsChecked) {
  std::set<std::string> listed(kKnownBugFiles);
  for (const BadFile& bad : kBadFiles) EXPECT_TRUE(listed.insert(bad.file).second) << bad.file << " listed twice";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(SRW_TEST_DATA_DIR "/robots/bad")) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    EXPECT_TRUE(listed.count(entry.path().filename().string()))
        << entry.path() << " has no entry in kBadFiles: add the field and problem it must report";
  }
  EXPECT_EQ(files, static_cast<int>(listed.size())) << "a listed file is missing from the folder";
}

TEST(BadRobotFiles, MalformedYamlNamesTheLineOfTheDefect) {
  // The unclosed bracket is on line 7; the parser notices it where the
  // sequence should have ended, at most a line later.
  const InputError error = expectInputError(badFile("malformed_unclosed_bracket.yaml"));
  const std::size_t at = error.problem().find("line ");
  ASSERT_NE(at, std::string::npos) << error.what();
  const int line = std::atoi(error.problem().c_str() + at + 5);
  EXPECT_GE(line, 7) << error.what();
  EXPECT_LE(line, 8) << error.what();
}

TEST(BadRobotFiles, MissingFileIsAnInputError) {
  const std::string file = badFile("no_such_file.yaml");
  const InputError error = expectInputError(file);
  EXPECT_EQ(error.file(), file);
  EXPECT_EQ(error.field(), "");
  EXPECT_NE(error.problem().find("cannot open"), std::string::npos) << error.what();
}

TEST(BadRobotFiles, EmptyFileIsAnInputError) {
  TemporaryDirectory directory;
  const std::string file = directory.write("empty.yaml", "");
  const InputError error = expectInputError(file);
  EXPECT_EQ(error.file(), file);
  EXPECT_NE(error.problem().find("map"), std::string::npos) << error.what();
}

// A load-bearing bad file: its only difference from kTinyRobot is the defect,
// so the checks above test that defect and not an unrelated one.
TEST(BadRobotFiles, TheirTemplateIsValid) {
  TemporaryDirectory directory;
  EXPECT_NO_THROW(loadRobotFile(directory.write("tiny.yaml", kTinyRobot)));
}

// Known loader bugs (see the report of issue 2's loader tests). Enable when fixed.

// YAML 1.2 requires unique map keys; yaml-cpp keeps both and the loader reads
// the first, so the negative second mass goes unnoticed.
TEST(BadRobotFiles, DuplicateKeyIsRejected) {
  const InputError error = expectInputError(badFile("duplicate_key.yaml"));
  EXPECT_EQ(error.field(), "arms[0].links[1].mass") << error.what();
  EXPECT_NE(error.problem().find("duplicate"), std::string::npos) << error.what();
}

// A collision cylinder's zero axis is reported as a "joint axis".
TEST(BadRobotFiles, CylinderAxisMessageDoesNotSpeakOfAJoint) {
  const InputError error = expectInputError(badFile("cylinder_zero_axis.yaml"));
  EXPECT_EQ(error.problem().find("joint"), std::string::npos) << error.what();
}

// ---------------------------------------------------------------------------
// Valid spellings.

TEST(RobotFile, TinyRobotHasTheHandComputedMassProperties) {
  TemporaryDirectory directory;
  const Model model = loadRobotFile(directory.write("tiny.yaml", kTinyRobot));
  EXPECT_EQ(model.nj, 3);
  EXPECT_EQ(model.nv, 9);
  EXPECT_NEAR(model.total_mass, 100.0 + 2.0 + 2.0 + 1.5, 1e-12);
  ASSERT_EQ(model.bodies.size(), 4u);
  EXPECT_EQ(model.bodies[1].name, "arm/l1");
  // l2: static moment [0.3, 0, 0] kg m over 2 kg.
  EXPECT_NEAR((model.bodies[2].p_LCm - Vec3(0.15, 0, 0)).norm(), 0.0, 1e-15);
  // Hinge -> centre of mass by hand (see kTinyRobot).
  const Mat3 expected_l1 = Vec3(0.01, 0.015, 0.015).asDiagonal();
  EXPECT_LT((model.bodies[1].I_Cm_L - expected_l1).cwiseAbs().maxCoeff(), 1e-15);
  // l3: diag(0.005, 0.03 - 1.5 0.1^2, same).
  const Mat3 expected_l3 = Vec3(0.005, 0.015, 0.015).asDiagonal();
  EXPECT_LT((model.bodies[3].I_Cm_L - expected_l3).cwiseAbs().maxCoeff(), 1e-15);
  // The base's inertia is central as given.
  EXPECT_EQ(model.bodies[0].I_Cm_L, Mat3(Vec3(10.0, 12.0, 14.0).asDiagonal()));
  // Mount [0.5, 0, 0] plus l1's zero offset; later offsets in the parent frame.
  EXPECT_EQ(model.bodies[1].p_PJ, Vec3(0.5, 0, 0));
  EXPECT_EQ(model.bodies[3].p_PJ, Vec3(0.3, 0, 0));
  EXPECT_EQ(model.arms[0].p_LTool, Vec3(0.3, 0, 0));
  ASSERT_EQ(model.arms[0].allowed_collisions.size(), 1u);
  EXPECT_EQ(model.arms[0].allowed_collisions[0].first, "l1");
  EXPECT_EQ(model.arms[0].allowed_collisions[0].second, "l3");
  ASSERT_EQ(model.bodies[1].collision.size(), 1u);
  EXPECT_EQ(model.bodies[1].collision[0].type, CollisionShape::Type::Capsule);
  EXPECT_EQ(model.bodies[1].collision[0].radius, 0.05);
}

TEST(RobotFile, JointAxesAreNormalised) {
  TemporaryDirectory directory;
  std::string text = replacedOnce(kTinyRobot, "axis: [0, 0, 1]", "axis: [0, 0, 2]");
  text = replacedOnce(text, "offset: [0.3, 0, 0], axis: [0, 1, 0]}\n        mass: 2.0",
                      "offset: [0.3, 0, 0], axis: [1, -2, 2]}\n        mass: 2.0");
  const Model scaled = loadRobotFile(directory.write("scaled.yaml", text));
  EXPECT_EQ(scaled.bodies[1].axis_L, Vec3(0, 0, 1));
  EXPECT_LT((scaled.bodies[2].axis_L - Vec3(1.0 / 3, -2.0 / 3, 2.0 / 3)).norm(), 1e-15);

  // [0, 0, 2] and [0, 0, 1] are the same joint: the same mass matrix.
  const Model unit = loadRobotFile(
      directory.write("unit.yaml", replacedOnce(text, "axis: [0, 0, 2]", "axis: [0, 0, 1]")));
  Data data_scaled(scaled), data_unit(unit);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 3; ++trial) {
    const VecX q = testing::randomConfiguration(unit, rng);
    EXPECT_LT(maxRelativeDifference(massMatrix(scaled, data_scaled, q), massMatrix(unit, data_unit, q)), 1e-14);
  }
}

// Static moment S = m c: the same body whichever is given. An off-axis centre
// of mass exercises every component. The inertia about the hinge is
// diag(0.01, 0.015, 0.015) about the centre of mass c = [0.15, 0.02, -0.01] m
// shifted by hand (m = 2 kg): Ixx = 0.01 + 2 (0.02^2 + 0.01^2) = 0.011,
// Iyy = 0.015 + 2 (0.15^2 + 0.01^2) = 0.0602, Izz = 0.015 + 2 (0.15^2 + 0.02^2)
// = 0.0608, Ixy = -2 0.15 0.02 = -0.006, Ixz = -2 0.15 (-0.01) = 0.003,
// Iyz = -2 0.02 (-0.01) = 0.0004.
TEST(RobotFile, StaticMomentAndCentreOfMassGiveTheSameModel) {
  TemporaryDirectory directory;
  const std::string hinge_inertia =
      replacedOnce(kTinyRobot, "inertia: {about: origin, diagonal: [0.01, 0.06, 0.06]}",
                   "inertia: {about: origin, matrix: [[0.011, -0.006, 0.003], [-0.006, 0.0602, 0.0004], "
                   "[0.003, 0.0004, 0.0608]]}");
  const std::string with_moment =
      replacedOnce(hinge_inertia, "static_moment: [0.3, 0, 0]", "static_moment: [0.3, 0.04, -0.02]");
  const std::string with_com = replacedOnce(hinge_inertia, "static_moment: [0.3, 0, 0]", "com: [0.15, 0.02, -0.01]");
  const Model a = loadRobotFile(directory.write("moment.yaml", with_moment));
  const Model b = loadRobotFile(directory.write("com.yaml", with_com));
  EXPECT_LT((a.bodies[2].p_LCm - Vec3(0.15, 0.02, -0.01)).norm(), 1e-15);
  EXPECT_LT((a.bodies[2].I_Cm_L - Mat3(Vec3(0.01, 0.015, 0.015).asDiagonal())).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((a.bodies[2].p_LCm - b.bodies[2].p_LCm).norm(), 1e-15);
  EXPECT_LT((a.bodies[2].I_Cm_L - b.bodies[2].I_Cm_L).cwiseAbs().maxCoeff(), 1e-15);
  Data data_a(a), data_b(b);
  std::mt19937 rng(12);
  for (int trial = 0; trial < 3; ++trial) {
    const VecX q = testing::randomConfiguration(a, rng);
    EXPECT_LT(maxRelativeDifference(massMatrix(a, data_a, q), massMatrix(b, data_b, q)), 1e-13);
  }
}

// Inertia about the hinge O and about the centre of mass C differ by the
// parallel-axis (Huygens-Steiner) terms, written out component by component:
// I_O,xx = I_C,xx + m (c_y^2 + c_z^2), I_O,xy = I_C,xy - m c_x c_y, ...
TEST(RobotFile, InertiaAboutTheCentreOfMassAndAboutTheHingeFollowTheParallelAxisTheorem) {
  const double m = 2.0;
  const Vec3 c(0.15, 0.02, -0.01);
  Mat3 I_C;
  I_C << 0.012, 0.001, -0.0005,  //
      0.001, 0.016, 0.0003,      //
      -0.0005, 0.0003, 0.014;
  Mat3 I_O;
  I_O(0, 0) = I_C(0, 0) + m * (c.y() * c.y() + c.z() * c.z());
  I_O(1, 1) = I_C(1, 1) + m * (c.x() * c.x() + c.z() * c.z());
  I_O(2, 2) = I_C(2, 2) + m * (c.x() * c.x() + c.y() * c.y());
  I_O(0, 1) = I_O(1, 0) = I_C(0, 1) - m * c.x() * c.y();
  I_O(0, 2) = I_O(2, 0) = I_C(0, 2) - m * c.x() * c.z();
  I_O(1, 2) = I_O(2, 1) = I_C(1, 2) - m * c.y() * c.z();

  const std::string with_com = replacedOnce(kTinyRobot, "static_moment: [0.3, 0, 0]", "com: [0.15, 0.02, -0.01]");
  const std::string given = "inertia: {about: origin, diagonal: [0.01, 0.06, 0.06]}";
  TemporaryDirectory directory;
  const Model about_com = loadRobotFile(directory.write(
      "about_com.yaml", replacedOnce(with_com, given, "inertia: {about: com, matrix: " + matrixYaml(I_C) + "}")));
  const Model about_origin = loadRobotFile(directory.write(
      "about_origin.yaml",
      replacedOnce(with_com, given, "inertia: {about: origin, matrix: " + matrixYaml(I_O) + "}")));
  // Links default to "about the hinge".
  const Model by_default = loadRobotFile(directory.write(
      "default.yaml", replacedOnce(with_com, given, "inertia: {matrix: " + matrixYaml(I_O) + "}")));

  EXPECT_EQ(about_com.bodies[2].I_Cm_L, I_C);
  EXPECT_LT(maxRelativeDifference(about_origin.bodies[2].I_Cm_L, I_C), 1e-12);
  EXPECT_EQ(by_default.bodies[2].I_Cm_L, about_origin.bodies[2].I_Cm_L);

  Data data_com(about_com), data_origin(about_origin);
  std::mt19937 rng(13);
  for (int trial = 0; trial < 3; ++trial) {
    const VecX q = testing::randomConfiguration(about_com, rng);
    EXPECT_LT(maxRelativeDifference(massMatrix(about_com, data_com, q), massMatrix(about_origin, data_origin, q)),
              1e-12);
  }
}

// he2013.yaml writes arm 1 once and refers to it from arms 2 and 3 with YAML
// aliases; all three arms must come out identical but for their mounts.
TEST(RobotFile, YamlAliasesGiveIdenticalArms) {
  const Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  ASSERT_EQ(model.arms.size(), 3u);
  const Arm& first = model.arms[0];
  ASSERT_EQ(first.bodies.size(), 7u);
  for (std::size_t a = 1; a < 3; ++a) {
    const Arm& arm = model.arms[a];
    ASSERT_EQ(arm.bodies.size(), 7u);
    EXPECT_EQ(arm.p_LTool, first.p_LTool);
    EXPECT_EQ(arm.allowed_collisions, first.allowed_collisions);
    for (std::size_t k = 0; k < 7; ++k) {
      const Body& body = model.bodies[arm.bodies[k]];
      const Body& reference = model.bodies[first.bodies[k]];
      EXPECT_EQ(body.name, arm.name + "/link" + std::to_string(k + 1));
      EXPECT_EQ(body.mass, reference.mass);
      EXPECT_EQ(body.p_LCm, reference.p_LCm);
      EXPECT_EQ(body.I_Cm_L, reference.I_Cm_L);
      EXPECT_EQ(body.axis_L, reference.axis_L);
      if (k > 0) {
        EXPECT_EQ(body.p_PJ, reference.p_PJ);
      }
      EXPECT_EQ(body.limits.torque, std::optional<double>(50.0));
      EXPECT_EQ(body.collision.size(), 1u);
    }
  }
  // The mounts (Table 1; the digest's mount frames: Rx(-120 deg (i - 1))).
  const Vec3 mounts[3] = {{0.65, 0.0, 0.6928}, {0.65, 0.6, -0.3464}, {0.65, -0.6, -0.3464}};
  for (int a = 0; a < 3; ++a) {
    const Body& link1 = model.bodies[model.arms[a].bodies[0]];
    EXPECT_LT((link1.p_PJ - mounts[a]).norm(), 1e-15);
    const Mat3 R = Eigen::AngleAxisd(-120.0 * a * kPi / 180.0, Vec3::UnitX()).toRotationMatrix();
    EXPECT_LT((link1.R_PJ - R).cwiseAbs().maxCoeff(), 1e-15) << "arm " << a;
  }
}

}  // namespace
}  // namespace srw
