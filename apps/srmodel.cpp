// srmodel: inspect a robot file, evaluate its dynamics at a state, export it
// to MJCF/URDF, and run a free-drift simulation. See --help.
#include <CLI/CLI.hpp>
#include <Eigen/Eigenvalues>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <unistd.h>

#include "apps/support/app_main.hpp"
#include "apps/support/gnuplot.hpp"
#include "core/dynamics.hpp"
#include "core/free_floating.hpp"
#include "core/input_bounds.hpp"
#include "core/kinematics.hpp"
#include "core/model_export.hpp"
#include "core/output_file.hpp"
#include "core/robot_file.hpp"
#include "core/robot_file_export.hpp"
#include "core/urdf_import.hpp"
#include "core/rotation.hpp"
#include "core/state_file.hpp"

namespace {

using namespace srw;
using nlohmann::json;

json toJson(const Vec3& v) { return json::array({v[0], v[1], v[2]}); }

void printSummary(const Model& model, std::ostream& out) {
  Data data(model);
  const VecX q = neutralConfiguration(model);
  forwardKinematics(model, data, q);
  char line[256];
  out << "robot " << model.name << " (" << model.source << ")\n";
  out << "  bodies " << model.bodies.size() << ", arms " << model.arms.size() << ", joints " << model.nj
      << "; nq = " << model.nq << " (base position, quaternion w x y z, joints), nv = " << model.nv
      << " (v_IB, w_IB_B, joint rates)\n";
  std::snprintf(line, sizeof line, "  total mass %.6g kg\n", model.total_mass);
  out << line;
  const Vec3 com = centerOfMass(model, data);
  std::snprintf(line, sizeof line, "  system centre of mass, all joints at zero: [%.6f, %.6f, %.6f] m (base frame)\n",
                com[0], com[1], com[2]);
  out << line;
  for (std::size_t a = 0; a < model.arms.size(); ++a) {
    const Arm& arm = model.arms[a];
    const Vec3 p = toolPose(model, data, static_cast<int>(a)).translation();
    std::snprintf(line, sizeof line, "  arm %s: %zu joints (velocity indices %d..%zu), tool at zero [%.4f, %.4f, %.4f] m\n",
                  arm.name.c_str(), arm.bodies.size(), 6 + arm.first_joint, 6 + arm.first_joint + arm.bodies.size() - 1,
                  p[0], p[1], p[2]);
    out << line;
  }
  out << "  body                 mass [kg]   centre of mass [m] (own frame)      principal central inertia [kg m^2]\n";
  for (const Body& body : model.bodies) {
    const Vec3 moments = Eigen::SelfAdjointEigenSolver<Mat3>(body.I_Cm_L).eigenvalues();
    std::snprintf(line, sizeof line, "  %-18s %10.4f   [%8.4f %8.4f %8.4f]   [%10.5g %10.5g %10.5g]\n",
                  body.name.c_str(), body.mass, body.p_LCm[0], body.p_LCm[1], body.p_LCm[2], moments[0], moments[1],
                  moments[2]);
    out << line;
  }
}

json evaluate(const Model& model, const RobotState& state) {
  Data data(model);
  json result;
  const MatX& M = massMatrix(model, data, state.q);
  json rows = json::array();
  for (int r = 0; r < M.rows(); ++r) {
    json row = json::array();
    for (int c = 0; c < M.cols(); ++c) row.push_back(M(r, c));
    rows.push_back(row);
  }
  result["M"] = rows;
  const VecX& Q_N = nonlinearEffects(model, data, state.q, state.u);
  result["Q_N"] = std::vector<double>(Q_N.data(), Q_N.data() + Q_N.size());
  const Momentum h = momentum(model, data, state.q, state.u);
  result["linear_momentum"] = toJson(h.linear);
  result["angular_momentum"] = toJson(h.angular_about_com);
  result["center_of_mass"] = toJson(h.com);
  result["kinetic_energy"] = kineticEnergy(model, data, state.q, state.u);
  forwardKinematics(model, data, state.q);
  json tools = json::array();
  for (std::size_t a = 0; a < model.arms.size(); ++a) {
    const Eigen::Isometry3d X = toolPose(model, data, static_cast<int>(a));
    json rotation = json::array();
    for (int r = 0; r < 3; ++r) rotation.push_back(json::array({X.linear()(r, 0), X.linear()(r, 1), X.linear()(r, 2)}));
    tools.push_back({{"arm", model.arms[a].name}, {"position", toJson(X.translation())}, {"rotation", rotation}});
  }
  result["tools"] = tools;
  result["ordering"] = "u = [v_IB (inertial), w_IB_B (base frame), joint rates arm-major]; SI units";
  return result;
}

// Drift sampling interval [s], and the longest drift run without
// --allow-long-run [s] (~30 000 samples at tolerance 1e-11: minutes).
constexpr double kDriftSample = 0.02;
constexpr double kDriftBudget = 600.0;

// Free drift: no force on the base, zero joint torques, from the given state.
int drift(const Model& model, const RobotState& state, double duration, const std::string& output_dir, bool quiet) {
  StagedDirectory out(output_dir);
  Data data(model);
  const VecX Q = VecX::Zero(model.nv);
  VecX y = stackState(state.q, state.u);
  AdaptiveOptions options;
  options.relative_tolerance = 1e-11;
  options.absolute_tolerance = 1e-13;
  options.max_step = 0.05;
  DormandPrince integrator(options);
  const auto f = freeFloatingRightHandSide(model, data, Q);

  std::ostringstream csv;
  csv.precision(12);
  csv << "time_s,roll_rad,pitch_rad,yaw_rad,p_x_m,p_y_m,p_z_m,kinetic_energy_J,"
         "P_x,P_y,P_z,L_x,L_y,L_z,energy_change_relative,angular_momentum_change_relative\n";
  Momentum h0 = momentum(model, data, state.q, state.u);
  const double T0 = kineticEnergy(model, data, state.q, state.u);
  double worst_energy = 0.0, worst_linear = 0.0, worst_angular = 0.0;
  auto record = [&](double t, const VecX& y_now) {
    const auto q = y_now.head(model.nq);
    const auto u = y_now.tail(model.nv);
    const Vec3 rpy = rollPitchYawFromRotation(baseRotation(q));
    const Momentum h = momentum(model, data, q, u);
    const double T = kineticEnergy(model, data, q, u);
    worst_energy = std::max(worst_energy, std::abs(T - T0));
    worst_linear = std::max(worst_linear, (h.linear - h0.linear).norm());
    worst_angular = std::max(worst_angular, (h.angular_about_com - h0.angular_about_com).norm());
    csv << t << ',' << rpy[0] << ',' << rpy[1] << ',' << rpy[2] << ',' << q[0] << ',' << q[1] << ',' << q[2] << ','
        << T << ',' << h.linear[0] << ',' << h.linear[1] << ',' << h.linear[2] << ',' << h.angular_about_com[0]
        << ',' << h.angular_about_com[1] << ',' << h.angular_about_com[2] << ','
        << (T0 > 0 ? (T - T0) / T0 : T - T0) << ','
        << (h.angular_about_com - h0.angular_about_com).norm() / std::max(h0.angular_about_com.norm(), 1e-300)
        << '\n';
  };
  record(0.0, y);
  const auto start = std::chrono::steady_clock::now();
  const bool show_progress = !quiet && isatty(fileno(stderr));
  const double sample = kDriftSample;
  AdaptiveResult total;
  for (int k = 1; k * sample <= duration + 1e-12; ++k) {
    const AdaptiveResult r = integrator.integrate(f, (k - 1) * sample, k * sample, y, freeFloatingProjection(model));
    total.accepted_steps += r.accepted_steps;
    total.evaluations += r.evaluations;
    if (r.status != AdaptiveResult::Status::Success) throw std::runtime_error("integrator failed");
    record(k * sample, y);
    if (show_progress && k % 50 == 0) std::fprintf(stderr, "\rsrmodel: drift %5.1f / %.1f s", k * sample, duration);
  }
  if (show_progress) std::fprintf(stderr, "\n");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  writeFileAtomically(out.file("drift.csv"), csv.str());

  const Vec3 rpy_end = rollPitchYawFromRotation(baseRotation(y.head(model.nq)));
  json summary = {
      {"duration_s", duration},
      {"integrator", "Dormand-Prince 5(4), rtol 1e-11, atol 1e-13"},
      {"accepted_steps", total.accepted_steps},
      {"right_hand_side_evaluations", total.evaluations},
      {"wall_time_s", wall},
      {"final_base_rpy_rad", toJson(rpy_end)},
      {"kinetic_energy_J", T0},
      {"max_kinetic_energy_drift_relative", T0 > 0 ? worst_energy / T0 : worst_energy},
      {"max_linear_momentum_drift_kg_m_s", worst_linear},
      {"max_angular_momentum_drift_kg_m2_s", worst_angular},
      {"initial_linear_momentum", toJson(h0.linear)},
      {"initial_angular_momentum_about_com", toJson(h0.angular_about_com)}};
  writeJsonAtomically(out.file("drift_summary.json"), summary);

  std::string error;
  const std::string dir = out.path();
  const std::string script =
      "set terminal pngcairo size 900,600 font 'sans,10'\nset datafile separator ','\nset grid\n"
      "set output '" + dir + "/drift_attitude.png'\n"
      "set title 'Free drift: base attitude (no base torque, zero joint torques)'\n"
      "set xlabel 'time [s]'\nset ylabel 'angle [deg]'\n"
      "plot '" + dir + "/drift.csv' using 1:($2*180/pi) every ::1 with lines lw 2 title 'roll', "
      "'' using 1:($3*180/pi) every ::1 with lines lw 2 title 'pitch', "
      "'' using 1:($4*180/pi) every ::1 with lines lw 2 title 'yaw'\n"
      "set output '" + dir + "/drift_conservation.png'\n"
      "set title 'Free drift: conservation (change from t = 0)'\n"
      "set ylabel 'relative change'\nset format y '%.1e'\nset yrange [*<-1e-12:1e-12<*]\n"
      "plot '" + dir + "/drift.csv' using 1:15 every ::1 with lines lw 2 title 'kinetic energy', "
      "'' using 1:16 every ::1 with lines lw 2 title '|angular momentum change| / |L(0)|'\n";
  const bool plotted = apps::runGnuplot(script, error);
  out.commit(OutputCommit::completes_the_run);
  if (!quiet) {
    std::printf("srmodel: free drift %.1f s: energy drift %.2e relative, linear momentum drift %.2e kg m/s, "
                "angular %.2e kg m^2/s, base turned to rpy [%.4f, %.4f, %.4f] deg\n",
                duration, T0 > 0 ? worst_energy / T0 : worst_energy, worst_linear, worst_angular,
                rpy_end[0] * 180 / 3.14159265358979, rpy_end[1] * 180 / 3.14159265358979,
                rpy_end[2] * 180 / 3.14159265358979);
    std::printf("srmodel: results in %s/ (drift.csv, drift_summary.json%s)\n", output_dir.c_str(),
                plotted ? ", drift_attitude.png, drift_conservation.png" : "");
    if (!plotted) std::fprintf(stderr, "srmodel: %s\n", error.c_str());
  }
  return apps::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "srmodel: inspect a space-robot model.\n"
      "  srmodel ROBOT                       summary of the robot file\n"
      "  srmodel ROBOT --state STATE         M, Q_N, momenta, energy, tool poses as JSON\n"
      "  srmodel ROBOT --export-mjcf F --export-urdf G [--export-srdf H]\n"
      "  srmodel --import-urdf URDF --output ROBOT   convert a URDF robot to a robot file\n"
      "  srmodel ROBOT --state STATE --drift SECONDS --output DIR   free-drift simulation\n"
      "Exit codes: 0 ok, 2 bad input, 3 internal error."};
  std::string robot_file, state_file, mjcf_file, urdf_file, srdf_file, import_urdf, output_dir;
  double drift_seconds = 0.0;
  bool quiet = false, force = false, allow_long_run = false;
  app.add_option("robot", robot_file, "robot file (YAML, srw-robot/1)");
  app.add_option("--state", state_file, "state file (YAML, srw-state/1)");
  app.add_option("--export-mjcf", mjcf_file, "write the model as MuJoCo MJCF");
  app.add_option("--export-urdf", urdf_file, "write the model as URDF");
  app.add_option("--export-srdf", srdf_file, "write the SRDF (MoveIt) that goes with the URDF");
  app.add_option("--import-urdf", import_urdf, "read a whole robot from URDF (root link = base) and write it to --output");
  app.add_option("--drift", drift_seconds, "simulate free drift for this many seconds (needs --state, --output)");
  app.add_option("--output", output_dir, "output directory for --drift; robot file for --import-urdf");
  app.add_flag("--quiet", quiet, "no progress or summary lines");
  app.add_flag("--force", force, "replace an existing --output directory the workbench did not write");
  app.add_flag("--allow-long-run", allow_long_run, "allow a drift longer than 600 s (refused by default)");
  CLI::Option* drift_option = app.get_option("--drift");
  if (const auto exit_code = srw::apps::parseCommandLine(app, argc, argv)) return *exit_code;

  return srw::apps::runApp("srmodel", [&] {
    // Everything is read and checked before anything is written.
    if (!import_urdf.empty()) {
      if (output_dir.empty()) throw std::invalid_argument("--import-urdf needs --output ROBOT.yaml");
      if (!robot_file.empty()) throw std::invalid_argument("--import-urdf takes no robot file");
      srw::checkOutputFile(output_dir, "--output");
      const srw::UrdfRobot imported = srw::importUrdfRobot(import_urdf);
      for (const std::string& warning : imported.warnings) std::cerr << "srmodel: warning: " << warning << "\n";
      srw::writeFilesAtomically({{output_dir, srw::exportRobotFile(imported.model, imported.warnings)}},
                                srw::OutputCommit::completes_the_run);
      if (!quiet)
        std::printf("srmodel: %s: %zu arms, %d joints -> %s\n", import_urdf.c_str(), imported.model.arms.size(),
                    imported.model.nj, output_dir.c_str());
      return srw::apps::kExitOk;
    }
    if (robot_file.empty()) throw std::invalid_argument("a robot file is required (or --import-urdf)");
    const bool drifting = drift_option->count() > 0;
    char problem[256];
    if (drifting && !(drift_seconds > 0.0 && drift_seconds <= srw::bounds::kMaxDuration)) {
      std::snprintf(problem, sizeof problem, "--drift: must be a positive finite number of seconds, at most %g (got %g)",
                    srw::bounds::kMaxDuration, drift_seconds);
      throw std::invalid_argument(problem);
    }
    if (drifting && drift_seconds > kDriftBudget && !allow_long_run) {
      std::snprintf(problem, sizeof problem,
                    "--drift %g: %.3g samples of the adaptive integrator at tolerance 1e-11, beyond the budget of "
                    "%g s (minutes of wall time); give --allow-long-run to run it anyway",
                    drift_seconds, drift_seconds / kDriftSample, kDriftBudget);
      throw std::invalid_argument(problem);
    }
    if (drifting && (state_file.empty() || output_dir.empty()))
      throw std::invalid_argument("--drift needs --state and --output");
    if (drifting) srw::checkOutputDirectory(output_dir, force);
    if (app.get_option("--export-mjcf")->count() > 0) srw::checkOutputFile(mjcf_file, "--export-mjcf");
    if (app.get_option("--export-urdf")->count() > 0) srw::checkOutputFile(urdf_file, "--export-urdf");
    if (app.get_option("--export-srdf")->count() > 0) srw::checkOutputFile(srdf_file, "--export-srdf");
    const srw::Model model = srw::loadRobotFile(robot_file);
    std::optional<srw::RobotState> state;
    if (!state_file.empty()) state = srw::loadStateFile(model, state_file);
    std::vector<srw::OutputText> exports;
    if (!mjcf_file.empty()) exports.push_back({mjcf_file, srw::exportMjcf(model)});
    if (!urdf_file.empty()) exports.push_back({urdf_file, srw::exportUrdf(model)});
    if (!srdf_file.empty()) exports.push_back({srdf_file, srw::exportSrdf(model)});
    // Before a drift they are a part of the run; otherwise its result.
    if (!exports.empty())
      srw::writeFilesAtomically(exports, drifting ? srw::OutputCommit::part_of_the_run
                                                  : srw::OutputCommit::completes_the_run);
    if (drifting) return drift(model, *state, drift_seconds, output_dir, quiet);
    if (state) {
      const json result = evaluate(model, *state);
      std::cout << srw::finiteJsonText(result, "the evaluation at " + state_file) << "\n";
    } else if (mjcf_file.empty() && urdf_file.empty() && srdf_file.empty()) {
      printSummary(model, std::cout);
    }
    return srw::apps::kExitOk;
  });
}
