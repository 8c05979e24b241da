// srexec: run a closed-loop scenario (the paper's Lyapunov tracking law on the
// full nonlinear free-floating plant) and write its time history, summary and
// plots. See --help.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "apps/support/app_main.hpp"
#include "apps/support/capture_view.hpp"
#include "apps/srexec_capture.hpp"
#include "apps/support/gnuplot.hpp"
#include "control/capture_scenario.hpp"
#include "control/execution_report.hpp"
#include "control/scenario.hpp"
#include "control/simulation.hpp"
#include "core/kinematics.hpp"
#include "core/input_error.hpp"
#include "core/output_file.hpp"

namespace {

using namespace srw;

// A progress line on a terminal, shown only once a run has taken a second.
class Progress {
 public:
  Progress(bool enabled, double duration) : enabled_(enabled && isatty(fileno(stderr))), duration_(duration) {}
  void update(double t) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (elapsed < 1.0 || std::chrono::duration<double>(now - last_).count() < 0.2) return;
    last_ = now;
    shown_ = true;
    std::fprintf(stderr, "\rsrexec: simulated %6.2f / %.2f s (%3.0f%%), %.1f s wall", t, duration_,
                 100.0 * t / duration_, elapsed);
  }
  void finish() {
    if (shown_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_, shown_ = false;
  double duration_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_ = start_;
};

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Integrator steps a run may take without --allow-long-run: minutes of
// wall time at the full plant's 4e3-1e4 RK4 steps per second (paper.yaml:
// 8000 steps in 1.8 s on the shared 2-core machine); 125 times paper.yaml.
constexpr double kStepBudget = 1e6;

int execute(const std::string& scenario_file, const std::string& output_dir, bool quiet, bool force,
            bool allow_long_run, bool view, const std::string& view_target) {
  checkOutputDirectory(output_dir, force);
  if (scenarioFormat(scenario_file) == "srw-capture-scenario/1") {
    const CaptureScenario peek = loadCaptureScenarioFile(scenario_file).scenario;
    const double before = peek.approach ? peek.approach->scenario.simulation.duration : peek.drift_duration;
    Progress progress(!quiet, before + peek.settings.duration);
    const int code = apps::executeCaptureScenario(
        scenario_file, output_dir, quiet, [&progress](double t) { progress.update(t); }, view);
    progress.finish();
    return code;
  }
  const LoadedScenario loaded = loadScenarioFile(scenario_file);
  const Model& model = loaded.model;
  const Scenario& scenario = loaded.scenario;
  const ProjectedCost cost = projectedCost(scenario);
  if (cost.integrator_steps > kStepBudget && !allow_long_run) {
    char problem[320];
    std::snprintf(problem, sizeof problem,
                  "the run needs %.3g integration steps (%.3g control intervals; duration %g s, step %g s), more "
                  "than the budget of %.0e: hours of wall time. Give --allow-long-run to run it anyway",
                  cost.integrator_steps, cost.control_intervals, scenario.simulation.duration,
                  scenario.simulation.integrator == IntegratorKind::RungeKutta4 ? scenario.simulation.step
                                                                                : scenario.simulation.output_interval,
                  kStepBudget);
    throw InputError(scenario_file, "simulation.duration", problem);
  }
  StagedDirectory out(output_dir);

  Progress progress(!quiet, scenario.simulation.duration);
  RunOptions options;
  options.progress = [&progress](double t) { progress.update(t); };
  const SimulationResult result = simulate(model, scenario, options);
  progress.finish();

  writeFileAtomically(out.file("history.csv"), historyCsv(model, result));
  writeJsonAtomically(out.file("summary.json"), summaryJson(model, scenario, result));
  writeFileAtomically(out.file("scenario.yaml"), readText(scenario_file));
  if (view)
    writeFileAtomically(out.file("view.html"),
                        viewPage(model, apps::captureViewScene(model, loadTrajectoryCsv(model, out.file("history.csv"),
                                                                                        neutralConfiguration(model)),
                                                               view_target, 0.02, "srexec: " + scenario.name))
                            .html);
  std::string error = "nothing to plot (fewer than two recorded instants)";
  const bool plotted = result.history.size() >= 2 &&
                       apps::runGnuplot(plotScript(model, scenario, out.path(), "history.csv"), error);
  out.commit(OutputCommit::completes_the_run);

  if (!quiet) {
    std::printf("srexec: %s: %s after %.3f s simulated (%.3f s wall, real-time factor %.0f)\n", scenario.name.c_str(),
                statusName(result.status), result.end_time, result.cost.wall_time, result.cost.real_time_factor);
    if (!result.message.empty()) std::printf("srexec: %s\n", result.message.c_str());
    double peak_base = 0.0, peak_joint = 0.0;
    for (std::size_t i = 0; i < result.torques.actuators.size(); ++i)
      (i < 3 ? peak_base : peak_joint) =
          std::max(i < 3 ? peak_base : peak_joint, result.torques.actuators[i].peak_applied);
    std::printf("srexec: final error max %.3e rad (attitude %.3e, joints %.3e): %s %.1e rad",
                result.tracking.max_final_error, result.tracking.max_final_attitude_error,
                result.tracking.max_final_joint_error, result.tracking.converged ? "converged below" : "NOT below",
                scenario.analysis.precision);
    if (result.tracking.converged) std::printf(" from t = %.3f s on", result.tracking.precision_time);
    std::printf("%s\n", scenario.controller.attitude_control ? "" : " (free base: attitude not controlled)");
    std::printf(
        "srexec: settling time (%.1e rad band) %.3f s; peak torque base %.3f N m, joints %.3f N m; limits %s; "
        "saturated %.1f%% of the time; applied-torque sign changes %d\n",
        scenario.analysis.settling_band, result.tracking.settling_time, peak_base, peak_joint,
        result.torques.limits_respected ? "respected" : "EXCEEDED", 100.0 * result.torques.saturated_fraction,
        result.torques.sign_changes);
    if (scenario.controller.shaping.enabled)
      std::printf(
          "srexec: command shaping: the law tracked the time-optimal command for %.0f%% of the torque "
          "limits (%.3f s); errors are from the set-point\n",
          100.0 * scenario.controller.shaping.torque_fraction, result.command.duration);
    std::printf("srexec: momentum drift: linear %.2e kg m/s, angular balance %.2e kg m^2/s\n",
                result.momentum.linear_drift, result.momentum.angular_balance_drift);
    std::printf("srexec: results in %s/ (history.csv, summary.json%s)\n", output_dir.c_str(),
                plotted ? ", plots *.png" : "");
    if (plotted)
      for (const PlotFile& plot : plotFiles(model))
        std::printf("  %-28s %s\n", plot.name.c_str(), plot.title.c_str());
  }
  if (!plotted) std::fprintf(stderr, "srexec: no plots: %s\n", error.c_str());
  if (result.status != SimulationResult::Status::Completed)  // said even with --quiet
    std::fprintf(stderr, "srexec: %s: %s\n", statusName(result.status), result.message.c_str());
  const std::vector<std::string> flags = runQualityFlags(scenario, result);
  for (const std::string& flag : flags) std::fprintf(stderr, "srexec: FLAGGED: %s\n", flag.c_str());
  const bool normal = result.status == SimulationResult::Status::Completed && flags.empty();
  return normal ? apps::kExitOk : apps::kExitOutcome;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "srexec: run a closed-loop scenario (Lyapunov tracking law, full nonlinear free-floating plant).\n"
      "  srexec SCENARIO.yaml --output DIR [--quiet]\n"
      "Writes DIR/history.csv, DIR/summary.json, DIR/scenario.yaml and PNG plots.\n"
      "Exit codes: 0 run completed, 1 run ended early (attitude singularity within 5 deg of +-90 deg\n"
      "pitch, divergence, integrator failure) or was flagged (chatter, an error that grew; see\n"
      "summary.json 'flags'); outputs still written; 2 bad input (nothing written), 3 internal error\n"
      "(a non-finite value about to be written, ...). SIGINT/SIGTERM: exit 130/143, nothing left behind."};
  std::string scenario_file, output_dir, view_target;
  bool quiet = false, force = false, allow_long_run = false, view = false;
  app.add_option("scenario", scenario_file, "scenario file (YAML, srw-scenario/1 or srw-capture-scenario/1)")
      ->required();
  app.add_option("--output,-o", output_dir, "output directory (replaced when the run is complete)")->required();
  app.add_flag("--quiet,-q", quiet, "no progress or summary lines");
  app.add_flag("--force", force, "replace an existing output directory the workbench did not write");
  app.add_flag("--allow-long-run", allow_long_run,
               "run even when the projected cost exceeds 1e6 integration steps (refused by default)");
  app.add_flag("--view", view, "also write DIR/view.html: the run in 3D (srview's page)");
  app.add_option("--view-target", view_target,
                 "target file drawn in the view (srw-target/1; implies --view; a capture scenario draws its own)");
  if (const auto exit_code = srw::apps::parseCommandLine(app, argc, argv)) return *exit_code;
  return srw::apps::runApp("srexec", [&] {
    return execute(scenario_file, output_dir, quiet, force, allow_long_run, view || !view_target.empty(), view_target);
  });
}
