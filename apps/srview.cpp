// srview: write a self-contained HTML 3D view of a robot's motion (a plan's
// trajectory.csv, srexec's history.csv) or of one state. See --help.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "apps/support/app_main.hpp"
#include "apps/support/capture_view.hpp"
#include "core/kinematics.hpp"
#include "core/output_file.hpp"
#include "core/robot_file.hpp"
#include "core/state_file.hpp"
#include "view/scene_view.hpp"

namespace {

using namespace srw;

Vec3 parseVec3(const std::vector<double>& v, std::size_t from) { return Vec3(v[from], v[from + 1], v[from + 2]); }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "srview: write one self-contained HTML page (three.js inlined, works offline from a file) showing\n"
      "a robot's motion in 3D: bodies from the collision geometry, the target and its handles' grasp\n"
      "and pre-grasp frames, tool traces, the closest pair of each category, red below the margin.\n"
      "  srview ROBOT --trajectory CSV [--start STATE] [--target TARGET] --output FILE.html\n"
      "  srview ROBOT --state STATE [--target TARGET] --output FILE.html\n"
      "CSV: a plan's trajectory.csv (base attitude as planned) or srexec's history.csv (base pose as\n"
      "simulated); base columns absent are taken from --start; --fixed-com for a plan's base position.\n"
      "The page's URL takes #time=T, #camera=px,py,pz,tx,ty,tz, #up=..., #fov=DEG, #play=1, #speed=S\n"
      "(view/page.js).\n"
      "Exit codes: 0 written, 2 bad input, 3 internal error (e.g. three.js, libjs-three, missing)."};
  std::string robot_file, trajectory_file, state_file, start_file, target_file, output, title;
  double margin = 0.02;
  int max_frames = ViewOptions{}.max_frames;
  std::vector<double> camera;
  bool fixed_com = false;
  app.add_option("robot", robot_file, "robot file (YAML, srw-robot/1)")->required();
  auto* trajectory_option = app.add_option("--trajectory", trajectory_file, "time history (CSV: trajectory.csv, history.csv)");
  app.add_option("--state", state_file, "one state (srw-state/1)")->excludes(trajectory_option);
  app.add_option("--start", start_file, "state giving what the CSV lacks (base pose); default: at the origin");
  app.add_option("--target", target_file, "target file (srw-target/1; its handles, if any, are drawn)");
  app.add_option("--output,-o", output, "the page to write (.html)")->required();
  app.add_option("--margin", margin, "clearance below which bodies are red [m] (default 0.02)")->check(CLI::NonNegativeNumber);
  app.add_option("--max-frames", max_frames, "instants kept in the page (default 1500; closest approaches always kept)")
      ->check(CLI::Range(2, 1000000));
  app.add_flag("--fixed-com", fixed_com,
               "move the base so the system centre of mass stays put (a plan's trajectory.csv: attitude only)");
  app.add_option("--title", title, "page title (default: the input file)");
  app.add_option("--camera", camera, "initial camera: px,py,pz,tx,ty,tz (position, look-at, m)")->delimiter(',')->expected(6);
  if (const auto exit_code = apps::parseCommandLine(app, argc, argv)) return *exit_code;

  return apps::runApp("srview", [&] {
    if (trajectory_file.empty() && state_file.empty()) throw std::invalid_argument("give --trajectory or --state");
    const Model model = loadRobotFile(robot_file);
    VecX q_default = neutralConfiguration(model);
    if (!start_file.empty()) q_default = loadStateFile(model, start_file).q;
    ConfigurationSamples samples;
    if (!state_file.empty()) {
      samples.time = {0.0};
      samples.q = {loadStateFile(model, state_file).q};
    } else {
      samples = loadTrajectoryCsv(model, trajectory_file, q_default);
      if (fixed_com) keepCentreOfMassFixed(model, samples);
    }
    const ViewScene scene = apps::captureViewScene(model, std::move(samples), target_file, margin,
                                                   !title.empty() ? title : !state_file.empty() ? state_file : trajectory_file);
    ViewOptions options;
    options.max_frames = max_frames;
    if (!camera.empty()) {
      options.camera.position = parseVec3(camera, 0);
      options.camera.look_at = parseVec3(camera, 3);
    }
    const ViewPage page = viewPage(model, scene, options);
    writeFilesAtomically({{output, page.html}}, OutputCommit::completes_the_run);
    std::printf("srview: wrote %s (%.0f kB; %d of %d instants; three.js r%s)\n", output.c_str(), page.html.size() / 1024.0,
                page.frames, page.samples, page.three_revision.c_str());
    return apps::kExitOk;
  });
}
