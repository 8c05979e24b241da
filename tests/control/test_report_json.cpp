// Issue 11: the executor's JSON (srexec's and srtune's summary.json, the
// capture run's summary.json) reaches the file only through the guarded
// writer (core/output_file.hpp): a NaN or infinity in a figure is refused
// with the file and the field named, nothing is written, while a figure
// that does not apply is the report's own `null`.
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "control/capture_scenario.hpp"
#include "control/execution_report.hpp"
#include "control/scenario.hpp"
#include "core/output_file.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"

namespace srw {
namespace {

namespace fs = std::filesystem;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The message of the NonFiniteOutput `write` throws ("" when it does not).
template <typename Write>
std::string refusal(Write write) {
  try {
    write();
  } catch (const NonFiniteOutput& e) {
    return e.what();
  }
  return "";
}

TEST(ReportJson, ExecutionSummaryRefusesANonFiniteFigureNamingIt) {
  const LoadedScenario loaded = loadScenarioFile(SRW_DATA_DIR "/scenarios/paper.yaml");
  const testing::TemporaryDirectory dir("report_json");
  const std::string file = (fs::path(dir.path()) / "summary.json").string();
  SimulationResult result;
  result.tracking.settling_time = std::nan("");  // never settled: the summary's own null
  writeJsonAtomically(file, summaryJson(loaded.model, loaded.scenario, result));
  const nlohmann::json written = nlohmann::json::parse(testing::readFile(file));
  EXPECT_TRUE(written["settling_time_s"].is_null());
  EXPECT_EQ(written["lyapunov"]["V_initial"], 0.0);

  result.lyapunov.initial_value = kInfinity;  // e.g. a rate of 1e300 in a trajectory knot
  const std::string message =
      refusal([&] { writeJsonAtomically(file, summaryJson(loaded.model, loaded.scenario, result)); });
  EXPECT_NE(message.find("summary.json: lyapunov.V_initial is inf"), std::string::npos) << message;
  EXPECT_EQ(nlohmann::json::parse(testing::readFile(file)), written);  // the earlier file, untouched

  result.lyapunov.initial_value = 0.0;
  result.cost.wall_time = std::nan("");
  EXPECT_NE(refusal([&] { writeJsonAtomically(file, summaryJson(loaded.model, loaded.scenario, result)); })
                .find("wall_time_s"),
            std::string::npos);
}

TEST(ReportJson, CaptureSummaryRefusesANonFiniteFigureNamingIt) {
  const testing::TemporaryDirectory dir("capture_json");
  const std::string file = (fs::path(dir.path()) / "summary.json").string();
  CaptureScenario scenario;
  CaptureDetumbleResult result;
  EXPECT_NO_THROW(writeJsonAtomically(file, captureSummaryJson(scenario, result, 3)));
  result.capture.energy_lost = -kInfinity;
  const std::string message = refusal([&] { writeJsonAtomically(file, captureSummaryJson(scenario, result, 3)); });
  EXPECT_NE(message.find("summary.json: capture.energy_lost_J is -inf"), std::string::npos) << message;
}

}  // namespace
}  // namespace srw
