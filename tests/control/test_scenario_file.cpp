// Scenario files (srw-scenario/1), gains files, and the srexec command line:
// what the paper's scenario says, and bad input -> a clear error naming the
// file and field, exit code 2 and no output directory.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "control/control_coordinates.hpp"
#include "control/scenario.hpp"
#include "core/input_error.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"

namespace srw {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;
const std::string kData = SRW_TEST_DATA_DIR "/control/";

// The numbers of the paper's section 3, as the issue states them.
TEST(ScenarioFile, PaperScenarioIsThePapersSectionThree) {
  const LoadedScenario loaded = loadScenarioFile(SRW_DATA_DIR "/scenarios/paper.yaml");
  const Model& model = loaded.model;
  const Scenario& scenario = loaded.scenario;
  ASSERT_EQ(model.nj, 21);
  VecX theta(24);
  controlCoordinates(model, scenario.initial_state.q, theta);
  EXPECT_NEAR(theta[0], 2 * kDegree, 1e-12);
  EXPECT_NEAR(theta[1], 3 * kDegree, 1e-12);
  EXPECT_NEAR(theta[2], 2 * kDegree, 1e-12);
  const double stowed[7] = {-7.02, 155.24, -142.08, -13.15, -3.37, 0, 0};
  for (int arm = 0; arm < 3; ++arm)
    for (int j = 0; j < 7; ++j) EXPECT_NEAR(theta[3 + 7 * arm + j], stowed[j] * kDegree, 1e-12);
  EXPECT_EQ(scenario.initial_state.u, VecX::Zero(model.nv));
  EXPECT_FALSE(scenario.reference.isTrajectory());
  TrackingReference reference, scratch;
  scenario.reference.evaluate(3.0, reference, scratch);
  EXPECT_LT(reference.position.norm(), 1e-15);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(scenario.controller.limits.torque[i], 100.0);
  for (int j = 0; j < 21; ++j) EXPECT_EQ(scenario.controller.limits.torque[3 + j], 50.0);
  EXPECT_FALSE(scenario.controller.limits.hasRateLimits());
  EXPECT_EQ(scenario.controller.gains.Lambda, MatX::Identity(24, 24));  // the paper's law
  EXPECT_EQ(scenario.controller.model_kind, ControlModelKind::Paper);
  EXPECT_EQ(scenario.simulation.plant, PlantKind::FullNonlinear);
  EXPECT_GE(scenario.simulation.duration, 30.0);
  EXPECT_EQ(scenario.analysis.precision, 1e-9);
}

TEST(ScenarioFile, GainsFileRoundTrips) {
  const LoadedScenario loaded = loadScenarioFile(SRW_DATA_DIR "/scenarios/paper.yaml");
  const Model& model = loaded.model;
  TrackingGains gains = uniformGains(24, 1.0, 1.0);
  for (int i = 0; i < 24; ++i) gains.K(i, i) = 0.5 + 0.1 * i;
  const testing::TemporaryDirectory scratch("srw_gains_test");
  const std::string file = scratch.file("gains.yaml");
  std::ofstream(file) << formatGainsYaml(model, gains);
  const TrackingGains read = loadGainsFile(model, file).gains;
  EXPECT_EQ(read.K, gains.K);
  EXPECT_EQ(read.Lambda, gains.Lambda);
  // Full matrices too.
  gains.Lambda = gains.K;
  gains.K(0, 1) = gains.K(1, 0) = 0.1;
  gains.Lambda = gains.K;
  std::ofstream(file) << formatGainsYaml(model, gains);
  EXPECT_EQ(loadGainsFile(model, file).gains.K, gains.K);
  EXPECT_FALSE(loadGainsFile(model, file).shaping.has_value());
  // With the command shaping tuned alongside.
  CommandShaping shaping;
  shaping.enabled = true;
  shaping.torque_fraction = 0.1 + 1.0 / 3.0;
  shaping.intervals = 77;
  std::ofstream(file) << formatGainsYaml(model, gains, shaping);
  const GainsFile shaped = loadGainsFile(model, file);
  ASSERT_TRUE(shaped.shaping.has_value());
  EXPECT_TRUE(shaped.shaping->enabled);
  EXPECT_EQ(shaped.shaping->torque_fraction, shaping.torque_fraction);
  EXPECT_EQ(shaped.shaping->intervals, 77);
  std::filesystem::remove(file);
}

TEST(ScenarioFile, AGainsFileWithShapingSwitchesShapingOn) {
  const std::string file = kData + "gains_file_with_shaping.yaml";
  const LoadedScenario loaded = loadScenarioFile(file);
  const CommandShaping& shaping = loaded.scenario.controller.shaping;
  EXPECT_TRUE(shaping.enabled);
  EXPECT_EQ(shaping.torque_fraction, 0.7);
  EXPECT_EQ(shaping.intervals, 50);
  EXPECT_EQ(loaded.scenario.controller.gains.Lambda, 3.0 * MatX::Identity(24, 24));
  EXPECT_FALSE(loadScenarioFile(SRW_DATA_DIR "/scenarios/paper.yaml").scenario.controller.shaping.enabled);
}

struct BadScenario {
  const char* file;
  const char* field;
  const char* problem;
  const char* named = nullptr;  // the file the error names, when not `file`
};

const BadScenario kBadScenarios[] = {
    {"bad_missing_robot.yaml", "robot", "does not exist"},
    {"bad_negative_limit.yaml", "controller.torque_limits.joints", "must not be negative"},
    {"bad_zero_duration.yaml", "simulation.duration", "must be positive"},
    {"bad_period_not_multiple.yaml", "simulation.step", "whole number"},
    {"bad_unknown_key.yaml", "controller.perod", "unknown key"},
    {"bad_gains_not_positive.yaml", "controller.gains.K", "positive"},
    {"bad_trajectory_non_monotonic_time.yaml", "line 5, column 'time'", "strictly increasing", "non_monotonic_time.csv"},
    {"bad_trajectory_wrong_column_count.yaml", "line 4", "fields", "wrong_column_count.csv"},
    {"bad_shaping_fraction.yaml", "controller.shaping.torque_fraction", "(0, 1]"},
    {"bad_shaping_trajectory.yaml", "controller.shaping", "trajectory"},
    {"bad_shaping_twice.yaml", "controller.shaping", "differs from the shaping the gains file"},
    {"bad_shaping_rate_limits.yaml", "controller.shaping", "torque_rate_limits"},
    {"bad_shaping_absent_actuator.yaml", "controller.torque_limits", "base_torque_y has none"},
    {"bad_shaping_intervals.yaml", "controller.shaping.intervals", "[2, 100000]"},
    {"bad_shaping_free_base.yaml", "controller.shaping", "controlled base attitude"},
};

TEST(ScenarioFile, RejectsBadScenariosNamingFileAndField) {
  for (const BadScenario& bad : kBadScenarios) {
    try {
      loadScenarioFile(kData + bad.file);
      ADD_FAILURE() << bad.file << " was accepted";
    } catch (const InputError& error) {
      EXPECT_EQ(error.file(), kData + (bad.named ? bad.named : bad.file));
      EXPECT_NE(error.field().find(bad.field), std::string::npos) << bad.file << ": " << error.what();
      EXPECT_NE(error.problem().find(bad.problem), std::string::npos) << bad.file << ": " << error.what();
    }
  }
}

// srexec with its output and exit code (stdout and stderr together: the
// checks below look for words in either).
struct AppRun {
  int exit_code;
  std::string output;
};

AppRun srexec(const std::vector<std::string>& arguments) {
  const testing::TemporaryDirectory scratch("srexec_test_log");
  const testing::CommandResult r = testing::runCommand(SRW_APPS_DIR "/srexec", arguments, scratch.path());
  return {r.exit_code, r.out + r.err};
}

TEST(SrexecCli, BadScenariosExitTwoAndLeaveNoOutput) {
  const testing::TemporaryDirectory scratch("srexec_bad");
  const std::string parent = scratch.path();
  for (const BadScenario& bad : kBadScenarios) {
    const std::string out = parent + "/" + bad.file;
    const AppRun run = srexec({kData + bad.file, "--output", out});
    EXPECT_EQ(run.exit_code, 2) << bad.file << ": " << run.output;
    EXPECT_NE(run.output.find(bad.named ? bad.named : bad.file), std::string::npos) << run.output;  // names the file...
    EXPECT_NE(run.output.find(bad.field), std::string::npos) << run.output; // ... and the field
    EXPECT_FALSE(std::filesystem::exists(out)) << bad.file;
  }
  EXPECT_TRUE(std::filesystem::is_empty(parent));  // no staging directories left either
}

TEST(SrexecCli, WritesHistorySummaryAndPlots) {
  const testing::TemporaryDirectory scratch("srexec_short");
  const std::string out = scratch.file("run");
  const AppRun run = srexec({kData + "short_paper.yaml", "--output", out, "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(run.output.empty()) << run.output;  // --quiet
  for (const char* file : {"history.csv", "summary.json", "scenario.yaml"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + file)) << file;
  std::ifstream summary_file(out + "/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(summary_file);
  EXPECT_EQ(summary["status"], "completed");
  for (const char* key : {"max_final_error_rad", "settling_time_s", "peak_base_torque_Nm", "saturated_fraction",
                          "sign_changes", "wall_time_s", "real_time_factor", "momentum", "lyapunov", "coordinates",
                          "actuators"})
    EXPECT_TRUE(summary.contains(key)) << key;
  EXPECT_EQ(summary["coordinates"].size(), 24u);
  EXPECT_EQ(summary["settings"]["K"]["diagonal"], std::vector<double>(24, 1.5));
  EXPECT_EQ(summary["actuators"][0]["limit_Nm"], 100.0);
  EXPECT_LE(summary["peak_base_torque_Nm"].get<double>(), 100.0);
  // 1 s at 0.05 s sampling: header + 21 rows, every row as wide as the header.
  std::ifstream csv(out + "/history.csv");
  std::string line;
  std::vector<std::size_t> widths;
  while (std::getline(csv, line)) widths.push_back(std::count(line.begin(), line.end(), ','));
  ASSERT_EQ(widths.size(), 22u);
  for (std::size_t width : widths) EXPECT_EQ(width, widths.front());
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) {
    for (const char* plot : {"attitude.png", "arm1_joints_1_3_5.png", "base_torque.png", "arm1_joint_torques.png",
                             "lyapunov.png", "error_log.png"})
      EXPECT_GT(std::filesystem::file_size(out + "/" + plot), 1000u) << plot;
  }
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace srw
