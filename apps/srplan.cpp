// srplan: plan a capture: from a target pose file to a collision-free,
// base-disturbance-minimal joint trajectory for all arms. See --help.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "apps/support/app_main.hpp"
#include "apps/support/capture_view.hpp"
#include "apps/support/gnuplot.hpp"
#include "core/input_bounds.hpp"
#include "core/joint_trajectory.hpp"
#include "core/output_file.hpp"
#include "core/robot_file.hpp"
#include "core/rotation.hpp"
#include "core/state_file.hpp"
#include "core/yaml_field.hpp"
#include "control/scenario.hpp"
#include "planning/capture_planner.hpp"
#include "planning/plan_cost.hpp"
#include "planning/plan_report.hpp"

namespace {

using namespace srw;
using nlohmann::json;

// What a plan may cost without --allow-long-run: ten minutes of planning
// (30 x the default budget of 20 s), and the execution check of a trajectory
// within srexec's budget of 1e6 integration steps (about 5000 s at the
// execution period of 5 ms: minutes of wall time).
constexpr double kWallTimeBudget = 600.0;
constexpr double kExecutionStepBudget = 1e6;

// Refuses (exit 2) options whose projected cost is unreasonable, before
// any work; beyond the hard limits even --allow-long-run does not help.
void checkProjectedCost(const CapturePlannerOptions& options, bool allow_long_run) {
  char problem[400];
  if (!(options.time_budget <= 86400.0)) {
    std::snprintf(problem, sizeof problem, "--time-budget: at most 86400 s (a day); got %g s", options.time_budget);
    throw std::invalid_argument(problem);
  }
  if (!(options.duration <= bounds::kMaxDuration)) {
    std::snprintf(problem, sizeof problem,
                  "--duration: at most %g s (the workbench's longest duration, core/input_bounds.hpp); got %g s",
                  bounds::kMaxDuration, options.duration);
    throw std::invalid_argument(problem);
  }
  if (allow_long_run) return;
  const ProjectedPlanCost cost = projectedPlanCost(options);
  if (cost.wall_time > kWallTimeBudget) {
    std::snprintf(problem, sizeof problem,
                  "--time-budget: the plan may take %g s of wall time (sampling and optimisation; the asymptotically "
                  "optimal planners use all of it), more than the budget of %g s. Give --allow-long-run to plan anyway",
                  cost.wall_time, kWallTimeBudget);
    throw std::invalid_argument(problem);
  }
  if (cost.execution_steps > kExecutionStepBudget) {
    std::snprintf(problem, sizeof problem,
                  "--duration: checking the plan by executing it needs at least %.3g integration steps (%g s + %g s "
                  "settling at %g s), more than the budget of %.0e (minutes of wall time). Give --allow-long-run to plan "
                  "anyway",
                  cost.execution_steps, options.duration, options.execution.settle_time, options.execution.period,
                  kExecutionStepBudget);
    throw std::invalid_argument(problem);
  }
}


// The start: a state file, or a scenario file (srw-scenario/1) whose
// `initial_state` is used and whose `robot` is the default robot.
struct Start {
  RobotState state;
  std::string robot_file;
};

Start loadStart(const std::string& file, std::string robot_file) {
  const YamlField root = loadYamlFile(file);
  std::string format;
  if (auto f = root.optional("format")) format = f->string();
  if (format == "srw-scenario/1") {
    if (robot_file.empty()) {
      const std::filesystem::path robot = root["robot"].string();
      robot_file = robot.is_absolute() ? robot.string()
                                       : (std::filesystem::path(file).parent_path() / robot).lexically_normal().string();
    }
    const Model model = loadRobotFile(robot_file);
    return {readRobotState(model, root["initial_state"]), robot_file};
  }
  if (robot_file.empty())
    throw std::invalid_argument("--robot is required when --start is a state file (not a scenario)");
  const Model model = loadRobotFile(robot_file);
  return {loadStateFile(model, file), robot_file};
}



// Time histories for the plots: joints, predicted base attitude change,
// held-base torque and clearance.


}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "srplan: plan the capture of a target by all arms of a free-floating space robot.\n"
      "  srplan TARGET --robot ROBOT --start STATE_OR_SCENARIO --output DIR [options]\n"
      "Stages: inverse kinematics of the grasps (and pre-grasps), an OMPL path in the joint space of\n"
      "all arms to the pre-grasp, the straight approach, then Ipopt: a smooth trajectory that keeps\n"
      "every pair of bodies at least --margin apart and disturbs the base least (free: attitude\n"
      "drift from momentum conservation; held: the torque holding the attitude needs).\n"
      "Writes DIR/trajectory.csv (srw-trajectory/1, for srexec), DIR/execute.yaml (an srexec\n"
      "scenario tracking it), DIR/report.json, DIR/history.csv and PNG plots.\n"
      "Exit codes: 0 planned; 1 no plan (unreachable handle, target overlapping the robot, no path\n"
      "in the time budget, ...: report.json says which, no trajectory) or the optimiser failed\n"
      "(the trajectory is the sampled path, flagged); 2 bad input (among it a projected cost beyond\n"
      "600 s of planning or 1e6 integration steps of the execution check: --allow-long-run); 3 internal\n"
      "error. SIGINT/SIGTERM: exit 130/143, nothing left behind."};
  std::string target_file, robot_file, start_file, output_dir, base_mode = "free", planner = "rrtconnect";
  double margin = 0.02, time_budget = 20.0, duration = 0.0;
  unsigned int seed = 1;
  bool quiet = false, view = false, force = false, allow_long_run = false;
  app.add_option("target", target_file, "target file (YAML, srw-target/1 with mass and handles)")->required();
  app.add_option("--robot", robot_file, "robot file (YAML, srw-robot/1); default: the scenario's");
  app.add_option("--start", start_file, "start state (srw-state/1) or scenario (srw-scenario/1: its initial_state)")
      ->required();
  app.add_option("--output,-o", output_dir, "output directory (replaced when complete)")->required();
  app.add_option("--base-mode", base_mode, "free (default: the base is left alone) or held (attitude controlled)")
      ->check(CLI::IsMember({"free", "held"}));
  app.add_option("--margin", margin, "required clearance between bodies [m] (default 0.02)")->check(CLI::NonNegativeNumber);
  app.add_option("--time-budget", time_budget, "wall time for the whole plan [s] (default 20)")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "seed of the sampling and the restarts (default 1)")->check(CLI::PositiveNumber);
  app.add_option("--planner", planner, "rrtconnect (default), bitstar, abitstar, aitstar, prmstar");
  app.add_option("--duration", duration, "trajectory duration before torque scaling [s] (default: from the path)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--quiet,-q", quiet, "no progress or summary lines");
  app.add_flag("--view", view, "also write DIR/view.html: the plan in 3D (srview's page)");
  app.add_flag("--force", force, "replace an existing output directory the workbench did not write");
  app.add_flag("--allow-long-run", allow_long_run,
               "plan even when the projected cost exceeds 600 s of planning or 1e6 integration steps of the "
               "execution check (refused by default)");
  if (const auto exit_code = apps::parseCommandLine(app, argc, argv)) return *exit_code;

  return apps::runApp("srplan", [&] {
    checkOutputDirectory(output_dir, force);
    {
      CapturePlannerOptions requested;
      requested.time_budget = time_budget;
      requested.duration = duration;
      checkProjectedCost(requested, allow_long_run);
    }
    const Start start = loadStart(start_file, robot_file);
    const Model model = loadRobotFile(start.robot_file);
    const CaptureTarget target = loadCaptureTarget(model, target_file);
    CapturePlannerOptions options;
    options.base_mode = base_mode == "held" ? BaseMode::Held : BaseMode::Free;
    options.margin = margin;
    options.time_budget = time_budget;
    options.seed = seed;
    options.planner = samplingPlannerFromName(planner);
    options.duration = duration;
    options.robot_file = std::filesystem::absolute(start.robot_file).lexically_normal().string();
    const bool progress = !quiet && isatty(fileno(stderr));
    if (progress) options.progress = [](const std::string& stage) { std::fprintf(stderr, "srplan: %s ...\n", stage.c_str()); };

    StagedDirectory out(output_dir);
    const CapturePlan plan = planCapture(model, target, start.state, options);
    const bool has_trajectory = plan.trajectory != nullptr;

    PlanReportInputs inputs{target_file, start.robot_file, start_file, options};
    inputs.options.progress = nullptr;
    json report = planReportJson(model, plan, inputs);
    std::vector<std::string> files{"report.json"};
    if (has_trajectory) {
      const JointTrajectory trajectory = planTrajectory(model, plan);
      writeFileAtomically(out.file("trajectory.csv"), formatJointTrajectoryCsv(trajectory));
      writeFileAtomically(out.file("execute.yaml"),
                          formatScenarioYaml(model, plan.execution_scenario, "trajectory.csv",
                                             "Written by srplan: tracks the plan (trajectory.csv) on the full nonlinear "
                                             "plant with\nthe controller the plan was verified with. Run: srexec "
                                             "execute.yaml --output DIR"));
      writeFileAtomically(out.file("history.csv"), planHistoryCsv(model, plan));
      files.insert(files.end(), {"trajectory.csv", "execute.yaml", "history.csv"});
      report["trajectory"]["file"] = "trajectory.csv";
      if (view) {
        ConfigurationSamples samples = loadTrajectoryCsv(model, out.file("trajectory.csv"), start.state.q);
        keepCentreOfMassFixed(model, samples);  // the base translates as the plan predicts
        const ViewScene scene = apps::captureViewScene(model, samples, target_file, margin, "srplan: " + target_file);
        writeFileAtomically(out.file("view.html"), viewPage(model, scene).html);
        files.push_back("view.html");
      }
      std::string error;
      if (apps::runGnuplot(planPlotScript(model, plan, out.path(), margin), error)) {
        files.insert(files.end(), std::begin(kPlanPlotFiles), std::end(kPlanPlotFiles));
      } else if (!quiet) {
        std::fprintf(stderr, "srplan: %s\n", error.c_str());
      }
    }
    report["files"] = files;
    writeJsonAtomically(out.file("report.json"), report);
    out.commit(OutputCommit::completes_the_run);

    if (!quiet) {
      std::printf("srplan: %s%s%s\n", planStatusName(plan.status), plan.message.empty() ? "" : ": ",
                  plan.message.c_str());
      std::printf("srplan: goals %.3f s, sampling %.3f s (%d states), optimisation %.3f s (%d Ipopt iterations, %s), "
                  "verification %.3f s, total %.3f s\n",
                  plan.times.goals, plan.times.sampling, plan.sampling.tree_states, plan.times.optimization,
                  plan.optimizer.iterations, plan.optimizer.status.c_str(), plan.times.verification, plan.times.total);
      if (has_trajectory)
        std::printf("srplan: %.2f s trajectory, %s base; free-base drift %.3g rad (straight interpolation %.3g rad); "
                    "held-base peak torque %.3g N m (straight %.3g N m); minimum clearance %.4f m\n",
                    plan.trajectory->duration(), baseModeName(plan.base_mode), plan.plan_figures.final_drift,
                    plan.straight_figures.final_drift, plan.plan_figures.peak_base_torque,
                    plan.straight_figures.peak_base_torque, plan.plan_clearance.overall_minimum);
      std::printf("srplan: results in %s/\n", output_dir.c_str());
    }
    return plan.status == PlanStatus::Success ? apps::kExitOk : apps::kExitOutcome;
  });
}
