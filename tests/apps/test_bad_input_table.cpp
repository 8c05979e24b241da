// Issue 11: every class of bad input the apps were tried with, as a table.
// Each case derives one file from a file of data/ by one text substitution
// (or gives a bad command line) and states the exit code and a word of the
// message on stderr; every case also checks that nothing was left beside the
// output path. The table printed by this test (`ctest -R BadInputTable -V`)
// is the one in the issue's closing note.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"

namespace srw {
namespace {

namespace fs = std::filesystem;

const std::string kApps = SRW_APPS_DIR;
const std::string kData = SRW_DATA_DIR;
const std::string kRobot = kData + "/robots/he2013.yaml";
const std::string kState = kData + "/states/paper_initial.yaml";

// `file` of data/ with `from` replaced by `to` (which must occur), written to
// `dir/name`; a scenario's relative paths are made absolute.
std::string variant(const fs::path& dir, const std::string& name, const std::string& file, const std::string& from,
                    const std::string& to) {
  std::string text = testing::readFile(file);
  if (!from.empty()) {
    const std::size_t at = text.find(from);
    if (at == std::string::npos) throw std::logic_error(file + " has no '" + from + "'");
    text.replace(at, from.size(), to);
  }
  for (const auto& [relative, absolute] :
       std::vector<std::pair<std::string, std::string>>{{"robot: ../robots/", "robot: " + kData + "/robots/"},
                                                        {"trajectory: deploy_arms.csv",
                                                         "trajectory: " + kData + "/scenarios/deploy_arms.csv"}}) {
    const std::size_t at = text.find(relative);
    if (at != std::string::npos) text.replace(at, relative.size(), absolute);
  }
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

struct Case {
  std::string name;
  int exit_code;
  std::string message;  // a part of stderr
  // The command; `dir` is the case's scratch directory, `out` an output path in it.
  std::function<std::vector<std::string>(const fs::path& dir, const std::string& out)> command;
};

std::vector<std::string> srmodelState(const std::string& state) { return {kApps + "/srmodel", kRobot, "--state", state}; }
std::vector<std::string> srmodelRobot(const std::string& robot) { return {kApps + "/srmodel", robot}; }
std::vector<std::string> srexec(const std::string& scenario, const std::string& out) {
  return {kApps + "/srexec", scenario, "--output", out, "--quiet"};
}
std::vector<std::string> srclearTarget(const std::string& target) {
  return {kApps + "/srclear", kRobot, "--state", kState, "--target", target};
}

Case robotCase(const std::string& name, const std::string& from, const std::string& to, const std::string& message,
               int exit_code = 2) {
  return {name, exit_code, message, [=](const fs::path& dir, const std::string&) {
            return srmodelRobot(variant(dir, "robot.yaml", kRobot, from, to));
          }};
}
Case stateCase(const std::string& name, const std::string& from, const std::string& to, const std::string& message,
               int exit_code = 2) {
  return {name, exit_code, message, [=](const fs::path& dir, const std::string&) {
            return srmodelState(variant(dir, "state.yaml", kState, from, to));
          }};
}
Case scenarioCase(const std::string& name, const std::string& from, const std::string& to,
                  const std::string& message, int exit_code = 2, const std::string& base = "paper.yaml") {
  return {name, exit_code, message, [=](const fs::path& dir, const std::string& out) {
            return srexec(variant(dir, "scenario.yaml", kData + "/scenarios/" + base, from, to), out);
          }};
}
Case targetCase(const std::string& name, const std::string& from, const std::string& to, const std::string& message,
                int exit_code = 2) {
  return {name, exit_code, message, [=](const fs::path& dir, const std::string&) {
            return srclearTarget(variant(dir, "target.yaml", kData + "/targets/reference.yaml", from, to));
          }};
}
Case captureCase(const std::string& name, const std::string& from, const std::string& to, const std::string& message) {
  return {name, 2, message, [=](const fs::path& dir, const std::string& out) {
            return std::vector<std::string>{kApps + "/srplan",
                                            variant(dir, "target.yaml", kData + "/targets/capture_reference.yaml",
                                                    from, to),
                                            "--robot", kRobot, "--start", kState, "--output", out, "--quiet"};
          }};
}
// A configuration CSV of the reference robot (time, its 21 joints): a good
// first row, then `time,first_joint` and zeros (or `row` as it is, when it
// has its own commas count).
Case csvCase(const std::string& name, const std::string& row, const std::string& message) {
  return {name, 2, message, [=](const fs::path& dir, const std::string&) {
            const fs::path csv = dir / "trajectory.csv";
            std::string header = "time", zeros = "0";
            for (int arm = 1; arm <= 3; ++arm)
              for (int link = 1; link <= 7; ++link) {
                header += ",arm" + std::to_string(arm) + "/link" + std::to_string(link);
                zeros += ",0";
              }
            std::string line = row;
            for (int j = 1; j < 21; ++j) line += ",0";
            std::ofstream(csv) << header << "\n" << zeros << "\n" << line << "\n";
            return std::vector<std::string>{kApps + "/srclear", kRobot, "--trajectory", csv.string()};
          }};
}
Case knotCase(const std::string& name, const std::string& from, const std::string& to, const std::string& message) {
  return {name, 2, message, [=](const fs::path& dir, const std::string& out) {
            const std::string csv = variant(dir, "deploy.csv", kData + "/scenarios/deploy_arms.csv", from, to);
            const std::string scenario = variant(dir, "scenario.yaml", kData + "/scenarios/deploy_arms.yaml",
                                                 "trajectory: deploy_arms.csv", "trajectory: " + csv);
            return srexec(scenario, out);
          }};
}
Case commandCase(const std::string& name, int exit_code, const std::string& message,
                 std::function<std::vector<std::string>(const fs::path&, const std::string&)> command) {
  return {name, exit_code, message, std::move(command)};
}

Case driftCase(const std::string& seconds, const std::string& message) {
  return {"srmodel --drift " + seconds, 2, message, [=](const fs::path&, const std::string& out) {
            return std::vector<std::string>{kApps + "/srmodel", kRobot, "--state", kState, "--drift", seconds,
                                            "--output", out};
          }};
}

std::vector<Case> cases() {
  const std::string drift_tail = "--quiet";
  std::vector<Case> c = {
      // Robot files.
      robotCase("robot: base mass 1e-300 kg", "mass: 3600.0", "mass: 1e-300", "base.mass: must be in [1e-06, 1e+09] kg"),
      robotCase("robot: link mass 1e-300 kg", "mass: 5.0", "mass: 1e-300", "links[0].mass: must be in"),
      robotCase("robot: base mass 1e400 (overflow)", "mass: 3600.0", "mass: 1e400", "overflows a double"),
      robotCase("robot: base mass .nan", "mass: 3600.0", "mass: .nan", "finite"),
      robotCase("robot: base mass -1", "mass: 3600.0", "mass: -1", "must be positive"),
      robotCase("robot: base inertia 1e308", "diagonal: [4500.0, 5876.0, 5913.0]", "diagonal: [1e308, 1e308, 1e308]",
                "base.inertia.diagonal[0]: must be in"),
      robotCase("robot: base inertia not positive definite", "diagonal: [4500.0, 5876.0, 5913.0]",
                "diagonal: [4500.0, 5876.0, -5913.0]", "not positive definite"),
      robotCase("robot: base inertia violates the triangle inequality", "diagonal: [4500.0, 5876.0, 5913.0]",
                "diagonal: [100.0, 100.0, 5913.0]", "triangle inequality"),
      robotCase("robot: link offset 1e300 m", "offset: [0.12, 0.0, 0.1]", "offset: [1e300, 0.0, 0.1]",
                "joint.offset[0]: must be in [-1000, 1000] m"),
      robotCase("robot: mount 1e10 m away", "position: [0.65, 0.0, 0.6928]", "position: [1e10, 0.0, 0.6928]",
                "mount.position[0]"),
      robotCase("robot: tool point 1e300 m", "tool_point: [0.0, 0.0, -0.3]", "tool_point: [0.0, 0.0, -1e300]",
                "tool_point[2]"),
      robotCase("robot: base cylinder radius 1e200 m", "radius: 0.70", "radius: 1e200", "collision[0].radius"),
      robotCase("robot: capsule radius 0", "radius: 0.08", "radius: 0", "radius: must be positive"),
      robotCase("robot: base cylinder length 1e-9 m", "length: 1.30", "length: 1e-9", "collision[0].length"),
      robotCase("robot: static moment 1e300 kg m", "static_moment: [0.0, 0.0, 0.25]",
                "static_moment: [0.0, 0.0, 1e300]", "static_moment"),
      robotCase("robot: zero joint axis", "axis: [0, 0, 1]", "axis: [0, 0, 0]", "must be non-zero"),
      robotCase("robot: unsupported format", "format: srw-robot/1", "format: srw-robot/2", "unsupported format"),
      robotCase("robot: unknown key", "name: he2013", "name: he2013\ncolour: red", "colour: unknown key"),
      robotCase("robot: malformed YAML", "name: he2013", "name: [he2013", "malformed YAML"),
      robotCase("robot: mass as text", "mass: 3600.0", "mass: heavy", "expected a number, got 'heavy'"),
      commandCase("robot: an empty file", 2, "the file is empty",
                  [](const fs::path& dir, const std::string&) {
                    std::ofstream(dir / "empty.yaml") << "\n";
                    return srmodelRobot((dir / "empty.yaml").string());
                  }),
      commandCase("robot: a directory", 2, "is a directory, not a file",
                  [](const fs::path& dir, const std::string&) { return srmodelRobot(dir.string()); }),
      commandCase("robot: a missing file", 2, "cannot open the file",
                  [](const fs::path& dir, const std::string&) { return srmodelRobot((dir / "none.yaml").string()); }),
      // State files.
      stateCase("state: joint rates 1e200 rad/s", "unit: deg", "unit: rad\n  all_arms_rates: [1e200, 0, 0, 0, 0, 0, 0]",
                "joints.all_arms_rates[0]: must be in [-1000, 1000] rad/s"),
      stateCase("state: base position 1e308 m", "position: [0, 0, 0]", "position: [1e308, 0, 0]",
                "base.position[0]: must be in [-1e+06, 1e+06] m"),
      stateCase("state: base velocity 1e5 m/s", "velocity: [0, 0, 0] ", "velocity: [1e5, 0, 0] ", "base.velocity[0]"),
      stateCase("state: base angular velocity 1e4 rad/s", "angular_velocity: [0, 0, 0]",
                "angular_velocity: [0, 1e4, 0]", "base.angular_velocity[1]"),
      stateCase("state: joint angle 1e5 deg", "[-7.02, 155.24", "[1e5, 155.24", "all_arms_positions[0]"),
      stateCase("state: attitude and quaternion both", "attitude_rpy_deg: [2, 3, 2]",
                "attitude_rpy_deg: [2, 3, 2]\n  attitude_quaternion: [1, 0, 0, 0]", "give one of"),
      stateCase("state: zero quaternion", "attitude_rpy_deg: [2, 3, 2]", "attitude_quaternion: [0, 0, 0, 0]",
                "must be non-zero"),
      stateCase("state: quaternion of 1e200 (normalised, accepted)", "attitude_rpy_deg: [2, 3, 2]",
                "attitude_quaternion: [1e200, 0, 0, 0]", "", 0),
      stateCase("state: unit grad", "unit: deg", "unit: grad", "expected 'deg' or 'rad'"),
      stateCase("state: six joint values for seven joints", "-3.37, 0, 0]", "-3.37, 0]", "expected 7 numbers"),
      stateCase("state: joint value .inf", "-3.37, 0, 0]", "-3.37, 0, .inf]", "finite"),
      // Target files (srclear).
      targetCase("target: box 1e200 m (the GJK segfault)", "size: [1.0, 1.0, 1.0]", "size: [1e200, 1e200, 1]",
                 "box.size[0]: must be in [1e-06, 1000] m"),
      targetCase("target: box 1e150 m (FCL's degenerate triangle)", "size: [1.0, 1.0, 1.0]", "size: [1e150, 1, 1]",
                 "box.size[0]"),
      targetCase("target: box edge 0", "size: [1.0, 1.0, 1.0]", "size: [1.0, 0, 1.0]", "must be positive"),
      targetCase("target: position 1e7 m", "position: [3.4, 0.0, 0.0]", "position: [1e7, 0.0, 0.0]",
                 "pose.position[0]"),
      targetCase("target: box centre 1e4 m", "size: [1.0, 1.0, 1.0]", "size: [1.0, 1.0, 1.0]\n  center: [0, 1e4, 0]",
                 "box.center[1]"),
      targetCase("target: zero quaternion", "attitude_rpy_deg: [0, 0, 0]", "attitude_quaternion: [0, 0, 0, 0]",
                 "must be non-zero"),
      targetCase("target: two attitudes", "attitude_rpy_deg: [0, 0, 0]",
                 "attitude_rpy_deg: [0, 0, 0]\n  attitude_quaternion: [1, 0, 0, 0]", "give one of"),
      targetCase("target: wrong format", "format: srw-target/1", "format: srw-robot/1", "unsupported format"),
      // Capture targets (srplan).
      captureCase("capture target: mass 1e-300 kg", "mass: ", "mass: 1e-300 #", "mass: must be in [1e-06, 1e+09] kg"),
      captureCase("capture target: box 1e200 m (srplan crashed)", "size: [", "size: [1e200, 1e200, 1] #",
                  "box.size[0]"),
      captureCase("capture target: standoff 1e5 m", "standoff: ", "standoff: 1e5 #", "standoff: must be in"),
      // Trajectory CSV (srclear).
      csvCase("trajectory CSV: 1e400 (overflow)", "1,1e400", "overflows a double"),
      csvCase("trajectory CSV: inf", "1,inf", "finite"),
      csvCase("trajectory CSV: joint angle 1e300", "1,1e300", "beyond the workbench's limit"),
      csvCase("trajectory CSV: a trailing comma", "1,0,", "expected 22 fields (as the header), got 23"),
      csvCase("trajectory CSV: text in a number", "1,0x", "expected a finite number, got '0x'"),
      csvCase("trajectory CSV: time going back", "-1,0", "time must increase"),
      // Scenario files (srexec).
      scenarioCase("scenario: duration 5e16 s (step-count overflow)", "duration: 40", "duration: 5e16",
                   "simulation.duration: must be in [1e-07, 1e+06] s"),
      scenarioCase("scenario: output interval 1e300 s", "output_interval: 0.01", "output_interval: 1e300",
                   "simulation.output_interval: must be in"),
      scenarioCase("scenario: duration 1e6 s (runs for hours)", "duration: 40", "duration: 1e6",
                   "--allow-long-run"),
      scenarioCase("scenario: step 1e-7 s (runs for hours)", "step: 0.005", "step: 1e-7", "--allow-long-run"),
      scenarioCase("scenario: step 1e-12 s", "step: 0.005", "step: 1e-12", "simulation.step: must be in"),
      scenarioCase("scenario: duration .inf", "duration: 40", "duration: .inf", "finite"),
      scenarioCase("scenario: duration not a whole number of periods", "duration: 40", "duration: 40.0021",
                   "whole number of control periods"),
      scenarioCase("scenario: negative period", "period: 0.005", "period: -0.005", "must not be negative"),
      scenarioCase("scenario: gain K 0", "K: 1.5", "K: 0", "must be positive"),
      scenarioCase("scenario: robot is a directory", "robot: ../robots/he2013.yaml", "robot: " + kData + "/robots",
                   "robot: '"),
      scenarioCase("scenario: robot file missing", "robot: ../robots/he2013.yaml", "robot: /nonexistent.yaml",
                   "robot: robot file"),
      scenarioCase("scenario: unknown integrator", "integrator: rk4", "integrator: euler", "unknown value 'euler'"),
      scenarioCase("scenario: initial pitch 89.999 deg (singularity margin)", "attitude_rpy_deg: [2, 3, 2]",
                   "attitude_rpy_deg: [2, 89.999, 2]", "singularity margin", 1),
      scenarioCase("scenario: K 1e6 under torque limits (chatter)", "K: 1.5", "K: 1e6", "FLAGGED: chatter", 1),
      knotCase("trajectory knot rate 1e300 rad/s", "8.25,0,0,0,0,0,0,0,0,0,-0.020272509581655523,0.014117441368415083",
               "8.25,0,0,0,0,0,0,0,0,0,-0.020272509581655523,1e300", "arm1/link1_rate': 1e+300 rad/s is beyond"),
      knotCase("trajectory knot time .nan", "8.25,0,0,0,0,0,0,0,0,0", "nan,0,0,0,0,0,0,0,0,0",
               "column 'time': must be a finite number"),
      // Command lines and output paths.
      driftCase("nan", "--drift: must be a positive finite number"),
      driftCase("inf", "--drift: must be a positive finite number"),
      driftCase("1e12", "--drift: must be a positive finite number"),
      driftCase("5000", "--allow-long-run"),
      commandCase("srmodel --export-mjcf a directory", 2, "--export-mjcf", [](const fs::path& dir, const std::string&) {
        return std::vector<std::string>{kApps + "/srmodel", kRobot, "--export-mjcf", dir.string()};
      }),
      commandCase("srmodel --export-urdf in a missing directory", 2, "does not exist",
                  [](const fs::path& dir, const std::string&) {
                    return std::vector<std::string>{kApps + "/srmodel", kRobot, "--export-urdf",
                                                    (dir / "no" / "robot.urdf").string()};
                  }),
      commandCase("srexec --output \"\"", 2, "--output '': empty path", [](const fs::path&, const std::string&) {
        return srexec(kData + "/scenarios/paper.yaml", "");
      }),
      commandCase("srexec --output /", 2, "refusing to replace /", [](const fs::path&, const std::string&) {
        return srexec(kData + "/scenarios/paper.yaml", "/");
      }),
      commandCase("srexec --output in a missing directory", 2, "does not exist",
                  [](const fs::path& dir, const std::string&) {
                    return srexec(kData + "/scenarios/paper.yaml", (dir / "no" / "out").string());
                  }),
      commandCase("srexec --output an existing file", 2, "exists and is not a directory",
                  [](const fs::path& dir, const std::string&) {
                    std::ofstream(dir / "file") << "keep\n";
                    return srexec(kData + "/scenarios/paper.yaml", (dir / "file").string());
                  }),
      commandCase("srexec --output a directory it did not write", 2, "--force",
                  [](const fs::path& dir, const std::string&) {
                    fs::create_directories(dir / "mine");
                    std::ofstream(dir / "mine" / "thesis.tex") << "keep\n";
                    return srexec(kData + "/scenarios/paper.yaml", (dir / "mine").string());
                  }),
      commandCase("srtune --output a directory it did not write", 2, "--force",
                  [](const fs::path& dir, const std::string&) {
                    fs::create_directories(dir / "mine");
                    std::ofstream(dir / "mine" / "thesis.tex") << "keep\n";
                    return std::vector<std::string>{kApps + "/srtune", kData + "/scenarios/paper.yaml", "--output",
                                                    (dir / "mine").string(), "--quiet"};
                  }),
      commandCase("srplan --output /", 2, "refusing to replace /", [](const fs::path&, const std::string&) {
        return std::vector<std::string>{kApps + "/srplan", kData + "/targets/capture_reference.yaml", "--robot", kRobot,
                                        "--start", kState, "--output", "/", "--quiet"};
      }),
      // Projected costs (refused before any work; --allow-long-run runs them).
      commandCase("srtune: 20000 evaluations (1.6e8 steps projected)", 2,
                  "search.max_evaluations: the tuning needs up to 1.6e+08 integration steps",
                  [](const fs::path& dir, const std::string& out) {
                    const std::string tuning = variant(dir, "tuning.yaml", kData + "/tuning/paper_quick.yaml",
                                                       "max_evaluations: 120", "max_evaluations: 20000");
                    return std::vector<std::string>{kApps + "/srtune", kData + "/scenarios/paper.yaml", "--tuning",
                                                    tuning, "--output", out, "--quiet"};
                  }),
      commandCase("srtune: robust dispersion of 20000 cases", 2, "robust: the tuning needs up to", [](const fs::path& dir,
                                                                                const std::string& out) {
        const std::string tuning = variant(dir, "tuning.yaml", kData + "/tuning/paper_lambda_robust.yaml",
                                           "count: 2", "count: 20000");
        return std::vector<std::string>{kApps + "/srtune", kData + "/scenarios/paper.yaml", "--tuning", tuning,
                                        "--output", out, "--quiet"};
      }),
      commandCase("srplan --time-budget 1000 (s of planning)", 2, "--time-budget: the plan may take 1000 s",
                  [](const fs::path&, const std::string& out) {
                    return std::vector<std::string>{kApps + "/srplan", kData + "/targets/capture_reference.yaml",
                                                    "--robot", kRobot, "--start", kState, "--output", out, "--quiet",
                                                    "--time-budget", "1000"};
                  }),
      commandCase("srplan --duration 1e4 (2e6 steps of execution check)", 2,
                  "needs at least 2e+06 integration steps", [](const fs::path&, const std::string& out) {
                    return std::vector<std::string>{kApps + "/srplan", kData + "/targets/capture_reference.yaml",
                                                    "--robot", kRobot, "--start", kState, "--output", out, "--quiet",
                                                    "--duration", "1e4"};
                  }),
      commandCase("srplan --duration 1e300 --allow-long-run", 2, "--duration: at most 1e+06 s",
                  [](const fs::path&, const std::string& out) {
                    return std::vector<std::string>{kApps + "/srplan", kData + "/targets/capture_reference.yaml",
                                                    "--robot", kRobot, "--start", kState, "--output", out, "--quiet",
                                                    "--duration", "1e300", "--allow-long-run"};
                  }),
      commandCase("srplan --time-budget 1e9 --allow-long-run", 2, "--time-budget: at most 86400 s",
                  [](const fs::path&, const std::string& out) {
                    return std::vector<std::string>{kApps + "/srplan", kData + "/targets/capture_reference.yaml",
                                                    "--robot", kRobot, "--start", kState, "--output", out, "--quiet",
                                                    "--time-budget", "1e9", "--allow-long-run"};
                  }),
      commandCase("srtune budget ends before the first evaluation", 1, "no gains file written",
                  [](const fs::path& dir, const std::string& out) {
                    const std::string tuning = variant(dir, "tuning.yaml", kData + "/tuning/paper_quick.yaml",
                                                       "max_wall_time: 30", "max_wall_time: 1e-6");
                    return std::vector<std::string>{kApps + "/srtune", kData + "/scenarios/paper.yaml", "--tuning",
                                                    tuning, "--output", out, "--quiet"};
                  }),
  };
  return c;
}

bool leftoversBeside(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".partial.") != std::string::npos || name.find(".tmp.") != std::string::npos ||
        name.find(".old.") != std::string::npos)
      return true;
  }
  return false;
}

TEST(BadInputTable, EveryClassGetsItsExitCodeAndMessageAndLeavesNothing) {
  const std::vector<Case> all = cases();
  EXPECT_GE(all.size(), 60u);
  std::string table = "| # | bad input | exit | message (stderr, first line) |\n|---|---|---|---|\n";
  int number = 0;
  for (const Case& entry : all) {
    SCOPED_TRACE(entry.name);
    const testing::TemporaryDirectory scratch("bad_input");
    const fs::path dir = scratch.path();
    const std::string out = (dir / "out").string();
    const std::vector<std::string> command = entry.command(dir, out);
    const testing::CommandResult run =
        testing::runCommand(command.front(), std::vector<std::string>(command.begin() + 1, command.end()), dir);
    EXPECT_EQ(run.exit_code, entry.exit_code) << run.err;
    EXPECT_NE(run.err.find(entry.message), std::string::npos) << run.err;
    EXPECT_EQ(run.err.find("internal error"), std::string::npos) << run.err;
    EXPECT_FALSE(leftoversBeside(dir));
    if (entry.exit_code == 2) {
      EXPECT_FALSE(fs::exists(out)) << "output written on bad input";
    }
    if (fs::exists(dir / "mine")) {
      EXPECT_EQ(testing::readFile(dir / "mine" / "thesis.tex"), "keep\n");
    }
    if (fs::exists(dir / "file")) {
      EXPECT_EQ(testing::readFile(dir / "file"), "keep\n");
    }
    std::string first = run.err.substr(0, run.err.find('\n'));
    for (std::size_t at = first.find(dir.string()); at != std::string::npos; at = first.find(dir.string()))
      first.replace(at, dir.string().size(), "DIR");
    for (char& ch : first)
      if (ch == '|') ch = '/';
    table += "| " + std::to_string(++number) + " | " + entry.name + " | " + std::to_string(run.exit_code) + " | " +
             first + " |\n";
  }
  std::cout << table;
}

}  // namespace
}  // namespace srw
