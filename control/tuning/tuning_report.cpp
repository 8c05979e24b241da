#include "control/tuning/tuning_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "core/joint_trajectory.hpp"

namespace srw {
namespace {

using nlohmann::json;

json number(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

json vectorJson(const VecX& v) {
  json out = json::array();
  for (int i = 0; i < v.size(); ++i) out.push_back(number(v[i]));
  return out;
}

json gainsJson(const TrackingGains& gains) {
  auto matrix = [](const MatX& A) {
    // No evaluation finished inside the wall-time budget: there are no gains
    // (maxCoeff of an empty matrix would read nothing and crash).
    if (A.size() == 0) return json(nullptr);
    const bool diagonal = (A - MatX(A.diagonal().asDiagonal())).cwiseAbs().maxCoeff() == 0.0;
    if (diagonal) return json{{"diagonal", vectorJson(A.diagonal())}};
    json rows = json::array();
    for (int r = 0; r < A.rows(); ++r) rows.push_back(vectorJson(A.row(r).transpose()));
    return json{{"matrix", rows}};
  };
  return json{{"K", matrix(gains.K)}, {"Lambda", matrix(gains.Lambda)}};
}

// The figures of one full run.
json runJson(const SimulationResult& run) {
  json peak = json::object();
  double peak_base = 0.0, peak_joint = 0.0;
  int worst_sign_changes = 0;
  for (std::size_t i = 0; i < run.torques.actuators.size(); ++i) {
    const ActuatorSummary& a = run.torques.actuators[i];
    peak[a.name] = number(a.peak_applied);
    (i < 3 ? peak_base : peak_joint) = std::max(i < 3 ? peak_base : peak_joint, a.peak_applied);
    worst_sign_changes = std::max(worst_sign_changes, a.sign_changes);
  }
  std::string slowest;
  double slowest_time = -1.0;
  for (const CoordinateSummary& c : run.tracking.coordinates)
    if (std::isnan(c.settling_time) || c.settling_time > slowest_time) {
      slowest = c.name;
      slowest_time = std::isnan(c.settling_time) ? INFINITY : c.settling_time;
    }
  return json{{"status", statusName(run.status)},
              {"settling_time_s", number(run.tracking.settling_time)},
              {"slowest_coordinate", slowest},
              {"max_final_error_rad", number(run.tracking.max_final_error)},
              {"converged", run.tracking.converged},
              {"precision_time_s", number(run.tracking.precision_time)},
              {"limits_respected", run.torques.limits_respected},
              {"peak_torque_base_Nm", number(peak_base)},
              {"peak_torque_joints_Nm", number(peak_joint)},
              {"peak_torques_Nm", peak},
              {"saturated_fraction", number(run.torques.saturated_fraction)},
              {"sign_changes_total", run.torques.sign_changes},
              {"sign_changes_max_per_actuator", worst_sign_changes},
              {"V_increasing_steps", run.lyapunov.increasing_steps}};
}

json evaluationJson(const GainEvaluation& e) {
  return json{{"objective_s", number(e.objective)},
              {"penalty_s", number(e.penalty)},
              {"soft_settling_time_s", number(e.soft_settling_time)},
              {"settling_time_s", number(e.settling_time)},
              {"overshoot_fraction", number(e.overshoot)},
              {"sign_changes_max_per_actuator", e.max_sign_changes},
              {"feasible", e.feasible},
              {"settled", e.settled},
              {"message", e.message}};
}

json sideJson(const std::vector<SimulationResult>& runs, const GainEvaluation& evaluation, double settling,
              const TrackingGains& gains, const CommandShaping& shaping) {
  json out = runs.empty() ? json::object() : runJson(runs.front());
  out["settling_time_worst_case_s"] = number(settling);
  out["overshoot_fraction"] = number(evaluation.overshoot);
  out["within_horizon"] = evaluationJson(evaluation);
  out["gains"] = gainsJson(gains);
  out["shaping"] =
      shaping.enabled
          ? json{{"torque_fraction", shaping.torque_fraction},
                 {"intervals", shaping.intervals},
                 {"command_duration_s", runs.empty() ? json(nullptr) : number(runs.front().command.duration)}}
          : json("none");
  return out;
}

}  // namespace

double boundRatio(const TuningResult& result, const TuningBounds& bounds) {
  if (!bounds.per_axis.available || !(bounds.per_axis.time > 0.0)) return kNotANumber;
  return result.tuned_settling_time / bounds.per_axis.time;
}

nlohmann::json tuningReportJson(const Model& model, const Scenario& scenario, const TuningSettings& settings,
                             const TuningResult& result, const TuningBounds& bounds) {
  const std::vector<std::string> names = controlCoordinateNames(model);
  json report;
  report["format"] = "srw-tuning-report/1";
  report["scenario"] = {{"name", scenario.name}, {"source", scenario.source}, {"duration_s", scenario.simulation.duration}};
  report["status"] = tuningStatusName(result.status);
  report["message"] = result.message;
  report["budget_limited"] = result.budget_limited;

  json objective = {{"settling_band_rad", number(settings.settling_band.value_or(scenario.analysis.settling_band))},
                    {"precision_rad", number(settings.precision.value_or(scenario.analysis.precision))},
                    {"evaluation_duration_s", number(result.horizon)},
                    {"evaluation_duration", settings.evaluation_duration ? "given" : "auto"},
                    {"overshoot_limit_fraction", settings.overshoot_limit},
                    {"chatter_limit_per_actuator", settings.chatter_limit}};
  report["settings"] = {{"K", gainFreedomName(settings.K)},
                        {"Lambda", gainFreedomName(settings.Lambda)},
                        {"K_bounds", {settings.K_lower, settings.K_upper}},
                        {"Lambda_bounds", {settings.Lambda_lower, settings.Lambda_upper}},
                        {"shaping", settings.tune_shaping ? "tuned" : "fixed"},
                        {"torque_fraction_bounds", {settings.torque_fraction_lower, settings.torque_fraction_upper}},
                        {"objective", objective},
                        {"global", settings.global_algorithm},
                        {"local", settings.local_algorithm},
                        {"global_fraction", settings.global_fraction},
                        {"max_evaluations", settings.max_evaluations},
                        {"max_wall_time_s", settings.max_wall_time},
                        {"threads", settings.threads},
                        {"seed", result.seed}};

  json parameters = json::array();
  for (std::size_t p = 0; p < result.parameters.size(); ++p) {
    const GainParameter& parameter = result.parameters[p];
    json coordinates = json::array();
    for (int i : parameter.coordinates) coordinates.push_back(names[i]);
    parameters.push_back({{"name", parameter.name},
                          {"coordinates", coordinates},
                          {"bounds", {parameter.lower, parameter.upper}},
                          {"initial", p < result.initial_point.size() ? number(std::exp(result.initial_point[p])) : json(nullptr)},
                          {"tuned", p < result.tuned_point.size() ? number(std::exp(result.tuned_point[p])) : json(nullptr)}});
  }
  report["parameters"] = parameters;

  report["initial"] = sideJson(result.initial_runs, result.initial_evaluation, result.initial_settling_time,
                               result.initial_gains, result.initial_shaping);
  report["tuned"] = sideJson(result.tuned_runs, result.tuned_evaluation, result.tuned_settling_time, result.tuned_gains,
                             result.tuned_shaping);
  report["tuned"]["converged_all_cases"] = result.tuned_converged;
  report["tuned"]["limits_respected_all_cases"] = result.tuned_limits_respected;
  report["speedup"] = number(result.initial_settling_time / result.tuned_settling_time);

  json cases = json::array();
  for (std::size_t c = 0; c < result.cases.size(); ++c) {
    json entry = {{"name", result.cases[c].name}};
    if (c < result.initial_runs.size())
      entry["initial_settling_time_s"] = number(result.initial_runs[c].tracking.settling_time);
    if (c < result.tuned_runs.size()) {
      entry["tuned_settling_time_s"] = number(result.tuned_runs[c].tracking.settling_time);
      entry["tuned_max_final_error_rad"] = number(result.tuned_runs[c].tracking.max_final_error);
      entry["tuned_converged"] = result.tuned_runs[c].tracking.converged;
    }
    cases.push_back(entry);
  }
  report["cases"] = cases;

  json chains = json::array();
  for (const ChainSummary& chain : result.chains)
    chains.push_back({{"evaluations", chain.evaluations},
                      {"global_evaluations", chain.global_evaluations},
                      {"global_result", chain.global_result},
                      {"local_result", chain.local_result},
                      {"local_runs", chain.local_runs},
                      {"local_horizon_s", number(chain.local_horizon)},
                      {"budget_limited", chain.budget_limited},
                      {"first_failed_run", chain.first_failure},
                      {"best_objective_s", number(chain.best_objective)},
                      {"best_settling_time_s", number(chain.best_settling_time)}});
  report["search"] = {{"evaluations", result.total_evaluations},
                      {"evaluations_per_second", number(result.total_evaluations / result.search_wall_time)},
                      {"search_wall_time_s", number(result.search_wall_time)},
                      {"wall_time_s", number(result.wall_time)},
                      {"budget_limited", result.budget_limited},
                      {"chains", chains}};

  json bound = json::object();
  const SettlingBound& per_axis = bounds.per_axis;
  json axes = json::array();
  for (const AxisSettlingBound& axis : per_axis.axes)
    axes.push_back({{"coordinate", axis.name},
                    {"distance_rad", number(axis.distance)},
                    {"momentum_distance", number(axis.momentum_distance)},
                    {"effective_inertia_kg_m2", number(axis.effective_inertia)},
                    {"force_limit_Nm", number(axis.force_limit)},
                    {"time_s", number(axis.time)}});
  bound["per_axis"] = {{"available", per_axis.available},
                       {"reason", per_axis.reason},
                       {"time_s", number(per_axis.available ? per_axis.time : kNotANumber)},
                       {"limiting_coordinate", per_axis.limiting_axis >= 0 ? per_axis.axes[per_axis.limiting_axis].name : ""},
                       {"base_axes_time_s", number(per_axis.available ? per_axis.base_time : kNotANumber)},
                       {"kind", "per coordinate, bang-bang over the generalised-momentum distance along the straight "
                                "path (settling_bound.hpp): base axes the angular momentum bound, joints an estimate"},
                       {"axes", axes}};
  const TimeOptimalResult& optimal = bounds.time_optimal;
  bound["time_optimal"] = {{"attempted", optimal.attempted},
                           {"solved", optimal.solved},
                           {"status", optimal.status},
                           {"time_s", number(optimal.time)},
                           {"iterations", optimal.iterations},
                           {"wall_time_s", number(optimal.wall_time)},
                           {"torque_violation", number(optimal.torque_violation)},
                           {"max_torque_ratio_between_nodes", number(bounds.time_optimal_check.max_torque_ratio)},
                           {"dynamics_violation", number(optimal.dynamics_violation)},
                           {"kind", "minimum-time rest-to-rest manoeuvre of the control model, Ipopt (time_optimal.hpp)"}};
  bound["tuned_over_per_axis_bound"] = number(boundRatio(result, bounds));
  bound["tuned_over_base_axes_bound"] =
      number(per_axis.available && per_axis.base_time > 0.0 ? result.tuned_settling_time / per_axis.base_time : kNotANumber);
  bound["tuned_over_time_optimal"] =
      number(optimal.solved ? result.tuned_settling_time / optimal.time : kNotANumber);
  report["bound"] = bound;
  return report;
}

std::string convergenceCsv(const TuningResult& result) {
  std::string out = "chain,index,stage,objective_s,settling_time_s,feasible,best_objective_s,best_settling_time_s\n";
  int chain = -1;
  double best_objective = 0.0, best_settling = kNotANumber;
  char buffer[256];
  auto format = [](double value) -> std::string {
    if (!std::isfinite(value)) return "";
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", value);
    return text;
  };
  for (const EvaluationRecord& e : result.evaluations) {
    if (e.chain != chain) {
      chain = e.chain;
      best_objective = e.objective;
      best_settling = kNotANumber;
    }
    best_objective = std::min(best_objective, e.objective);
    if (e.feasible && !(e.settling_time >= best_settling)) best_settling = e.settling_time;
    std::snprintf(buffer, sizeof buffer, "%d,%d,%s,%s,%s,%d,%s,%s\n", e.chain, e.index, e.global ? "global" : "local",
                  format(e.objective).c_str(), format(e.settling_time).c_str(), e.feasible ? 1 : 0,
                  format(best_objective).c_str(), format(best_settling).c_str());
    out += buffer;
  }
  return out;
}

std::string convergencePlotScript(const TuningResult& result, const std::string& directory,
                                  const std::string& csv_name, const std::string& png_name) {
  int chains = 0;
  for (const EvaluationRecord& e : result.evaluations) chains = std::max(chains, e.chain + 1);
  const std::string data = "'" + directory + "/" + csv_name + "'";
  std::string s =
      "set terminal pngcairo size 1000,900 font 'sans,11' linewidth 1.5\n"
      "set output '" + directory + "/" + png_name + "'\n"
      "set datafile separator ','\n"
      "set datafile missing ''\n"
      "set grid\nset key right top box opaque\n"
      "set multiplot layout 2,1\n"
      "set title 'gain tuning: objective (smooth settling surrogate + penalties) per evaluation'\n"
      "set xlabel 'evaluation (within its chain)'\nset ylabel 'objective [s]'\nset logscale y\n"
      "set xrange [0:*]\n";  // a fixed end: no empty-range warning for a one-evaluation chain
  s += "plot ";
  for (int c = 0; c < chains; ++c) {
    const std::string selected = "(column(1) == " + std::to_string(c) + " ? ";
    s += std::string(c ? ", " : "") + data + " using " + selected + "column(2) : 1/0):4 every ::1 with points pt 7 ps 0.4 title 'chain " +
         std::to_string(c) + "', " + data + " using " + selected + "column(2) : 1/0):7 every ::1 with steps lw 2 title 'chain " +
         std::to_string(c) + " best'";
  }
  s += "\nunset logscale y\n"
       "set title 'best true settling time so far (feasible: settled, overshoot and chatter within limits)'\n"
       "set ylabel 'settling time [s]'\nset yrange [0:*]\n";
  s += "plot ";
  for (int c = 0; c < chains; ++c) {
    const std::string selected = "(column(1) == " + std::to_string(c) + " ? ";
    s += std::string(c ? ", " : "") + data + " using " + selected + "column(2) : 1/0):8 every ::1 with steps lw 2 title 'chain " +
         std::to_string(c) + "'";
  }
  s += "\nunset multiplot\n";
  return s;
}

}  // namespace srw
