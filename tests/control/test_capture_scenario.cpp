// Capture scenario files (srw-capture-scenario/1) and srexec running one:
// bad input is an error naming the file and the field (exit 2, no output);
// a run writes history, summary and plots with the phases in them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "control/capture_scenario.hpp"
#include "core/input_error.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"

namespace srw {
namespace {

const std::string kShort = SRW_TEST_DATA_DIR "/control/short_capture.yaml";

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The short scenario with one line replaced (`from` must occur in it).
std::string variant(const testing::TemporaryDirectory& dir, const std::string& name, const std::string& from,
                    const std::string& to) {
  std::string text = readAll(kShort);
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  // Paths stay relative to the original's directory.
  const std::string data = SRW_DATA_DIR;
  for (const char* key : {"robot: ", "target: "}) {
    const std::size_t k = text.find(key);
    const std::size_t end = text.find('\n', k);
    const std::string value = text.substr(k + std::string(key).size(), end - k - std::string(key).size());
    text.replace(k, end - k, std::string(key) + data + "/" + value.substr(value.find("data/") + 5));
  }
  const std::string file = dir.file(name);
  std::ofstream(file) << text;
  return file;
}

struct Bad {
  const char* name;
  const char* from;
  const char* to;
  const char* field;
};

const Bad kBad[] = {
    {"no_detumble.yaml", "  detumble:\n    duration: 5", "  detumbling:\n    duration: 5", "phases"},
    {"no_capture.yaml", "  capture: {", "  grasp: {", "phases"},
    {"bad_period.yaml", "    duration: 5", "    duration: 5\n    period: -0.01", "phases.detumble.period"},
    {"interval.yaml", "    output_interval: 0.1", "    output_interval: 0.001", "phases.detumble.output_interval"},
    {"moving.yaml", "  joints: {unit: deg,", "  joints: {unit: deg, all_arms_rates: [0, 0, 1, 0, 0, 0, 0],",
     "initial_state"},
    {"tolerance.yaml", "position_tolerance: 0.01", "position_tolerance: 0", "phases.capture.position_tolerance"},
};

TEST(CaptureScenarioFile, ShortScenarioReadsItsPhases) {
  const LoadedCaptureScenario loaded = loadCaptureScenarioFile(kShort);
  EXPECT_EQ(loaded.scenario.name, "short_capture");
  EXPECT_DOUBLE_EQ(loaded.scenario.drift_duration, 0.5);
  EXPECT_DOUBLE_EQ(loaded.scenario.settings.duration, 5.0);
  EXPECT_DOUBLE_EQ(loaded.scenario.settings.rate_tolerance, 0.05);
  EXPECT_NEAR(loaded.scenario.settings.capture_rotation_tolerance, M_PI / 180.0, 1e-15);
  EXPECT_EQ(scenarioFormat(kShort), "srw-capture-scenario/1");
}

TEST(CaptureScenarioFile, RejectsBadScenariosNamingFileAndField) {
  const testing::TemporaryDirectory dir("capture_bad");
  for (const Bad& bad : kBad) {
    const std::string file = variant(dir, bad.name, bad.from, bad.to);
    try {
      loadCaptureScenarioFile(file);
      ADD_FAILURE() << bad.name << " was accepted";
    } catch (const InputError& error) {
      EXPECT_EQ(error.file(), file);
      EXPECT_NE(error.field().find(bad.field), std::string::npos) << bad.name << ": " << error.what();
    }
  }
}

testing::CommandResult srexec(const std::vector<std::string>& arguments) {
  const testing::TemporaryDirectory scratch("srexec_capture_log");
  return testing::runCommand(SRW_APPS_DIR "/srexec", arguments, scratch.path());
}

TEST(SrexecCaptureCli, BadScenarioExitsTwoAndLeavesNoOutput) {
  const testing::TemporaryDirectory dir("srexec_capture_bad");
  const std::string file = variant(dir, "no_detumble.yaml", kBad[0].from, kBad[0].to);
  const std::string out = dir.file("out");
  const testing::CommandResult run = srexec({file, "--output", out});
  EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
  EXPECT_NE(run.err.find("phases"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(SrexecCaptureCli, WritesPhasesHistorySummaryAndPlots) {
  const testing::TemporaryDirectory dir("srexec_capture");
  const std::string out = dir.file("run");
  const testing::CommandResult run = srexec({kShort, "--output", out, "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  std::ifstream summary_file(out + "/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(summary_file);
  EXPECT_EQ(summary["status"], "detumbled");
  EXPECT_TRUE(summary["detumble"]["limits_respected"].get<bool>());
  EXPECT_GT(summary["capture"]["energy_lost_J"].get<double>(), 0.0);
  EXPECT_LT(summary["capture"]["linear_momentum_change_kg_m_s"].get<double>(), 1e-10);
  EXPECT_EQ(summary["capture"]["impulse_force_N_s"].size(), 3u);
  EXPECT_LT(summary["detumble"]["max_position_drift_m"].get<double>(), 1e-9);
  // Drift rows (phase 0) then detumble rows (phase 2), all as wide as the header.
  std::ifstream csv(out + "/history.csv");
  std::string line;
  std::getline(csv, line);
  const auto width = std::count(line.begin(), line.end(), ',');
  int drift = 0, detumble = 0;
  while (std::getline(csv, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), width);
    const std::string phase = line.substr(line.find(',') + 1, 1);
    (phase == "0" ? drift : detumble)++;
  }
  EXPECT_EQ(drift, 5);      // 0, 0.1, .., 0.4 s
  EXPECT_EQ(detumble, 51);  // 0 .. 5 s every 0.1 s
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) {
    for (const char* plot : {"target_rate.png", "base_attitude.png", "internal_force.png", "momentum_balance.png"})
      EXPECT_GT(std::filesystem::file_size(out + "/" + plot), 1000u) << plot;
  }
}

}  // namespace
}  // namespace srw
