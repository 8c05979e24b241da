// srtune run as a user would: the end-to-end tuning of the paper scenario
// with Lambda and the command shaping free (gains srexec reads as they are, the report against the
// physical limit, the plots), and bad input (inverted or non-positive
// bounds, an unknown algorithm, a manoeuvre that cannot settle within the
// scenario's duration): a clear message, a non-zero exit code, no gains file.
// Needs the srtune and srexec targets built.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "control/execution_report.hpp"
#include "control/scenario.hpp"
#include "tests/support/expect_documented.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"
#include "tests/support/wall_time.hpp"

namespace srw {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kSrtune = SRW_APPS_DIR "/srtune";
const std::string kSrexec = SRW_APPS_DIR "/srexec";
const std::string kPaper = SRW_DATA_DIR "/scenarios/paper.yaml";

using testing::readFile;
using RunResult = testing::CommandResult;

class SrtuneCli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(kSrtune)) << kSrtune << " is not built (build the srtune target first)";
  }

  RunResult run(const std::string& program, const std::vector<std::string>& arguments) {
    return testing::runCommand(program, arguments, directory_);
  }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path path = directory_ / name;
    std::ofstream(path) << text;
    return path.string();
  }

  // The paper scenario with another duration (robot path made absolute).
  std::string paperWithDuration(double duration) {
    std::string text = readFile(kPaper);
    const std::string robot = "robot: ../robots/he2013.yaml";
    text.replace(text.find(robot), robot.size(), "robot: " + std::string(SRW_DATA_DIR) + "/robots/he2013.yaml");
    const std::string key = "duration: 40";
    text.replace(text.find(key), key.size(), "duration: " + std::to_string(duration));
    return write("scenario.yaml", text);
  }

  // Bad input: exit 2, the message names the field, nothing written.
  void expectBadInput(const std::vector<std::string>& arguments, const std::string& words) {
    const std::string output = (directory_ / "out").string();
    std::vector<std::string> all = arguments;
    all.insert(all.end(), {"--output", output, "--quiet"});
    const RunResult r = run(kSrtune, all);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(output));
  }

  // Removed with the fixture, whatever the test's outcome.
  const testing::TemporaryDirectory scratch_{"srw_srtune"};
  const fs::path directory_ = scratch_.path();
};

TEST_F(SrtuneCli, ShapedTuningSettlesWithinTheIssuesRatioOfThePhysicalLimitAndSrexecReadsTheGains) {
  // The shipped tuning (K, Lambda and the command shaping's torque fraction)
  // with a budget that keeps the test short.
  std::string tuning = readFile(SRW_DATA_DIR "/tuning/paper_shaped.yaml");
  // (an evaluation budget, so the run repeats: the clock must not bind even
  // on a loaded machine).
  tuning.replace(tuning.find("max_evaluations: 1600"), 21,
                 "max_evaluations: " + std::to_string(documented::kSrtuneTestBudget));
  tuning.replace(tuning.find("max_wall_time: 600"), 18,
                 "max_wall_time: " + std::to_string(static_cast<int>(testing::wallTimeBudget(900.0))));
  const std::string tuning_file = write("tuning.yaml", tuning);
  const fs::path output = directory_ / "tuned";
  const RunResult r = run(kSrtune, {kPaper, "--tuning", tuning_file, "--output", output.string(), "--seed", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;

  // Every output, the executor's plots included.
  for (const char* name : {"gains.yaml", "report.json", "convergence.csv", "convergence.png", "history.csv", "summary.json"})
    EXPECT_TRUE(fs::exists(output / name)) << name;
  const LoadedScenario paper = loadScenarioFile(kPaper);
  for (const PlotFile& plot : plotFiles(paper.model)) EXPECT_TRUE(fs::exists(output / plot.name)) << plot.name;

  const json report = json::parse(readFile(output / "report.json"));
  EXPECT_EQ(report["status"], "tuned");
  EXPECT_EQ(report["settings"]["seed"], 3);
  const double initial = report["initial"]["settling_time_s"], tuned = report["tuned"]["settling_time_s"];
  EXPECT_LT(tuned, initial);
  EXPECT_TRUE(report["tuned"]["converged"].get<bool>());
  EXPECT_LT(report["tuned"]["max_final_error_rad"].get<double>(), 1e-9);
  EXPECT_TRUE(report["tuned"]["limits_respected"].get<bool>());
  EXPECT_LE(report["tuned"]["peak_torque_base_Nm"].get<double>(), 100.0);
  EXPECT_LE(report["tuned"]["peak_torque_joints_Nm"].get<double>(), 50.0);
  EXPECT_GT(report["search"]["evaluations"].get<int>(), 0);
  EXPECT_GT(report["search"]["evaluations_per_second"].get<double>(), 0.0);
  EXPECT_TRUE(report["budget_limited"].is_boolean());
  // Against the physical limit: the issue's requirement (1.5; goal 1.3) holds
  // with this budget against both figures, the per-axis one (its largest entry
  // is a joint's estimate) and the base axes' angular-momentum bound, which no
  // manoeuvre along such a path can beat.
  const double bound = report["bound"]["per_axis"]["time_s"], ratio = report["bound"]["tuned_over_per_axis_bound"];
  EXPECT_NEAR(ratio, tuned / bound, 1e-12);
  EXPECT_GE(ratio, 1.0);
  EXPECT_LE(ratio, 1.5);
  const double base_bound = report["bound"]["per_axis"]["base_axes_time_s"];
  const double base_ratio = report["bound"]["tuned_over_base_axes_bound"];
  EXPECT_NEAR(base_ratio, tuned / base_bound, 1e-12);
  EXPECT_GE(base_ratio, 1.0);
  EXPECT_LE(base_ratio, 1.5);
  RecordProperty("tuned_over_base_axes_bound", std::to_string(base_ratio));
  EXPECT_LE(report["tuned"]["sign_changes_max_per_actuator"].get<int>(), 8);
  const json& shaping = report["tuned"]["shaping"];
  ASSERT_TRUE(shaping.is_object()) << shaping;
  EXPECT_GE(shaping["torque_fraction"].get<double>(), 0.5);
  EXPECT_LE(shaping["torque_fraction"].get<double>(), 1.0);
  // The coordinates enter the band near the command's end (its last 1e-3 rad
  // take a few tens of ms), not seconds after it.
  EXPECT_NEAR(shaping["command_duration_s"].get<double>(), tuned, 0.5);
  RecordProperty("tuned_settling_time_s", std::to_string(tuned));
  RecordProperty("per_axis_bound_s", std::to_string(bound));
  RecordProperty("tuned_over_bound", std::to_string(ratio));
  RecordProperty("evaluations", std::to_string(report["search"]["evaluations"].get<int>()));
  RecordProperty("search_wall_time_s", std::to_string(report["search"]["search_wall_time_s"].get<double>()));
  // The figures control/tuning/README.md quotes for this run (a seed and an
  // evaluation budget repeat it exactly). They imply what the ratio checks
  // above only bound: faster than the gains alone (6.5 s) and than the
  // paper law's best scalar K (8.3 s).
  EXPECT_EQ(report["search"]["evaluations"].get<int>(), documented::kSrtuneTestEvaluations);
  EXPECT_TRUE(documented::sameTime(initial, documented::kPaperSettling_s));
  EXPECT_TRUE(documented::sameTime(tuned, documented::kSrtuneTestSettling_s));
  EXPECT_TRUE(documented::sameRelative(ratio, documented::kSrtuneTestOverPerAxis));
  EXPECT_TRUE(documented::sameRelative(base_ratio, documented::kSrtuneTestOverBaseAxes));
  EXPECT_TRUE(documented::sameTime(bound, documented::kPerAxisFigure_s));
  EXPECT_TRUE(documented::sameTime(base_bound, documented::kBaseAxesBound_s));

  // srexec reads the gains file as it is, and finds the same settling time.
  ASSERT_TRUE(fs::exists(kSrexec));
  std::string scenario = readFile(kPaper);
  scenario.replace(scenario.find("robot: ../robots/he2013.yaml"), 28, "robot: " + std::string(SRW_DATA_DIR) + "/robots/he2013.yaml");
  const std::size_t gains_start = scenario.find("  gains:\n"), gains_end = scenario.find("  control_model:");
  scenario.replace(gains_start, gains_end - gains_start, "  gains: {file: " + (output / "gains.yaml").string() + "}\n");
  const std::string tuned_scenario = write("tuned_scenario.yaml", scenario);
  const fs::path executed = directory_ / "executed";
  const RunResult e = run(kSrexec, {tuned_scenario, "--output", executed.string(), "--quiet"});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const json summary = json::parse(readFile(executed / "summary.json"));
  EXPECT_EQ(summary["settling_time_s"].get<double>(), tuned);
  EXPECT_TRUE(summary["converged"].get<bool>());
  EXPECT_EQ(summary["settings"]["shaping"]["torque_fraction"].get<double>(), shaping["torque_fraction"].get<double>());
}

TEST_F(SrtuneCli, InvertedOrNonPositiveBoundsAreBadInput) {
  expectBadInput({kPaper, "--tuning", write("t.yaml", "bounds: {K: [4, 2]}\n")}, "bounds.K: lower bound must be below");
  expectBadInput({kPaper, "--tuning", write("t.yaml", "bounds: {K: [0, 2]}\n")}, "bounds.K: bounds must be positive");
  expectBadInput({kPaper, "--tuning", write("t.yaml", "parameters: {Lambda: grouped}\nbounds: {Lambda: [-2, 2]}\n")},
                 "bounds.Lambda");
}

TEST_F(SrtuneCli, AnUnknownAlgorithmIsBadInput) {
  expectBadInput({kPaper, "--tuning", write("t.yaml", "search: {local: LN_NEWUOA_FAST}\n")},
                 "search.local: unknown algorithm 'LN_NEWUOA_FAST'");
  expectBadInput({kPaper, "--tuning", write("t.yaml", "search: {global: direct}\n")}, "search.global");
}

TEST_F(SrtuneCli, TuningTheShapingOfAScenarioThatCannotBeShapedIsRefusedBeforeTheSearch) {
  // A free-floating base has no base actuator: no straight-line command can be
  // shaped to its limits. Refused at once, naming the tuning file and key, in
  // the robust mode too (several cases run in parallel there).
  const std::string tuning = write("t.yaml", "parameters: {shaping: tuned}\n");
  expectBadInput({SRW_DATA_DIR "/scenarios/free_floating.yaml", "--tuning", tuning}, "parameters.shaping");
  expectBadInput({SRW_DATA_DIR "/scenarios/free_floating.yaml", "--tuning", tuning}, tuning);
  const std::string robust =
      write("r.yaml", "parameters: {shaping: tuned}\nrobust: {dispersion: {count: 3, seed: 2}}\n");
  expectBadInput({SRW_DATA_DIR "/scenarios/free_floating.yaml", "--tuning", robust}, "cannot be shaped");
}

TEST_F(SrtuneCli, TheScenariosTuningSectionIsUsedWithoutATuningFile) {
  // The paper scenario with a tuning section: srexec ignores it, srtune uses it.
  std::string text = readFile(paperWithDuration(40.0));
  const std::string scenario = write("with_section.yaml", text + "tuning:\n  parameters: {K: uniform}\n"
                                                                 "  search: {global: none, local: LN_BOBYQA, max_evaluations: 6}\n");
  const fs::path output = directory_ / "from_section";
  const RunResult r = run(kSrtune, {scenario, "--output", output.string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json report = json::parse(readFile(output / "report.json"));
  EXPECT_EQ(report["settings"]["K"], "uniform");
  EXPECT_EQ(report["settings"]["max_evaluations"], 6);
  EXPECT_LE(report["search"]["evaluations"].get<int>(), 6);
  const RunResult e = run(kSrexec, {scenario, "--output", (directory_ / "executed").string(), "--quiet"});
  EXPECT_EQ(e.exit_code, 0) << e.err;
  // A bad section names the scenario file and the field under `tuning`.
  const std::string bad = write("bad_section.yaml", text + "tuning:\n  bounds: {K: [3, 1]}\n");
  expectBadInput({bad}, "tuning.bounds.K");
  expectBadInput({bad}, bad);
}

TEST_F(SrtuneCli, AManoeuvreTheLimitsCannotSettleWithinTheDurationIsRefused) {
  // 3 s: below the per-axis bound (about 3.5 s): refused before any search.
  expectBadInput({paperWithDuration(3.0)}, "simulation.duration: the manoeuvre cannot settle within the duration");
}

TEST_F(SrtuneCli, GainsThatCannotSettleWithinTheDurationEndWithAStatusAndNoGainsFile) {
  // 4.5 s: above the bound, but no gains of this law settle that fast.
  const std::string tuning = write("t.yaml", "search: {global: none, local: LN_BOBYQA, max_evaluations: 8}\n");
  const fs::path output = directory_ / "out";
  const RunResult r = run(kSrtune, {paperWithDuration(4.5), "--tuning", tuning, "--output", output.string(), "--quiet"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("do not settle"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no gains file written"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(output / "gains.yaml"));
  ASSERT_TRUE(fs::exists(output / "report.json"));
  EXPECT_EQ(json::parse(readFile(output / "report.json"))["status"], "not_settled");
}

TEST_F(SrtuneCli, AProjectedCostBeyondTheBudgetIsRefusedWithTheFigureUnlessAllowed) {
  // 20000 evaluations of the paper scenario (40 s at 5 ms: 8000 steps, the
  // whole duration counted for the auto horizon) and its two full runs:
  // 20002 x 8000 = 1.6e8 steps, beyond srtune's budget of 1e8.
  const std::string tuning =
      write("long.yaml", "search: {global: none, local: LN_BOBYQA, max_evaluations: 20000, max_wall_time: 1}\n");
  expectBadInput({paperWithDuration(40.0), "--tuning", tuning},
                 "search.max_evaluations: the tuning needs up to 1.6e+08 integration steps (1 case x (2 full runs of "
                 "8e+03 steps + 20000 evaluations x 8e+03 steps))");
  expectBadInput({paperWithDuration(40.0), "--tuning", tuning}, "--allow-long-run");
  // Allowed, the same settings run; the 1 s wall-time budget keeps it cheap.
  const fs::path output = directory_ / "allowed";
  const RunResult r =
      run(kSrtune, {paperWithDuration(40.0), "--tuning", tuning, "--output", output.string(), "--quiet", "--allow-long-run"});
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
  ASSERT_TRUE(fs::exists(output / "report.json")) << r.err;
  const json report = json::parse(readFile(output / "report.json"));
  EXPECT_EQ(report["settings"]["max_evaluations"], 20000);
  EXPECT_TRUE(report["budget_limited"].get<bool>());
  EXPECT_LT(report["search"]["evaluations"].get<int>(), 20000);
}

TEST_F(SrtuneCli, UsageErrorsExitWithTwo) {
  EXPECT_EQ(run(kSrtune, {kPaper}).exit_code, 2);  // --output missing
  EXPECT_EQ(run(kSrtune, {kPaper, "--output", (directory_ / "o").string(), "--seed", "x"}).exit_code, 2);
  EXPECT_EQ(run(kSrtune, {"--help"}).exit_code, 0);
  const RunResult missing = run(kSrtune, {SRW_DATA_DIR "/scenarios/no_such.yaml", "--output", (directory_ / "o").string()});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_FALSE(fs::exists(directory_ / "o"));
}

}  // namespace
}  // namespace srw
