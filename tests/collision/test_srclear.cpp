// The srclear tool end to end: exit codes (0 clear, 1 collision or margin
// violation, 2 bad input), the JSON report, and the continuous check between
// trajectory samples.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"

namespace {

const std::string kRobot = SRW_DATA_DIR "/robots/he2013.yaml";
const std::string kStowed = SRW_DATA_DIR "/states/paper_initial.yaml";
const std::string kTarget = SRW_DATA_DIR "/targets/reference.yaml";
const std::string kData = SRW_TEST_DATA_DIR "/collision/";

using Outcome = srw::testing::CommandResult;

Outcome srclear(const std::vector<std::string>& arguments) {
  const srw::testing::TemporaryDirectory scratch("srclear_test");
  return srw::testing::runCommand(SRW_APPS_DIR "/srclear", arguments, scratch.path());
}

TEST(Srclear, StowedPostureWithTheTargetIsClear) {
  const Outcome run = srclear({kRobot, "--state", kStowed, "--target", kTarget});
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  for (const char* word : {"arm-arm", "arm-self", "arm-base", "arm-world", "base-world", "overall", "clear"})
    EXPECT_NE(run.out.find(word), std::string::npos) << word << "\n" << run.out;
}

TEST(Srclear, JsonReportAndAMarginAboveTheClearance) {
  const Outcome run = srclear({kRobot, "--state", kStowed, "--target", kTarget, "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json report = nlohmann::json::parse(run.out);
  EXPECT_TRUE(report["clear"].get<bool>());
  EXPECT_EQ(report["checked_pairs"].get<int>(), 223);
  const double minimum = report["minimum"]["distance_m"].get<double>();
  EXPECT_GT(minimum, 0.0);
  for (const char* category : {"arm-arm", "arm-self", "arm-base", "arm-world", "base-world"})
    EXPECT_GE(report["categories"][category]["distance_m"].get<double>(), minimum) << category;
  EXPECT_EQ(report["categories"]["arm-world"]["pair"][1].get<std::string>(), "target");
  // A margin above the minimum is violated: exit 1.
  const Outcome strict =
      srclear({kRobot, "--state", kStowed, "--target", kTarget, "--margin", std::to_string(minimum + 0.01)});
  EXPECT_EQ(strict.exit_code, 1) << strict.out;
  EXPECT_NE(strict.out.find("VIOLATION"), std::string::npos);
}

TEST(Srclear, CollisionBetweenTwoClearSamplesIsFound) {
  const Outcome run = srclear(
      {kRobot, "--trajectory", kData + "trajectory_sweep.csv", "--target", kData + "target_in_sweep.yaml", "--json"});
  ASSERT_EQ(run.exit_code, 1) << run.out << run.err;
  const nlohmann::json report = nlohmann::json::parse(run.out);
  EXPECT_FALSE(report["clear"].get<bool>());
  // Both samples are clear of the obstacle ...
  EXPECT_GT(report["categories"]["arm-world"]["distance_m"].get<double>(), 0.0);
  // ... the motion between them is not.
  EXPECT_TRUE(report["violation"]["between_samples"].get<bool>());
  const double t = report["violation"]["time_s"].get<double>();
  EXPECT_GT(t, 0.0);
  EXPECT_LT(t, 2.0);
  EXPECT_EQ(report["violation"]["pair"][1].get<std::string>(), "obstacle");
}

TEST(Srclear, ControlFormatTrajectoryWithTheStateGivingTheBase) {
  const Outcome run = srclear(
      {kRobot, "--trajectory", kData + "trajectory_control_format.csv", "--state", kStowed, "--target", kTarget});
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("5 samples"), std::string::npos) << run.out;
}

TEST(Srclear, AllowedPairsAreNotChecked) {
  // The sweep is free once its obstacle may touch arm 1's boom.
  const Outcome run = srclear({kRobot, "--trajectory", kData + "trajectory_sweep.csv", "--target",
                               kData + "target_in_sweep.yaml", "--allow", "arm1/link2:obstacle", "--allow",
                               "arm1/link3:obstacle"});
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
}

TEST(Srclear, BadInputExitsWithTwoAndSaysWhy) {
  struct Case {
    std::vector<std::string> arguments;
    std::string words;
  };
  const std::vector<Case> cases = {
      {{SRW_TEST_DATA_DIR "/robots/bad/unknown_collision_shape.yaml", "--state", kStowed}, "unknown shape"},
      {{SRW_TEST_DATA_DIR "/robots/bad/negative_capsule_radius.yaml", "--state", kStowed}, "positive"},
      {{kData + "missing_geometry.yaml", "--state", kStowed}, "no collision geometry"},
      {{kRobot, "--state", kStowed, "--target", kData + "target_negative_size.yaml"}, "box.size"},
      {{kRobot, "--state", kStowed, "--target", kData + "target_unknown_key.yaml"}, "colour"},
      {{kRobot, "--trajectory", kData + "csv_time_not_increasing.csv"}, "increase"},
      {{kRobot, "--trajectory", kData + "csv_missing_joint.csv"}, "arm2/link3"},
      {{kRobot, "--state", "/no/such/state.yaml"}, "cannot open"},
      {{kRobot}, "--state or --trajectory"},
      {{kRobot, "--state", kStowed, "--margin", "-1"}, "margin"},
      {{kRobot, "--state", kStowed, "--allow", "arm1/link7"}, "NAME:NAME"},
      {{kRobot, "--state", kStowed, "--allow", "arm1/link9:target"}, "arm1/link9"},
      {{kRobot, "--state", kStowed, "--no-such-option"}, "no-such-option"},
  };
  for (const Case& c : cases) {
    const Outcome run = srclear(c.arguments);
    EXPECT_EQ(run.exit_code, 2) << c.arguments.front() << " ... " << c.words << "\n" << run.out << run.err;
    EXPECT_NE(run.err.find(c.words), std::string::npos) << c.words << "\n" << run.err;
    EXPECT_TRUE(run.out.empty() || run.out.find("clear") == std::string::npos) << run.out;
  }
}

}  // namespace
