#include "planning/plan_report.hpp"

#include <cmath>
#include <sstream>

#include "core/rotation.hpp"

namespace srw {
namespace {

using nlohmann::json;

json toJson(const Vec3& v) { return json::array({v[0], v[1], v[2]}); }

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

}  // namespace

json planReportJson(const Model& model, const CapturePlan& plan, const PlanReportInputs& inputs) {
  const CapturePlannerOptions& options = inputs.options;
  json report = {{"status", planStatusName(plan.status)},
                 {"message", plan.message},
                 {"target", inputs.target_file},
                 {"robot", inputs.robot_file},
                 {"start", inputs.start_file},
                 {"base_mode", baseModeName(options.base_mode)},
                 {"margin_m", options.margin},
                 {"seed", options.seed},
                 {"planner", samplingPlannerName(options.planner)},
                 {"time_budget_s", options.time_budget},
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
                        {"ompl_status", plan.sampling.status},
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
                         {"max_violation", plan.optimizer.max_violation},
                         {"best_feasible_kept", plan.optimizer.best_feasible_kept},
                         {"stalled", plan.optimizer.stalled},
                         {"warm_start", plan.warm_start}};
  if (plan.trajectory) {
    const double straight_drift = plan.straight_figures.final_drift;
    report["trajectory"] = {{"base_mode", baseModeName(plan.base_mode)},
                            {"fallback", plan.fallback},
                            {"duration_s", plan.trajectory->duration()},
                            {"pregrasp_time_s", plan.pregrasp_time},
                            {"time_scale", plan.time_scale},
                            {"knots", planTrajectory(model, plan).knotCount()}};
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
         "figures of the plan, of the sampled path alone (rest-to-rest "
         "through its waypoints) and of straight "
         "joint-space interpolation between the plan's end "
         "configurations over the plan's duration; free-base "
         "drift from momentum conservation, held-base torque from "
         "inverse dynamics"}};
  }
  return report;
}

std::string planHistoryCsv(const Model& model, const CapturePlan& plan) {
  const TrajectorySamples& s = plan.plan_samples;
  std::ostringstream out;
  out.precision(10);
  out << "time_s";
  for (int j = 0; j < model.nj; ++j) out << "," << model.bodies[model.joint_body[j]].name << "_rad";
  out << ",drift_roll_rad,drift_pitch_rad,drift_yaw_rad,held_base_torque_Nm,"
         "clearance_m\n";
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

std::string planPlotScript(const Model& model, const CapturePlan& plan, const std::string& dir, double margin) {
  const std::string data = dir + "/history.csv";
  std::ostringstream g;
  g << "set terminal pngcairo size 1000,650 font 'sans,10'\nset datafile "
       "separator ','\nset grid\nset key outside right\n"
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
    << " base; held: the controller keeps it at zero)'\nset ylabel 'angle "
       "[mrad]'\nplot '"
    << data << "' using 1:($" << drift << "*1000) every ::1 with lines lw 2 title 'roll', '' using 1:($" << drift + 1
    << "*1000) every ::1 with lines lw 2 title 'pitch', '' using 1:($" << drift + 2
    << "*1000) every ::1 with lines lw 2 title 'yaw'\n";
  g << "set autoscale y\nset output '" << dir
    << "/base_torque.png'\nset title 'Base torque the attitude controller "
       "would need to hold the base'\n"
    << "set ylabel 'torque [N m]'\nplot '" << data << "' using 1:" << drift + 3
    << " every ::1 with lines lw 2 title '|T_B| (held base)'\n";
  g << "set output '" << dir
    << "/clearance.png'\nset title 'Minimum clearance over all body pairs "
       "(after the pre-grasp the tools may touch the target)'\n"
    << "set ylabel 'clearance [m]'\nset yrange [0:*]\nset arrow from graph 0, "
       "first "
    << margin << " to graph 1, first " << margin << " nohead dt 2 lc rgb 'red'\nplot '" << data
    << "' using 1:" << drift + 4 << " every ::1 with lines lw 2 title 'minimum clearance', " << margin
    << " with lines dt 2 lc rgb 'red' title 'margin'\n";
  return g.str();
}

}  // namespace srw
