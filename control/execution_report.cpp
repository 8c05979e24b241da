#include "control/execution_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "core/joint_trajectory.hpp"

namespace srw {
namespace {

using nlohmann::json;

json number(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }
json vector3(const Vec3& v) { return json::array({number(v[0]), number(v[1]), number(v[2])}); }

class CsvWriter {
 public:
  void field(double value) {
    if (!first_) text_ += ',';
    first_ = false;
    if (std::isnan(value)) {
      text_ += "nan";
      return;
    }
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.12g", value);
    text_ += buffer;
  }
  void field(const std::string& name) {
    if (!first_) text_ += ',';
    first_ = false;
    text_ += name;
  }
  void endRow() {
    text_ += '\n';
    first_ = true;
  }
  std::string& text() { return text_; }

 private:
  std::string text_;
  bool first_ = true;
};

const char* plantName(PlantKind plant) { return plant == PlantKind::FullNonlinear ? "full" : "control_model"; }
const char* integratorName(IntegratorKind integrator) {
  return integrator == IntegratorKind::RungeKutta4 ? "rk4" : "dormand_prince";
}

json matrixJson(const MatX& A) {
  const bool diagonal = (A - MatX(A.diagonal().asDiagonal())).cwiseAbs().maxCoeff() == 0.0;
  if (diagonal) {
    const VecX d = A.diagonal();  // a strided view: copy it before taking data()
    return json{{"diagonal", std::vector<double>(d.data(), d.data() + d.size())}};
  }
  json rows = json::array();
  for (int r = 0; r < A.rows(); ++r) {
    json row = json::array();
    for (int c = 0; c < A.cols(); ++c) row.push_back(A(r, c));
    rows.push_back(row);
  }
  return json{{"matrix", rows}};
}

// gnuplot column numbers (1-based) of historyCsv.
struct Columns {
  int n;
  int coordinate(int i) const { return 2 + 4 * i; }
  int error(int i) const { return 5 + 4 * i; }
  int applied(int i) const { return 3 + 4 * n + 2 * i; }
  int commanded(int i) const { return 2 + 4 * n + 2 * i; }
  int V() const { return 2 + 6 * n; }
  int maxAttitudeError() const { return 3 + 6 * n; }
  int armMaxError(int arm) const { return 4 + 6 * n + arm; }
};

}  // namespace

std::string historyCsv(const Model& model, const SimulationResult& result) {
  const int n = 3 + model.nj;
  const std::vector<std::string> coordinates = controlCoordinateNames(model);
  const std::vector<std::string> actuators = actuatorNames(model);
  CsvWriter csv;
  csv.text().reserve(result.history.size() * static_cast<std::size_t>(n) * 6 * 16 + 4096);
  csv.field(std::string("time_s"));
  for (const std::string& name : coordinates) {
    csv.field(name + "_rad");
    csv.field(name + "_rate_rad_s");
    csv.field(name + "_ref_rad");
    csv.field(name + "_error_rad");
  }
  for (int i = 0; i < n; ++i) {
    const std::string name = i < 3 ? actuators[i] : actuators[i] + "_torque";
    csv.field(name + "_cmd_Nm");
    csv.field(name + "_Nm");
  }
  csv.field(std::string("V"));
  csv.field(std::string("max_attitude_error_rad"));
  for (const Arm& arm : model.arms) csv.field(arm.name + "_max_error_rad");
  const std::pair<const char*, const char*> momenta[] = {
      {"linear_momentum", "_kg_m_s"}, {"angular_momentum", "_kg_m2_s"}, {"angular_impulse", "_kg_m2_s"}};
  for (const auto& [quantity, unit] : momenta)
    for (const char* axis : {"_x", "_y", "_z"}) csv.field(std::string(quantity) + axis + unit);
  csv.field(std::string("kinetic_energy_J"));
  for (const char* axis : {"base_position_x_m", "base_position_y_m", "base_position_z_m"}) csv.field(std::string(axis));
  csv.endRow();

  for (const HistorySample& sample : result.history) {
    csv.field(sample.time);
    for (int i = 0; i < n; ++i) {
      csv.field(sample.theta[i]);
      csv.field(sample.theta_dot[i]);
      csv.field(sample.reference[i]);
      csv.field(sample.error[i]);
    }
    for (int i = 0; i < n; ++i) {
      csv.field(sample.commanded[i]);
      csv.field(sample.applied[i]);
    }
    csv.field(sample.V);
    csv.field(sample.error.head<3>().cwiseAbs().maxCoeff());
    for (const Arm& arm : model.arms)
      csv.field(sample.error.segment(3 + arm.first_joint, arm.bodies.size()).cwiseAbs().maxCoeff());
    for (const Vec3* v : {&sample.linear_momentum, &sample.angular_momentum, &sample.angular_impulse})
      for (int a = 0; a < 3; ++a) csv.field((*v)[a]);
    csv.field(sample.kinetic_energy);
    for (int a = 0; a < 3; ++a) csv.field(sample.base_position[a]);
    csv.endRow();
  }
  return std::move(csv.text());
}

nlohmann::json summaryJson(const Model& model, const Scenario& scenario, const SimulationResult& result) {
  json coordinates = json::array();
  for (const CoordinateSummary& c : result.tracking.coordinates)
    coordinates.push_back({{"name", c.name},
                           {"initial_error_rad", number(c.initial_error)},
                           {"final_error_rad", number(c.final_error)},
                           {"peak_error_rad", number(c.peak_error)},
                           {"settling_time_s", number(c.settling_time)}});
  json actuators = json::array();
  double peak_base = 0.0, peak_joint = 0.0;
  int sign_changes_raw = 0;
  for (std::size_t i = 0; i < result.torques.actuators.size(); ++i) {
    const ActuatorSummary& a = result.torques.actuators[i];
    actuators.push_back({{"name", a.name},
                         {"limit_Nm", number(a.limit)},
                         {"peak_commanded_Nm", number(a.peak_commanded)},
                         {"peak_applied_Nm", number(a.peak_applied)},
                         {"saturated_fraction", a.saturated_fraction},
                         {"sign_changes", a.sign_changes},
                         {"sign_changes_raw", a.sign_changes_raw}});
    (i < 3 ? peak_base : peak_joint) = std::max(i < 3 ? peak_base : peak_joint, a.peak_applied);
    sign_changes_raw += a.sign_changes_raw;
  }
  const ControllerSettings& controller = scenario.controller;
  const SimulationSettings& simulation = scenario.simulation;
  const bool full = simulation.plant == PlantKind::FullNonlinear;
  json summary = {
      {"format", "srw-execution-summary/1"},
      {"scenario", scenario.name},
      {"scenario_file", scenario.source},
      {"robot", model.name},
      {"robot_file", scenario.robot_file},
      {"status", statusName(result.status)},
      {"message", result.message},
      {"settings",
       {{"plant", plantName(simulation.plant)},
        {"integrator", integratorName(simulation.integrator)},
        {"step_s", simulation.integrator == IntegratorKind::RungeKutta4 ? number(simulation.step) : json(nullptr)},
        {"tolerances",
         {{"relative", simulation.adaptive.relative_tolerance}, {"absolute", simulation.adaptive.absolute_tolerance}}},
        {"duration_s", simulation.duration},
        {"control_period_s", controller.period},
        {"model_update_interval_s", controller.model_update_interval},
        {"control_model", controlModelName(controller.model_kind)},
        {"reference", scenario.reference.isTrajectory() ? "trajectory" : "setpoint"},
        {"K", matrixJson(controller.gains.K)},
        {"Lambda", matrixJson(controller.gains.Lambda)},
        {"shaping", controller.shaping.enabled ? json{{"torque_fraction", controller.shaping.torque_fraction},
                                                      {"intervals", controller.shaping.intervals}}
                                               : json("none")},
        {"settling_band_rad", scenario.analysis.settling_band},
        {"precision_rad", scenario.analysis.precision},
        {"sign_change_deadband_Nm", scenario.analysis.sign_change_deadband}}},
      {"end_time_s", result.end_time},
      {"converged", result.tracking.converged},
      {"max_final_error_rad", number(result.tracking.max_final_error)},
      {"max_final_attitude_error_rad", number(result.tracking.max_final_attitude_error)},
      {"max_final_joint_error_rad", number(result.tracking.max_final_joint_error)},
      {"settling_time_s", number(result.tracking.settling_time)},
      {"precision_reached_s", number(result.tracking.precision_time)},
      {"command_duration_s", number(result.command.duration)},
      {"command_peak_torque_fraction", number(result.command.peak_torque_fraction)},
      {"limits_respected", result.torques.limits_respected},
      {"peak_base_torque_Nm", peak_base},
      {"peak_joint_torque_Nm", peak_joint},
      {"saturated_fraction", result.torques.saturated_fraction},
      {"sign_changes", result.torques.sign_changes},
      {"sign_changes_raw", sign_changes_raw},
      {"error_integral_rad_s", result.tracking.error_integral},
      {"time_weighted_error_integral_rad_s2", result.tracking.time_weighted_error_integral},
      {"lyapunov",
       {{"V_initial", result.lyapunov.initial_value},
        {"V_final", result.lyapunov.final_value},
        {"steps", result.lyapunov.steps},
        {"increasing_steps", result.lyapunov.increasing_steps},
        {"increasing_unsaturated_steps", result.lyapunov.increasing_unsaturated_steps},
        {"max_increase", result.lyapunov.max_increase},
        {"max_relative_increase", result.lyapunov.max_relative_increase},
        {"note",
         "V = 1/2 s^T K s between consecutive control instants; non-increasing on the control model "
         "(unsaturated), deviations here come from the plant/model mismatch, the hold and saturation"}}},
      {"momentum",
       {{"linear_drift_kg_m_s", full ? number(result.momentum.linear_drift) : json(nullptr)},
        {"angular_balance_drift_kg_m2_s", full ? number(result.momentum.angular_balance_drift) : json(nullptr)},
        {"linear_initial_kg_m_s", vector3(result.momentum.linear_initial)},
        {"angular_initial_kg_m2_s", vector3(result.momentum.angular_initial)},
        {"angular_final_kg_m2_s", vector3(result.momentum.angular_final)},
        {"note",
         "linear drift = max |P(t) - P(0)| (no force on the base); angular balance drift = "
         "max |L(t) - L(0) - integral R_IB T_B dt| (L about the system centre of mass, inertial)"}}},
      {"wall_time_s", result.cost.wall_time},
      {"real_time_factor", number(result.cost.real_time_factor)},
      {"rhs_evaluations", result.cost.rhs_evaluations},
      {"integrator_steps", result.cost.integrator_steps},
      {"rejected_steps", result.cost.rejected_steps},
      {"control_updates", result.cost.control_updates},
      {"model_updates", result.cost.model_updates},
      {"coordinates", coordinates},
      {"actuators", actuators},
      {"flags", runQualityFlags(scenario, result)},
      {"units", "SI: rad, rad/s, N m, s, kg m/s, kg m^2/s; attitude = roll, pitch, yaw of R_IB = Rz Ry Rx"}};
  return summary;
}

std::vector<std::string> runQualityFlags(const Scenario& scenario, const SimulationResult& result) {
  std::vector<std::string> flags;
  const double seconds = std::max(result.end_time, 1e-300);
  char text[256];
  for (const ActuatorSummary& a : result.torques.actuators) {
    const double rate = a.sign_changes / seconds;
    if (rate > kChatterSignChangesPerSecond) {
      std::snprintf(text, sizeof text, "chatter: %s changed sign %d times in %.3g s (%.3g per second, limit %.3g)",
                    a.name.c_str(), a.sign_changes, result.end_time, rate, kChatterSignChangesPerSecond);
      flags.push_back(text);
    }
  }
  // The largest error over the controlled coordinates, at the start and at
  // the end: one coordinate may grow while the others converge (coupling
  // moves the joints the law does not drive yet); the largest may not.
  const bool attitude_free = !scenario.controller.attitude_control;
  const CoordinateSummary* initial = nullptr;
  const CoordinateSummary* final = nullptr;
  for (std::size_t i = 0; i < result.tracking.coordinates.size(); ++i) {
    if (attitude_free && i < 3) continue;  // reported only, not controlled
    const CoordinateSummary& c = result.tracking.coordinates[i];
    if (!initial || c.initial_error > initial->initial_error) initial = &c;
    if (!final || !(c.final_error <= final->final_error)) final = &c;
  }
  if (initial && final && !(final->final_error <= std::max(initial->initial_error, scenario.analysis.settling_band))) {
    std::snprintf(text, sizeof text, "error grew: the largest error went from %.3g rad (%s) to %.3g rad (%s)",
                  initial->initial_error, initial->name.c_str(), final->final_error, final->name.c_str());
    flags.push_back(text);
  }
  return flags;
}

std::vector<PlotFile> plotFiles(const Model& model, int arm) {
  const std::string a = model.arms.at(arm).name;
  return {{"attitude.png", "base attitude (paper fig. 2)"},
          {a + "_joints_1_3_5.png", "joints 1, 3, 5 of " + a + " (paper fig. 3)"},
          {"base_torque.png", "base torque (paper fig. 4)"},
          {a + "_joint_torques.png", "joint torques of " + a + " (paper fig. 5)"},
          {"lyapunov.png", "Lyapunov function V(t), log scale"},
          {"error_log.png", "errors from the reference, log scale"}};
}

std::string plotScript(const Model& model, const Scenario& scenario, const std::string& directory,
                       const std::string& csv_name, int arm_index) {
  const int n = 3 + model.nj;
  const Columns column{n};
  const Arm& arm = model.arms.at(arm_index);
  const std::vector<PlotFile> files = plotFiles(model, arm_index);
  const ActuatorLimits& limits = scenario.controller.limits;
  // Enhanced text would take the '_' of a name like paper_tuned as a subscript.
  std::string title_prefix;
  for (char c : scenario.name) title_prefix += c == '_' ? std::string("\\_") : std::string(1, c);
  title_prefix += ": ";

  // gnuplot re-reads the data file for every curve; the history is wide, so
  // the columns the plots use are read once into in-memory datablocks
  // (at most 13 columns besides time each: gnuplot's `using` limit).
  struct Curve {
    int csv_column;
    std::string expression;  // '@' stands for the column
    std::string title;
    std::string style = "with lines";
  };
  std::vector<int> needed;
  auto use = [&](int csv_column) {
    if (std::find(needed.begin(), needed.end(), csv_column) == needed.end()) needed.push_back(csv_column);
  };
  std::vector<std::vector<Curve>> plots(files.size());
  for (int i = 0; i < 3; ++i) {
    static const char* const names[3] = {"roll", "pitch", "yaw"};
    static const char* const torques[3] = {"T_x", "T_y", "T_z"};
    plots[0].push_back({column.coordinate(i), "$@*rad2deg", names[i]});
    plots[2].push_back({column.applied(i), "$@", torques[i]});
    plots[5].push_back({column.error(i), "pos(abs($@))", std::string("base ") + names[i]});
  }
  for (int j : {0, 2, 4})
    if (j < static_cast<int>(arm.bodies.size()))
      plots[1].push_back({column.coordinate(3 + arm.first_joint + j), "$@*rad2deg", "joint " + std::to_string(j + 1)});
  // With shaping the law tracks a command, not the set-point: draw it dashed
  // beside each angle, in the same colour.
  if (scenario.controller.shaping.enabled) {
    for (int p : {0, 1}) {
      std::vector<Curve> with_commands;
      for (std::size_t c = 0; c < plots[p].size(); ++c) {
        Curve measured = plots[p][c], command = measured;
        measured.style = "with lines lc " + std::to_string(c + 1);
        command.csv_column = measured.csv_column + 2;  // <name>_ref_rad
        command.title = measured.title + " command";
        command.style = "with lines dt 2 lc " + std::to_string(c + 1);
        with_commands.push_back(measured);
        with_commands.push_back(command);
      }
      plots[p] = with_commands;
    }
  }
  double joint_limit = 0.0;
  for (std::size_t j = 0; j < arm.bodies.size(); ++j) {
    const int i = 3 + arm.first_joint + static_cast<int>(j);
    joint_limit = std::max(joint_limit, limits.torque[i]);
    plots[3].push_back({column.applied(i), "$@", "joint " + std::to_string(j + 1)});
  }
  plots[4].push_back({column.V(), "pos($@)", "V"});
  for (std::size_t a = 0; a < model.arms.size(); ++a)
    plots[5].push_back({column.armMaxError(static_cast<int>(a)), "pos($@)", "max joint error, " + model.arms[a].name});
  for (const auto& plot : plots)
    for (const Curve& curve : plot) use(curve.csv_column);

  constexpr int kPerBlock = 13;
  std::string s =
      "set terminal pngcairo size 1000,620 font 'sans,11' linewidth 1.5\n"
      "set datafile separator ','\n";
  for (std::size_t first = 0; first < needed.size(); first += kPerBlock) {
    s += "set table $D" + std::to_string(first / kPerBlock) + "\nplot '" + directory + "/" + csv_name + "' using 1";
    for (std::size_t k = first; k < std::min(needed.size(), first + kPerBlock); ++k) s += ":" + std::to_string(needed[k]);
    s += " every ::1 with table\nunset table\n";
  }
  auto source = [&](const Curve& curve) {
    const std::size_t k = std::find(needed.begin(), needed.end(), curve.csv_column) - needed.begin();
    std::string expression = curve.expression;
    expression.replace(expression.find('@'), 1, std::to_string(2 + k % kPerBlock));
    return "$D" + std::to_string(k / kPerBlock) + " using 1:(" + expression + ") " + curve.style + " title '" +
           curve.title + "'";
  };
  auto plotCommand = [&](const std::vector<Curve>& curves, const std::string& extra) {
    std::string command = "plot ";
    for (std::size_t c = 0; c < curves.size(); ++c) command += (c ? ", " : "") + source(curves[c]);
    return command + extra + "\n";
  };
  auto limitLines = [](double limit) -> std::string {
    if (!std::isfinite(limit) || limit <= 0.0) return "";
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, ", %.10g with lines dt 2 lc rgb 'gray40' title 'limit', %.10g with lines dt 2 "
                  "lc rgb 'gray40' notitle", limit, -limit);
    return buffer;
  };
  auto output = [&](std::size_t k, const std::string& title, const std::string& ylabel) {
    return "set output '" + directory + "/" + files[k].name + "'\nset title '" + title_prefix + title +
           "'\nset ylabel '" + ylabel + "'\n";
  };

  s += "set datafile separator whitespace\nset grid\nset key right top box opaque\n"
       "set xlabel 'time [s]'\nrad2deg = 180.0/pi\nset offsets 0, 0, graph 0.05, graph 0.05\n"
       "pos(x) = (x > 0 ? x : 1/0)\n";
  // The paper's figures 2-5.
  s += output(0, "base attitude (roll, pitch, yaw of R_{IB} = R_z R_y R_x)", "angle [deg]") + plotCommand(plots[0], "");
  s += output(1, "joint angles of " + arm.name, "joint angle [deg]") + plotCommand(plots[1], "");
  const double base_limit = std::max({limits.torque[0], limits.torque[1], limits.torque[2]});
  const bool no_base_torque = !scenario.controller.attitude_control || base_limit == 0.0;
  s += output(2, no_base_torque ? "base torque T_B (none: free base)" : "base torque T_B (applied, base axes)",
              "torque [N m]");
  if (no_base_torque) s += "set yrange [-1:1]\n";
  s += plotCommand(plots[2], limitLines(base_limit));
  if (no_base_torque) s += "set yrange [*:*]\n";
  s += output(3, "joint torques of " + arm.name + " (applied)", "torque [N m]") +
       plotCommand(plots[3], limitLines(joint_limit));
  // V and the errors, log scale.
  s += "set logscale y\nset format y '10^{%L}'\n";
  s += output(4, "Lyapunov function V = 1/2 s^T K s", "V [rad^2/s^3]") + plotCommand(plots[4], "");
  char precision[160];
  std::snprintf(precision, sizeof precision, ", %.6g with lines dt 2 lc rgb 'gray40' title 'precision %.3g rad'",
                scenario.analysis.precision, scenario.analysis.precision);
  s += output(5, scenario.controller.shaping.enabled ? "errors from the set-point (the law tracks the shaped command)"
                                                      : "tracking errors |e| = |{/Symbol Q}_d - {/Symbol Q}|",
              "|error| [rad]") +
       plotCommand(plots[5], precision);
  s += "unset logscale y\nset format y '%g'\n";
  return s;
}

}  // namespace srw
