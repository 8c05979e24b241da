// State files: the spellings a file may use for the same state (attitude as a
// quaternion, roll-pitch-yaw in radians or degrees; joint angles in degrees or
// radians; per arm or once for all arms) give the same q and u, in the
// orderings of model.hpp; bad files throw an InputError naming the field.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "core/input_error.hpp"
#include "core/robot_file.hpp"
#include "core/state_file.hpp"
#include "tests/support/temporary_directory.hpp"
#include "tests/support/test_names.hpp"

namespace srw {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;

std::string stateFile(const std::string& name) { return SRW_TEST_DATA_DIR "/states/" + name; }

const Model& referenceRobot() {
  static const Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  return model;
}

// R_IB = Rz(yaw) Ry(pitch) Rx(roll) (the digest's convention), built from
// Eigen's angle-axis rotations rather than from core/rotation.
Mat3 rotationZyx(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX()))
      .toRotationMatrix();
}

Mat3 rotationOfConfiguration(const VecX& q) {
  return Eigen::Quaterniond(q[3], q[4], q[5], q[6]).toRotationMatrix();
}

double degrees(double value) { return value * kPi / 180.0; }

using testing::TemporaryDirectory;

InputError expectInputError(const Model& model, const std::string& file) {
  try {
    loadStateFile(model, file);
  } catch (const InputError& error) {
    return error;
  } catch (const std::exception& other) {
    ADD_FAILURE() << file << ": threw something else than InputError: " << other.what();
    return InputError(file, "<wrong exception>", other.what());
  }
  ADD_FAILURE() << file << ": loaded without error";
  return InputError(file, "<no error>", "");
}

// ---------------------------------------------------------------------------
// Equivalent spellings.

TEST(StateFile, AttitudeAsQuaternionRollPitchYawAndDegreesAgree) {
  const Model& model = referenceRobot();
  const RobotState from_deg = loadStateFile(model, stateFile("attitude_rpy_deg.yaml"));
  const RobotState from_rad = loadStateFile(model, stateFile("attitude_rpy.yaml"));
  const RobotState from_quat = loadStateFile(model, stateFile("attitude_quaternion.yaml"));
  const Mat3 expected = rotationZyx(degrees(10), degrees(-20), degrees(30));
  for (const RobotState* state : {&from_deg, &from_rad, &from_quat}) {
    ASSERT_EQ(state->q.size(), model.nq);
    ASSERT_EQ(state->u.size(), model.nv);
    EXPECT_NEAR(state->q.segment<4>(3).norm(), 1.0, 1e-15);
    EXPECT_LT((rotationOfConfiguration(state->q) - expected).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_EQ(Vec3(state->q.head<3>()), Vec3(1.0, -2.0, 0.5));
    EXPECT_EQ(Vec3(state->u.head<3>()), Vec3(0.1, -0.2, 0.05));
    // angular_velocity_deg [1, 2, -3] deg/s and its radian spelling.
    EXPECT_LT((Vec3(state->u.segment<3>(3)) - Vec3(degrees(1), degrees(2), degrees(-3))).norm(), 1e-16);
    // Nothing given for the joints: at zero and at rest.
    EXPECT_EQ(state->q.tail(model.nj).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(state->u.tail(model.nj).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(StateFile, NonUnitQuaternionIsNormalised) {
  TemporaryDirectory directory;
  const std::string file = directory.write("state.yaml", "base: {attitude_quaternion: [2, 0, 0, 2]}\n");
  const RobotState state = loadStateFile(referenceRobot(), file);
  const double half = std::sqrt(0.5);
  EXPECT_LT((Eigen::Vector4d(state.q.segment<4>(3)) - Eigen::Vector4d(half, 0, 0, half)).norm(), 1e-15);
}

TEST(StateFile, JointAnglesInDegreesAndRadiansAgreeInArmMajorOrder) {
  const Model& model = referenceRobot();
  const RobotState deg = loadStateFile(model, stateFile("joints_deg.yaml"));
  const RobotState rad = loadStateFile(model, stateFile("joints_rad.yaml"));
  const double arms[3][7] = {{-7.02, 155.24, -142.08, -13.15, -3.37, 0, 0},
                             {10, 20, 30, 40, 50, 60, 70},
                             {-1, -2, -3, -4, -5, -6, -7}};
  const double rates[3][7] = {{1, 2, 3, 4, 5, 6, 7}, {0, 0, 0, 0, 0, 0, 0}, {-0.5, 0.5, -0.5, 0.5, -0.5, 0.5, -0.5}};
  for (int a = 0; a < 3; ++a)
    for (int j = 0; j < 7; ++j) {
      const int joint = 7 * a + j;
      for (const RobotState* state : {&deg, &rad}) {
        EXPECT_NEAR(state->q[7 + joint], degrees(arms[a][j]), 1e-15) << "arm " << a << " joint " << j;
        EXPECT_NEAR(state->u[6 + joint], degrees(rates[a][j]), 1e-16) << "arm " << a << " joint " << j;
      }
    }
  // No base block: at the origin, identity attitude, at rest.
  EXPECT_EQ(deg.q.head<7>(), (VecX(7) << 0, 0, 0, 1, 0, 0, 0).finished());
  EXPECT_EQ(deg.u.head<6>().cwiseAbs().maxCoeff(), 0.0);
}

TEST(StateFile, AllArmsPositionsEqualsOneListPerArm) {
  const Model& model = referenceRobot();
  const RobotState all = loadStateFile(model, stateFile("all_arms_positions.yaml"));
  const RobotState per_arm = loadStateFile(model, stateFile("per_arm_positions.yaml"));
  EXPECT_EQ(all.q, per_arm.q);
  EXPECT_EQ(all.u, per_arm.u);
  EXPECT_NEAR(all.q[7 + 7 * 2 + 1], degrees(155.24), 1e-15);  // arm 3, joint 2
  EXPECT_NEAR(all.u[6 + 7 * 1 + 6], degrees(7), 1e-16);       // arm 2, joint 7
}

// The paper's initial state (digest, section 3).
TEST(StateFile, PaperInitialStateIsTheDigestsPosture) {
  const Model& model = referenceRobot();
  const RobotState state = loadStateFile(model, SRW_DATA_DIR "/states/paper_initial.yaml");
  EXPECT_LT((rotationOfConfiguration(state.q) - rotationZyx(degrees(2), degrees(3), degrees(2))).cwiseAbs().maxCoeff(),
            1e-15);
  const double stowed[7] = {-7.02, 155.24, -142.08, -13.15, -3.37, 0, 0};
  for (int a = 0; a < 3; ++a)
    for (int j = 0; j < 7; ++j) EXPECT_NEAR(state.q[7 + 7 * a + j], degrees(stowed[j]), 1e-15);
  EXPECT_EQ(state.u.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(state.q.head<3>().cwiseAbs().maxCoeff(), 0.0);
}

// Arms of different lengths: per-arm lists in arm-major order, and
// all_arms_positions (which needs equal joint counts) is refused.
TEST(StateFile, ArmsOfDifferentLengths) {
  const char* robot = R"(name: uneven
base: {mass: 10.0, com: [0, 0, 0], inertia: {diagonal: [1, 1, 1]}}
arms:
  - name: long
    mount: {position: [0.5, 0, 0]}
    tool_point: [0.1, 0, 0]
    links:
      - {name: a, joint: {offset: [0, 0, 0], axis: [0, 0, 1]}, mass: 1, com: &c [0.05, 0, 0],
         inertia: &I {about: com, diagonal: [0.001, 0.001, 0.001]}}
      - {name: b, joint: {offset: [0.1, 0, 0], axis: [0, 1, 0]}, mass: 1, com: *c, inertia: *I}
      - {name: c, joint: {offset: [0.1, 0, 0], axis: [0, 1, 0]}, mass: 1, com: *c, inertia: *I}
  - name: short
    mount: {position: [-0.5, 0, 0]}
    tool_point: [0.1, 0, 0]
    links:
      - {name: a, joint: {offset: [0, 0, 0], axis: [0, 0, 1]}, mass: 1, com: *c, inertia: *I}
      - {name: b, joint: {offset: [0.1, 0, 0], axis: [0, 1, 0]}, mass: 1, com: *c, inertia: *I}
)";
  TemporaryDirectory directory;
  const Model model = loadRobotFile(directory.write("uneven.yaml", robot));
  ASSERT_EQ(model.nj, 5);
  const RobotState state = loadStateFile(
      model, directory.write("state.yaml", "joints: {unit: rad, positions: [[0.1, 0.2, 0.3], [0.4, 0.5]],"
                                           " rates: [[1, 2, 3], [4, 5]]}\n"));
  const double angles[5] = {0.1, 0.2, 0.3, 0.4, 0.5};
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(state.q[7 + k], angles[k]) << k;
    EXPECT_EQ(state.u[6 + k], k + 1.0) << k;
  }
  const std::string bad = directory.write("all.yaml", "joints: {unit: rad, all_arms_positions: [0.1, 0.2, 0.3]}\n");
  const InputError error = expectInputError(model, bad);
  EXPECT_EQ(error.field(), "joints.all_arms_positions") << error.what();
  const std::string bad_short =
      directory.write("short.yaml", "joints: {unit: rad, positions: [[0.1, 0.2, 0.3], [0.4]]}\n");
  EXPECT_EQ(expectInputError(model, bad_short).field(), "joints.positions[1]");
}

// readRobotState reads a state embedded in another document (a scenario file)
// and names fields from that document's root.
TEST(StateFile, EmbeddedStateNamesFieldsFromTheDocumentRoot) {
  TemporaryDirectory directory;
  const std::string file = directory.write(
      "scenario.yaml", "initial:\n  joints: {unit: deg, all_arms_positions: [1, 2, 3]}\n");
  const YamlField root = loadYamlFile(file);
  try {
    readRobotState(referenceRobot(), root["initial"]);
    FAIL() << "accepted 3 joint angles for arms of 7";
  } catch (const InputError& error) {
    EXPECT_EQ(error.file(), file);
    EXPECT_EQ(error.field(), "initial.joints.all_arms_positions");
    EXPECT_NE(error.problem().find("7"), std::string::npos) << error.what();
  }
}

// ---------------------------------------------------------------------------
// Bad files.

struct BadState {
  const char* file;
  const char* field;
  std::vector<const char*> problem_words;
};

const std::vector<BadState> kBadStates = {
    {"wrong_arm_count.yaml", "joints.positions", {"one list per arm", "3", "got 2"}},
    {"wrong_joint_count.yaml", "joints.positions[1]", {"7 numbers", "got 6"}},
    {"wrong_all_arms_count.yaml", "joints.all_arms_rates", {"7 numbers", "got 8"}},
    {"unknown_unit.yaml", "joints.unit", {"deg", "rad"}},
    {"missing_unit.yaml", "joints.unit", {"missing"}},
    {"rpy_and_quaternion.yaml", "base", {"attitude_quaternion", "attitude_rpy_deg"}},
    {"positions_and_all_arms.yaml", "joints", {"positions", "all_arms_positions", "not both"}},
    {"zero_quaternion.yaml", "base.attitude_quaternion", {"non-zero"}},
    {"short_quaternion.yaml", "base.attitude_quaternion", {"4 numbers", "got 3"}},
    {"unknown_key.yaml", "base.attitude_rpy_degs", {"unknown key", "attitude_rpy_deg"}},
    {"nan_velocity.yaml", "base.velocity[1]", {"finite", ".nan"}},
    {"both_angular_velocities.yaml", "base", {"angular_velocity", "angular_velocity_deg", "not both"}},
    {"unsupported_format.yaml", "format", {"unsupported format", "srw-state/2"}},
    {"malformed.yaml", "", {"malformed YAML", "line"}},
};

// Test names and failure messages show the file, not the struct's bytes.
void PrintTo(const BadState& bad, std::ostream* out) { *out << bad.file; }

class BadStateFile : public ::testing::TestWithParam<BadState> {};

TEST_P(BadStateFile, ThrowsInputErrorNamingFileAndField) {
  const BadState& bad = GetParam();
  const std::string file = stateFile(std::string("bad/") + bad.file);
  const InputError error = expectInputError(referenceRobot(), file);
  EXPECT_EQ(error.file(), file);
  EXPECT_EQ(error.field(), bad.field) << error.what();
  for (const char* word : bad.problem_words)
    EXPECT_NE(error.problem().find(word), std::string::npos) << "'" << word << "' not in: " << error.what();
}

std::string testName(const ::testing::TestParamInfo<BadState>& info) {
  return testing::testNameOfFile(info.param.file);
}

INSTANTIATE_TEST_SUITE_P(Loader, BadStateFile, ::testing::ValuesIn(kBadStates), testName);

TEST(BadStateFiles, EveryFileOfTheFolderIsChecked) {
  std::set<std::string> listed;
  for (const BadState& bad : kBadStates) EXPECT_TRUE(listed.insert(bad.file).second) << bad.file;
  int files = 0;
  for (const auto& entry : fs::directory_iterator(SRW_TEST_DATA_DIR "/states/bad")) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    EXPECT_TRUE(listed.count(entry.path().filename().string())) << entry.path() << " has no entry in kBadStates";
  }
  EXPECT_EQ(files, static_cast<int>(listed.size()));
}

TEST(BadStateFiles, MissingFileIsAnInputError) {
  const std::string file = stateFile("no_such_state.yaml");
  const InputError error = expectInputError(referenceRobot(), file);
  EXPECT_EQ(error.file(), file);
  EXPECT_NE(error.problem().find("cannot open"), std::string::npos) << error.what();
}

}  // namespace
}  // namespace srw
