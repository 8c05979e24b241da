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

json toJson(const Vec3& v) { return json::array({v[0], v[1], v[2]}); }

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

json figuresJson(const TrajectoryFigures& f) {
  return {{"duration_s", f.duration},
          {"free_base_final_drift_rad", f.final_drift},
          {"free_base_final_drift_vector_rad", toJson(f.final_drift_vector)},
          {"free_base_peak_drift_rad", f.peak_drift},
          {"held_base_peak_torque_Nm", f.peak_base_torque},
          {"held_base_peak_torque_axis_Nm", f.peak_base_torque_axis},
          {"held_base_torque_rms_Nm", f.base_torque_rms},
          {"peak_joint_torque_free_base_Nm", f.peak_joint_torque_free},
          {"peak_joint_torque_held_base_Nm", f.peak_joint_torque_held},
          {"peak_joint_rate_rad_s", f.peak_joint_rate},
          {"joint_path_length_rad", f.joint_path_length}};
}

json clearanceJson(const ClearanceFigures& c) {
  json categories = json::object();
  for (int k = 0; k < kPairCategoryCount; ++k) {
    if (!std::isfinite(c.minimum[k])) continue;
    categories[pairCategoryName(static_cast<PairCategory>(k))] = {
        {"distance_m", c.minimum[k]}, {"pair", c.pair[k]}, {"time_s", c.time[k]}};
  }
  json out = {{"clear", c.clear}, {"minimum_m", c.overall_minimum}, {"by_category", categories}};
  if (!c.violation.empty()) out["violation"] = c.violation;
  return out;
}

// Time histories for the plots: joints, predicted base attitude change,
// held-base torque and clearance.
std::string historyCsv(const Model& model, const CapturePlan& plan) {
  const TrajectorySamples& s = plan.plan_samples;
  std::ostringstream out;
  out.precision(10);
  out << "time_s";
  for (int j = 0; j < model.nj; ++j) out << "," << model.bodies[model.joint_body[j]].name << "_rad";
  out << ",drift_roll_rad,drift_pitch_rad,drift_yaw_rad,held_base_torque_Nm,clearance_m\n";
  const Vec3 rpy0 = rollPitchYawFromRotation(plan.R_IB0);
  for (std::size_t k = 0; k < s.time.size(); ++k) {
    out << s.time[k];
    for (int j = 0; j < model.nj; ++j) out << "," << s.joints[k][j];
    Vec3 rpy = Vec3::Zero();
    if (plan.base_mode == BaseMode::Free) rpy = rollPitchYawFromRotation(s.R_IB_free[k]) - rpy0;
    out << "," << rpy[0] << "," << rpy[1] << "," << rpy[2] << "," << plan.plan_figures.base_torque_held[k].norm() << ","
        << plan.plan_clearance.per_sample[k] << "\n";
  }
  return out.str();
}

bool writePlots(const Model& model, const CapturePlan& plan, const std::string& dir, double margin, std::string& error) {
  const std::string data = dir + "/history.csv";
  std::ostringstream g;
  g << "set terminal pngcairo size 1000,650 font 'sans,10'\nset datafile separator ','\nset grid\nset key outside right\n"
       "set xlabel 'time [s]'\n";
  g << "set output '" << dir << "/joints.png'\nset title 'Planned joint angles (" << baseModeName(plan.base_mode)
    << " base)'\nset ylabel 'joint angle [deg]'\nplot ";
  for (int j = 0; j < model.nj; ++j)
    g << (j ? ", " : "") << "'" << data << "' using 1:($" << j + 2 << "*180/pi) every ::1 with lines title '"
      << model.bodies[model.joint_body[j]].name << "'";
  g << "\n";
  const int drift = model.nj + 2;
  // A held base's curve is constant zero: give it a range (gnuplot would
  // warn about an empty one).
  g << "set output '" << dir << "/base_attitude.png'\nset key inside top left\n"
    << (plan.base_mode == BaseMode::Held ? "set yrange [-1:1]\n" : "set autoscale y\n")
    << "set title 'Predicted base attitude change (" << baseModeName(plan.base_mode)
    << " base; held: the controller keeps it at zero)'\nset ylabel 'angle [mrad]'\nplot '" << data << "' using 1:($"
    << drift << "*1000) every ::1 with lines lw 2 title 'roll', '' using 1:($" << drift + 1
    << "*1000) every ::1 with lines lw 2 title 'pitch', '' using 1:($" << drift + 2
    << "*1000) every ::1 with lines lw 2 title 'yaw'\n";
  g << "set autoscale y\nset output '" << dir << "/base_torque.png'\nset title 'Base torque the attitude controller would need to hold the base'\n"
    << "set ylabel 'torque [N m]'\nplot '" << data << "' using 1:" << drift + 3
    << " every ::1 with lines lw 2 title '|T_B| (held base)'\n";
  g << "set output '" << dir << "/clearance.png'\nset title 'Minimum clearance over all body pairs (after the pre-grasp the tools may touch the target)'\n"
    << "set ylabel 'clearance [m]'\nset yrange [0:*]\nset arrow from graph 0, first " << margin << " to graph 1, first " << margin
    << " nohead dt 2 lc rgb 'red'\nplot '" << data << "' using 1:" << drift + 4
    << " every ::1 with lines lw 2 title 'minimum clearance', " << margin << " with lines dt 2 lc rgb 'red' title 'margin'\n";
  return apps::runGnuplot(g.str(), error);
}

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

    json report = {{"status", planStatusName(plan.status)},
                   {"message", plan.message},
                   {"target", target_file},
                   {"robot", start.robot_file},
                   {"start", start_file},
                   {"base_mode", baseModeName(options.base_mode)},
                   {"margin_m", margin},
                   {"seed", seed},
                   {"planner", samplingPlannerName(options.planner)},
                   {"time_budget_s", time_budget},
                   {"times_s",
                    {{"goals", plan.times.goals},
                     {"sampling", plan.times.sampling},
                     {"optimization", plan.times.optimization},
                     {"verification", plan.times.verification},
                     {"total", plan.times.total}}}};
    if (plan.status == PlanStatus::Unreachable)
      report["unreachable"] = {{"arm", model.arms[plan.unreachable_arm].name},
                               {"distance_m", plan.out_of_reach},
                               {"angle_rad", plan.out_of_reach_angle}};
    if (plan.status == PlanStatus::HandlePenetrates || plan.status == PlanStatus::GraspInCollision)
      if (plan.unreachable_arm >= 0) report["arm"] = model.arms[plan.unreachable_arm].name;
    json sets = json::array();
    for (const ArmGraspSet& set : plan.grasp_sets) {
      if (set.grid_values == 0) continue;
      sets.push_back({{"arm", model.arms[set.arm].name},
                      {"grid_values", set.grid_values},
                      {"solutions", set.solutions},
                      {"kept", set.postures.size()},
                      {"best_score", set.postures.empty() ? json(nullptr) : json(set.postures.front().score)}});
    }
    report["grasp_sets"] = {{"free_joint_step_rad", options.grasp_set.free_joint_step}, {"arms", sets}};
    report["sampling"] = {{"solved", plan.sampling.solved},
                          {"tree_states", plan.sampling.tree_states},
                          {"raw_waypoints", plan.sampling.raw_waypoints},
                          {"waypoints", plan.sampling.waypoints.size()},
                          {"validity_checks", plan.sampling.validity_checks},
                          {"motion_checks", plan.sampling.motion_checks},
                          {"planning_time_s", plan.sampling.planning_time},
                          {"simplification_time_s", plan.sampling.simplification_time}};
    report["optimizer"] = {{"status", plan.optimizer.status},
                           {"converged", plan.optimizer.converged},
                           {"feasible", plan.optimizer.feasible},
                           {"iterations", plan.optimizer.iterations},
                           {"runs", plan.optimizer_runs},
                           {"time_s", plan.optimizer.time},
                           {"cost", plan.optimizer.cost},
                           {"max_violation", plan.optimizer.max_violation}};
    std::vector<std::string> files{"report.json"};
    if (has_trajectory) {
      const JointTrajectory trajectory = planTrajectory(model, plan);
      writeFileAtomically(out.file("trajectory.csv"), formatJointTrajectoryCsv(trajectory));
      writeFileAtomically(out.file("execute.yaml"),
                          formatScenarioYaml(model, plan.execution_scenario, "trajectory.csv",
                                             "Written by srplan: tracks the plan (trajectory.csv) on the full nonlinear "
                                             "plant with\nthe controller the plan was verified with. Run: srexec "
                                             "execute.yaml --output DIR"));
      writeFileAtomically(out.file("history.csv"), historyCsv(model, plan));
      files.insert(files.end(), {"trajectory.csv", "execute.yaml", "history.csv"});
      if (view) {
        ConfigurationSamples samples = loadTrajectoryCsv(model, out.file("trajectory.csv"), start.state.q);
        keepCentreOfMassFixed(model, samples);  // the base translates as the plan predicts
        const ViewScene scene = apps::captureViewScene(model, samples, target_file, margin, "srplan: " + target_file);
        writeFileAtomically(out.file("view.html"), viewPage(model, scene).html);
        files.push_back("view.html");
      }
      const double straight_drift = plan.straight_figures.final_drift;
      report["trajectory"] = {{"file", "trajectory.csv"},
                              {"base_mode", baseModeName(plan.base_mode)},
                              {"fallback", plan.fallback},
                              {"duration_s", plan.trajectory->duration()},
                              {"pregrasp_time_s", plan.pregrasp_time},
                              {"time_scale", plan.time_scale},
                              {"knots", trajectory.knotCount()}};
      report["predicted_final_tool_error"] = {{"position_m", plan.final_tool_position_error},
                                              {"angle_rad", plan.final_tool_angle_error}};
      report["clearance"] = clearanceJson(plan.plan_clearance);
      if (plan.execution.run)
        report["execution"] = {{"verified", plan.execution.verified},
                               {"status", plan.execution.status},
                               {"problem", plan.execution.problem},
                               {"clearance", clearanceJson(plan.execution.clearance)},
                               {"peak_tracking_error_rad", plan.execution.peak_tracking_error},
                               {"final_tool_position_error_m", plan.execution.final_position_error},
                               {"final_tool_angle_error_rad", plan.execution.final_angle_error},
                               {"peak_joint_torque_Nm", plan.execution.peak_joint_torque},
                               {"peak_base_torque_Nm", plan.execution.peak_base_torque},
                               {"final_drift_rad", plan.execution.final_drift},
                               {"wall_time_s", plan.execution.wall_time}};
      json straight = figuresJson(plan.straight_figures);
      straight["clearance"] = clearanceJson(plan.straight_clearance);
      report["comparison"] = {
          {"plan", figuresJson(plan.plan_figures)},
          {"sampled_path", figuresJson(plan.sampled_figures)},
          {"straight_interpolation", straight},
          {"free_base_drift_reduction_vs_straight",
           plan.plan_figures.final_drift > 0 ? json(straight_drift / plan.plan_figures.final_drift) : json(nullptr)},
          {"note",
           "figures of the plan, of the sampled path alone (rest-to-rest through its waypoints) and of straight "
           "joint-space interpolation between the plan's end configurations over the plan's duration; free-base "
           "drift from momentum conservation, held-base torque from inverse dynamics"}};
      std::string error;
      if (writePlots(model, plan, out.path(), margin, error)) {
        files.insert(files.end(), {"joints.png", "base_attitude.png", "base_torque.png", "clearance.png"});
      } else if (!quiet) {
        std::fprintf(stderr, "srplan: %s\n", error.c_str());
      }
    }
    report["files"] = files;
    writeJsonAtomically(out.file("report.json"), report);
    out.commit();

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
