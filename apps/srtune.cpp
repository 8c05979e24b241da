// srtune: tune the tracking law's gains for the shortest settling time of a
// closed-loop scenario under its torque limits (NLopt on the executor's
// engine), compare with the physical limit, and write the gains srexec reads.
// See --help.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <optional>
#include <unistd.h>

#include "apps/support/app_main.hpp"
#include "apps/support/gnuplot.hpp"
#include "control/execution_report.hpp"
#include "control/scenario.hpp"
#include "control/tuning/gain_tuner.hpp"
#include "control/tuning/settling_bound.hpp"
#include "control/tuning/time_optimal.hpp"
#include "control/tuning/tuning_report.hpp"
#include "control/tuning/tuning_settings.hpp"
#include "core/input_error.hpp"
#include "core/output_file.hpp"

namespace {

using namespace srw;

// A progress bar on a terminal (stderr), redrawn at most five times a second.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled && isatty(fileno(stderr))) {}
  void update(const TuningProgress& p) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (shown_ && std::chrono::duration<double>(now - last_).count() < 0.2) return;
    last_ = now;
    shown_ = true;
    const double fraction = std::min(1.0, std::max(static_cast<double>(p.evaluations) / p.max_evaluations,
                                                   p.elapsed / p.max_wall_time));
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    char best[32] = "-";
    if (!std::isnan(p.best_settling_time)) std::snprintf(best, sizeof best, "%.3f s", p.best_settling_time);
    std::fprintf(stderr, "\rsrtune: [%.*s%*s] %4d/%d evaluations, %5.1f/%.0f s, best settling %s   ", filled,
                 "##############################", kWidth - filled, "", p.evaluations, p.max_evaluations, p.elapsed,
                 p.max_wall_time, best);
  }
  void finish() {
    if (shown_) std::fprintf(stderr, "\n");
    shown_ = false;
  }

 private:
  bool enabled_, shown_ = false;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// Integration steps a tuning may take without --allow-long-run (projected by
// projectedTuningCost, an upper bound): the tuner's runs reach ~5e4 steps/s
// on two threads (control/tuning/README.md: 39 evaluations/s of 1480 steps
// for paper_shaped.yaml), so up to half an hour, about ten minutes with the
// auto horizon (a third of the paper's duration); 8 x the largest file of
// data/tuning (paper_shaped.yaml on paper.yaml: 1.3e7), 10 x the defaults
// (1200 evaluations: 9.6e6).
constexpr double kTuningStepBudget = 1e8;

int tune(const std::string& scenario_file, const std::string& tuning_file, const std::string& output_dir,
         std::optional<unsigned> seed, bool quiet, bool force, bool allow_long_run) {
  checkOutputDirectory(output_dir, force);
  const LoadedScenario loaded = loadScenarioFile(scenario_file);
  const Model& model = loaded.model;
  // --tuning, else the scenario's own `tuning:` section, else the defaults.
  const std::optional<TuningSettings> section = loadScenarioTuningSection(model, scenario_file);
  if (section && !tuning_file.empty() && !quiet)
    std::fprintf(stderr, "srtune: %s replaces the tuning section of %s\n", tuning_file.c_str(), scenario_file.c_str());
  TuningSettings settings = !tuning_file.empty() ? loadTuningFile(model, tuning_file) : section.value_or(TuningSettings{});
  const std::string settings_file = !tuning_file.empty() || !section ? tuning_file : scenario_file;
  if (seed) settings.seed = *seed;
  validateTuningSettings(model, settings);
  try {
    checkTuningProblem(model, loaded.scenario, settings);
  } catch (const InputError& error) {
    throw error.inFile(settings_file.empty() ? scenario_file : settings_file,
                       settings_file == scenario_file ? "tuning." : "");
  }
  const ProjectedTuningCost cost = projectedTuningCost(loaded.scenario, settings);
  if (cost.total_steps > kTuningStepBudget && !allow_long_run) {
    char problem[480];
    std::snprintf(problem, sizeof problem,
                  "the tuning needs up to %.3g integration steps (%d case%s x (2 full runs of %.3g steps + %.0f "
                  "evaluations x %.3g steps)), more than the budget of %.0e (up to half an hour of wall time; "
                  "search.max_wall_time %g s may stop the search, not the full runs). Give --allow-long-run to run it "
                  "anyway",
                  cost.total_steps, cost.cases, cost.cases == 1 ? "" : "s", cost.full_run_steps, cost.evaluations,
                  cost.evaluation_steps, kTuningStepBudget, settings.max_wall_time);
    // Named where the cost comes from: an evaluation limit above the default,
    // else the robust cases, else the scenario's duration and step.
    const std::string prefix = settings_file == scenario_file ? "tuning." : "";
    if (cost.evaluations > TuningSettings{}.max_evaluations)
      throw InputError(settings_file, prefix + "search.max_evaluations", problem);
    if (cost.cases > 1) throw InputError(settings_file, prefix + "robust", problem);
    throw InputError(scenario_file, "simulation.duration", problem);
  }
  Scenario scenario = loaded.scenario;
  if (settings.settling_band) scenario.analysis.settling_band = *settings.settling_band;
  if (settings.precision) scenario.analysis.precision = *settings.precision;

  // A manoeuvre the torque limits cannot settle within the duration is bad
  // input: say so before spending a minute on it.
  TuningBounds bounds;
  bounds.per_axis = perAxisSettlingBound(model, scenario);
  if (bounds.per_axis.available && !(bounds.per_axis.time < scenario.simulation.duration)) {
    char problem[256];
    std::snprintf(problem, sizeof problem,
                  "the manoeuvre cannot settle within the duration (%.3g s): under the torque limits %s needs at "
                  "least %.3g s",
                  scenario.simulation.duration, bounds.per_axis.axes[bounds.per_axis.limiting_axis].name.c_str(),
                  bounds.per_axis.time);
    throw InputError(scenario_file, "simulation.duration", problem);
  }

  ProgressBar bar(!quiet);
  std::mutex bar_mutex;
  TuningOptions options;
  options.record_tuned_history = true;
  options.progress = [&](const TuningProgress& p) {
    std::lock_guard<std::mutex> lock(bar_mutex);
    bar.update(p);
  };
  const TuningResult result = tuneGains(model, scenario, settings, options);
  bar.finish();

  if (settings.time_optimal_bound) {
    if (!quiet) std::fprintf(stderr, "srtune: time-optimal manoeuvre (Ipopt, %d nodes) ...\n", settings.bound_nodes);
    TimeOptimalOptions optimal;
    optimal.nodes = settings.bound_nodes;
    optimal.max_wall_time = settings.bound_max_wall_time;
    bounds.time_optimal = timeOptimalManeuver(model, scenario, optimal);
    bounds.time_optimal_check = checkTimeOptimal(model, scenario, bounds.time_optimal);
  }

  const bool tuned = result.status == TuningResult::Status::Tuned;
  StagedDirectory out(output_dir);
  writeJsonAtomically(out.file("report.json"), tuningReportJson(model, scenario, settings, result, bounds));
  writeFileAtomically(out.file("convergence.csv"), convergenceCsv(result));
  std::string error = "no evaluation finished within the budget: nothing to plot";
  bool plotted = !result.evaluations.empty() &&
                 apps::runGnuplot(convergencePlotScript(result, out.path(), "convergence.csv", "convergence.png"), error);
  if (tuned) {
    // The gains file srexec reads as `controller.gains: {file: gains.yaml}`,
    // and the executor's own outputs for the tuned run (nominal case).
    // Gains tuned with shaping are meant to run shaped: the file carries it.
    const std::optional<CommandShaping> shaping =
        result.tuned_shaping.enabled ? std::optional<CommandShaping>(result.tuned_shaping) : std::nullopt;
    writeFileAtomically(out.file("gains.yaml"), formatGainsYaml(model, result.tuned_gains, shaping));
    Scenario tuned_scenario = scenario;
    tuned_scenario.controller.gains = result.tuned_gains;
    tuned_scenario.controller.shaping = result.tuned_shaping;
    const SimulationResult& run = result.tuned_runs.front();
    writeFileAtomically(out.file("history.csv"), historyCsv(model, run));
    writeJsonAtomically(out.file("summary.json"), summaryJson(model, tuned_scenario, run));
    std::string plot_error;
    if (!apps::runGnuplot(plotScript(model, tuned_scenario, out.path(), "history.csv"), plot_error)) {
      plotted = false;
      if (error.empty()) error = plot_error;
    }
  }
  out.commit(OutputCommit::completes_the_run);

  if (!quiet) {
    const double ratio = boundRatio(result, bounds);
    std::printf("srtune: %s: %s (%d evaluations in %.1f s, %.1f per second%s)\n", scenario.name.c_str(),
                tuningStatusName(result.status), result.total_evaluations, result.search_wall_time,
                result.total_evaluations / result.search_wall_time, result.budget_limited ? ", budget-limited" : "");
    std::printf(
        "srtune: settling time (%.1e rad band): initial %.3f s -> tuned %.3f s; final error %.2e rad (%s %.1e)\n",
        scenario.analysis.settling_band, result.initial_settling_time, result.tuned_settling_time,
        result.tuned_runs.empty() ? kNotANumber : result.tuned_runs.front().tracking.max_final_error,
        result.tuned_converged ? "below" : "NOT below", scenario.analysis.precision);
    if (result.tuned_shaping.enabled && !result.tuned_runs.empty())
      std::printf("srtune: command shaping: torque fraction %.3f, command %.3f s\n",
                  result.tuned_shaping.torque_fraction, result.tuned_runs.front().command.duration);
    if (bounds.per_axis.available)
      std::printf("srtune: physical limit: per-axis figure %.3f s (%s); tuned / figure = %.2f; base axes' momentum "
                  "bound %.3f s; tuned / bound = %.2f\n",
                  bounds.per_axis.time, bounds.per_axis.axes[bounds.per_axis.limiting_axis].name.c_str(), ratio,
                  bounds.per_axis.base_time, result.tuned_settling_time / bounds.per_axis.base_time);
    if (bounds.time_optimal.attempted)
      std::printf("srtune: time-optimal manoeuvre (Ipopt): %.3f s (%s; torques between the nodes up to %.2f x the "
                  "limits)\n", bounds.time_optimal.time, bounds.time_optimal.status.c_str(),
                  bounds.time_optimal_check.max_torque_ratio);
    if (!result.message.empty()) std::printf("srtune: %s\n", result.message.c_str());
    std::printf("srtune: results in %s/ (report.json, convergence.csv%s%s)\n", output_dir.c_str(),
                tuned ? ", gains.yaml, history.csv, summary.json" : "", plotted ? ", plots *.png" : "");
  }
  if (!plotted) std::fprintf(stderr, "srtune: no plots: %s\n", error.c_str());
  if (!tuned) std::fprintf(stderr, "srtune: %s; no gains file written\n", result.message.c_str());
  return tuned ? apps::kExitOk : apps::kExitOutcome;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "srtune: tune the gains of the tracking law for the shortest settling time of a scenario under its torque\n"
      "limits (NLopt on the closed loop), and compare with the physical limit.\n"
      "  srtune SCENARIO.yaml [--tuning TUNING.yaml] --output DIR [--seed N] [--quiet]\n"
      "Writes DIR/gains.yaml (srexec reads it as `controller.gains: {file: gains.yaml}`), DIR/report.json,\n"
      "DIR/convergence.csv and .png, and the executor's history, summary and plots of the tuned run.\n"
      "Exit codes: 0 tuned, 1 the best gains found do not settle or converge (report written, no gains file),\n"
      "2 bad input (nothing written; among it a projected cost over 1e8 integration steps), 3 internal error.\n"
      "SIGINT/SIGTERM: exit 130/143, nothing left behind."};
  std::string scenario_file, tuning_file, output_dir;
  unsigned seed_value = 0;
  bool quiet = false, force = false, allow_long_run = false;
  app.add_option("scenario", scenario_file, "scenario file (YAML, srw-scenario/1)")->required();
  app.add_option("--tuning,-t", tuning_file,
                 "tuning file (YAML, srw-tuning/1); without it the scenario's `tuning:` section, or the defaults");
  app.add_option("--output,-o", output_dir, "output directory (replaced when the run is complete)")->required();
  CLI::Option* seed_option =
      app.add_option("--seed,-s", seed_value, "random seed of the search (overrides the tuning file's)");
  app.add_flag("--quiet,-q", quiet, "no progress bar or summary lines");
  app.add_flag("--force", force, "replace an existing output directory the workbench did not write");
  app.add_flag("--allow-long-run", allow_long_run,
               "run even when the projected cost exceeds 1e8 integration steps (refused by default)");
  if (const auto code = srw::apps::parseCommandLine(app, argc, argv)) return *code;
  std::optional<unsigned> seed;
  if (seed_option->count() > 0) seed = seed_value;
  return srw::apps::runApp("srtune", [&] { return tune(scenario_file, tuning_file, output_dir, seed, quiet, force, allow_long_run);
  });
}
