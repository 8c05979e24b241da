// Input files of the collision library: target files (srw-target/1), the
// trajectory CSV reader, and robot files whose geometry the checker cannot
// use. Bad input is an InputError naming the file and the field.
#include <gtest/gtest.h>

#include <cmath>

#include "collision/target_file.hpp"
#include "collision/trajectory_clearance.hpp"
#include "core/kinematics.hpp"
#include "core/robot_file.hpp"

namespace srw {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;
const std::string kData = SRW_TEST_DATA_DIR "/collision/";

// Runs `load` and expects an InputError whose field and message contain the words.
template <class F>
void expectInputError(F load, const std::string& field_part, const std::string& message_part) {
  try {
    load();
    ADD_FAILURE() << "no error; expected one about " << field_part;
  } catch (const InputError& e) {
    EXPECT_NE(e.field().find(field_part), std::string::npos) << "field: " << e.field() << "; " << e.what();
    EXPECT_NE(std::string(e.what()).find(message_part), std::string::npos) << e.what();
    EXPECT_FALSE(e.file().empty());
  }
}

TEST(TargetFile, TheReferenceTargetIsAMetreCubeInFrontOfTheBase) {
  const Target t = loadTargetFile(SRW_DATA_DIR "/targets/reference.yaml");
  EXPECT_EQ(t.name, "target");
  EXPECT_LT((t.X_IT.translation() - Vec3(3.4, 0, 0)).norm(), 1e-15);
  EXPECT_LT((t.X_IT.linear() - Mat3::Identity()).norm(), 1e-15);
  EXPECT_LT((t.box_size - Vec3::Ones()).norm(), 1e-15);
  const WorldObject w = targetWorldObject(t);
  EXPECT_EQ(w.shape.type, CollisionShape::Type::Box);
  EXPECT_LT((w.shape.center - Vec3(3.4, 0, 0)).norm(), 1e-15);
}

TEST(TargetFile, QuaternionAttitudeAndOffCentreBox) {
  const Target t = loadTargetFile(kData + "target_rotated.yaml");
  EXPECT_EQ(t.name, "crate");
  const Mat3 expected = (Eigen::AngleAxisd(30 * kDegree, Vec3::UnitZ()) * Eigen::AngleAxisd(90 * kDegree, Vec3::UnitX()))
                            .toRotationMatrix();
  EXPECT_LT((t.X_IT.linear() - expected).norm(), 1e-6);
  const WorldObject w = targetWorldObject(t);
  EXPECT_LT((w.shape.center - (Vec3(3.0, 0.5, -0.2) + expected * Vec3(0.1, 0, 0))).norm(), 1e-6);
  EXPECT_LT((w.shape.R_BodyShape - expected).norm(), 1e-6);
}

TEST(TargetFile, BadFilesNameTheField) {
  auto load = [](const std::string& name) { return [name] { loadTargetFile(kData + name); }; };
  expectInputError(load("target_unknown_key.yaml"), "colour", "unknown key");
  expectInputError(load("target_negative_size.yaml"), "box.size", "positive");
  expectInputError(load("target_zero_quaternion.yaml"), "pose.attitude_quaternion", "non-zero");
  expectInputError(load("target_wrong_format.yaml"), "format", "srw-target/1");
  expectInputError(load("target_missing_size.yaml"), "box.size", "missing");
  expectInputError(load("target_two_attitudes.yaml"), "pose", "one of");
  expectInputError(load("no_such_target.yaml"), "", "cannot open");
}

TEST(RobotFileGeometry, ABodyWithoutGeometryIsBadInput) {
  const Model model = loadRobotFile(kData + "missing_geometry.yaml");
  expectInputError([&] { CollisionModel cm(model); }, "arms[0].links[2].collision", "no collision geometry");
  CollisionModelOptions lenient;
  lenient.require_geometry_on_every_body = false;
  const CollisionModel cm(model, {}, lenient);
  EXPECT_EQ(cm.objects().size(), 4u);  // base box + three link capsules
}

TEST(TrajectoryCsv, ReadsTheControlLibrarysFormat) {
  const Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  const ConfigurationSamples s =
      loadTrajectoryCsv(model, kData + "trajectory_control_format.csv", neutralConfiguration(model));
  ASSERT_EQ(s.time.size(), 5u);
  EXPECT_DOUBLE_EQ(s.time[4], 2.0);
  // Base attitude from base_roll/pitch/yaw = [2, 3, 2] deg.
  const Mat3 R = baseRotation(s.q[0]);
  const Mat3 expected = (Eigen::AngleAxisd(2 * kDegree, Vec3::UnitZ()) * Eigen::AngleAxisd(3 * kDegree, Vec3::UnitY()) *
                         Eigen::AngleAxisd(2 * kDegree, Vec3::UnitX()))
                            .toRotationMatrix();
  EXPECT_LT((R - expected).norm(), 1e-12);
  EXPECT_NEAR(s.q[4][7], (-7.02 + 20.0) * kDegree, 1e-12);   // arm 1 joint 1 at the last sample
  EXPECT_NEAR(s.q[4][7 + 8], 155.24 * kDegree, 1e-12);       // arm 2 joint 2
}

TEST(TrajectoryCsv, DegreeColumnsAndIgnoredColumns) {
  const Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  VecX q_default = neutralConfiguration(model);
  q_default.head<3>() = Vec3(1, 2, 3);
  const ConfigurationSamples s = loadTrajectoryCsv(model, kData + "trajectory_sweep.csv", q_default);
  ASSERT_EQ(s.time.size(), 2u);
  EXPECT_NEAR(s.q[0][7], -60 * kDegree, 1e-15);
  EXPECT_NEAR(s.q[1][7], 50 * kDegree, 1e-15);
  EXPECT_EQ(s.q[1].head<3>(), Vec3(1, 2, 3));  // no base columns: the default's base
}

TEST(TrajectoryCsv, BadFilesNameTheLineAndColumn) {
  const Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  const VecX q = neutralConfiguration(model);
  auto load = [&](const std::string& name) { return [&, name] { loadTrajectoryCsv(model, kData + name, q); }; };
  expectInputError(load("csv_time_not_increasing.csv"), "line 5, column 'time'", "increase");
  expectInputError(load("csv_missing_joint.csv"), "header", "arm2/link3");
  expectInputError(load("csv_not_a_number.csv"), "line 4, column 'arm1/link5'", "finite number");
  expectInputError(load("csv_ragged_row.csv"), "line 4", "fields");
  expectInputError(load("csv_duplicate_column.csv"), "arm1/link1_deg", "duplicate");
  expectInputError(load("no_such.csv"), "", "cannot open");
}

}  // namespace
}  // namespace srw
