// srplan end to end: files and exit codes; the trajectory in the control
// format; an unreachable target (exit 1, no trajectory); bad input (exit 2,
// no output left). When srexec and srclear are built, the plan is executed
// on the full nonlinear plant under the paper's controller and torque limits
// and the executed motion is checked: tools on their handles, clearance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "core/joint_trajectory.hpp"
#include "core/kinematics.hpp"
#include "core/robot_file.hpp"
#include "core/rotation.hpp"
#include "planning/capture_target.hpp"
#include "planning/so3.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"
#include "tests/support/wall_time.hpp"

namespace srw {
namespace {

namespace fs = std::filesystem;

const std::string kApps = SRW_APPS_DIR;
const std::string kRobot = SRW_DATA_DIR "/robots/he2013.yaml";
const std::string kStowed = SRW_DATA_DIR "/states/paper_initial.yaml";

// Runs an app; its output goes to the test log only when a check fails.
testing::CommandResult runApp(const std::string& app, const std::vector<std::string>& arguments) {
  const testing::TemporaryDirectory scratch("srplan_test_log");
  return testing::runCommand(kApps + "/" + app, arguments, scratch.path());
}

int run(const std::string& app, const std::vector<std::string>& arguments) { return runApp(app, arguments).exit_code; }

fs::path scratchRoot() { return fs::temp_directory_path() / ("srw_test_srplan_" + std::to_string(::getpid())); }

// Removes the scratch directories when the tests are done.
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override { fs::remove_all(scratchRoot()); }
};
const ::testing::Environment* const kCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

std::string scratch(const std::string& name) {
  const fs::path dir = scratchRoot() / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir.string();
}

nlohmann::json readJson(const std::string& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

std::vector<std::string> srplan(const std::string& target, const std::string& out,
                                const std::vector<std::string>& extra = {}) {
  std::vector<std::string> arguments = {target, "--robot", kRobot, "--start", kStowed, "--output", out, "--quiet"};
  arguments.insert(arguments.end(), extra.begin(), extra.end());
  // The default budget (20 s) with room in Release; tests/support/wall_time.hpp.
  if (testing::kWallTimeScale > 1.0 && std::find(extra.begin(), extra.end(), "--time-budget") == extra.end())
    arguments.insert(arguments.end(), {"--time-budget", std::to_string(testing::wallTimeBudget(20.0))});
  return arguments;
}

// One successful plan shared by the tests below.
const std::string& referencePlan() {
  static const std::string out = [] {
    const std::string dir = scratch("reference");
    EXPECT_EQ(run("srplan", srplan(SRW_DATA_DIR "/targets/capture_reference.yaml", dir)), 0);
    return dir;
  }();
  return out;
}

TEST(Srplan, WritesTrajectoryReportAndPlots) {
  const std::string& out = referencePlan();
  for (const char* f : {"trajectory.csv", "report.json", "execute.yaml", "history.csv", "joints.png",
                        "base_attitude.png", "clearance.png"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  const nlohmann::json report = readJson(out + "/report.json");
  EXPECT_EQ(report["status"], "success");
  EXPECT_EQ(report["base_mode"], "free");
  for (const char* stage : {"goals", "sampling", "optimization", "verification", "total"})
    EXPECT_GE(report["times_s"][stage].get<double>(), 0.0) << stage;
  EXPECT_GT(report["optimizer"]["iterations"].get<int>(), 0);
  EXPECT_GT(report["sampling"]["tree_states"].get<int>(), 0);
  // OMPL's own status word for the sampling stage, as its PlannerStatus says it.
  EXPECT_EQ(report["sampling"]["ompl_status"], "Exact solution");
  EXPECT_TRUE(report["clearance"]["clear"].get<bool>());
  for (const char* c : {"arm-arm", "arm-self", "arm-base", "arm-world"})
    EXPECT_GE(report["clearance"]["by_category"][c]["distance_m"].get<double>(), 0.02) << c;
  for (const char* which : {"plan", "sampled_path", "straight_interpolation"}) {
    EXPECT_TRUE(report["comparison"][which].contains("free_base_final_drift_rad")) << which;
    EXPECT_TRUE(report["comparison"][which].contains("held_base_peak_torque_Nm")) << which;
  }
  // The trajectory reads back in the control format and binds to the robot.
  const Model model = loadRobotFile(kRobot);
  const JointTrajectory trajectory = readJointTrajectoryCsv(out + "/trajectory.csv");
  const TrajectoryBinding binding = bindTrajectory(model, trajectory, out + "/trajectory.csv");
  for (int c : binding.column) EXPECT_GE(c, 0);  // base attitude and every joint present
  EXPECT_NEAR(trajectory.endTime(), report["trajectory"]["duration_s"].get<double>(), 1e-9);
}

TEST(Srplan, UnreachableTargetExitsOneWithoutTrajectory) {
  const std::string out = scratch("unreachable");
  EXPECT_EQ(run("srplan", srplan(SRW_TEST_DATA_DIR "/planning/target_unreachable.yaml", out)), 1);
  EXPECT_FALSE(fs::exists(out + "/trajectory.csv"));
  const nlohmann::json report = readJson(out + "/report.json");
  EXPECT_EQ(report["status"], "unreachable");
  // The handles at x = 4.6 m are beyond any posture: the mounts sit at
  // x = 0.65 m, a chain (the digest's offsets and tool point) is 2.97 m long
  // and the base recoils by at most 3 x 70 kg x 2 x 2.97 m / 3810 kg < 0.33 m.
  EXPECT_GE(report["unreachable"]["distance_m"].get<double>(), 4.6 - 0.65 - 2.97 - 0.33);
}

TEST(Srplan, StartFromAScenarioUsesItsRobot) {
  const std::string out = scratch("scenario");
  if (!fs::exists(SRW_DATA_DIR "/scenarios/paper.yaml")) GTEST_SKIP() << "no paper scenario";
  EXPECT_EQ(run("srplan", {SRW_TEST_DATA_DIR "/planning/target_unreachable.yaml", "--start",
                           SRW_DATA_DIR "/scenarios/paper.yaml", "--output", out, "--quiet"}),
            1);  // planned (unreachable), not bad input
  EXPECT_EQ(readJson(out + "/report.json")["status"], "unreachable");
}

TEST(Srplan, BadInputExitsTwoAndLeavesNoOutput) {
  const std::string out = scratch("bad");
  const std::string bad_target = SRW_TEST_DATA_DIR "/planning/bad_unknown_arm.yaml";
  const testing::CommandResult unknown_arm = runApp("srplan", srplan(bad_target, out));
  EXPECT_EQ(unknown_arm.exit_code, 2) << unknown_arm.err;
  EXPECT_NE(unknown_arm.err.find(bad_target), std::string::npos) << unknown_arm.err;  // names the file ...
  EXPECT_NE(unknown_arm.err.find("handles[0].arm"), std::string::npos) << unknown_arm.err;  // ... and the field
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run("srplan", srplan(SRW_DATA_DIR "/targets/capture_reference.yaml", out, {"--base-mode", "sideways"})), 2);
  EXPECT_EQ(run("srplan", {SRW_DATA_DIR "/targets/capture_reference.yaml", "--robot", "/nonexistent.yaml", "--start",
                           kStowed, "--output", out}),
            2);
  EXPECT_EQ(run("srplan", {SRW_DATA_DIR "/targets/capture_reference.yaml", "--start", kStowed, "--output", out}),
            2);  // a state file needs --robot
  EXPECT_FALSE(fs::exists(out));
}

TEST(Srplan, AProjectedCostBeyondTheBudgetIsRefusedWithTheFigureUnlessAllowed) {
  const std::string out = scratch("long");
  const std::string target = SRW_DATA_DIR "/targets/capture_reference.yaml";
  // 1000 s of planning: beyond the 600 s budget (the default is 20 s).
  const testing::CommandResult budget = runApp("srplan", srplan(target, out, {"--time-budget", "1000"}));
  EXPECT_EQ(budget.exit_code, 2) << budget.err;
  EXPECT_NE(budget.err.find("--time-budget: the plan may take 1000 s of wall time"), std::string::npos) << budget.err;
  EXPECT_NE(budget.err.find("--allow-long-run"), std::string::npos) << budget.err;
  // A 1e4 s trajectory: its execution check is (1e4 + 3) s / 5 ms = 2e6 steps.
  const testing::CommandResult duration = runApp("srplan", srplan(target, out, {"--duration", "1e4"}));
  EXPECT_EQ(duration.exit_code, 2) << duration.err;
  EXPECT_NE(duration.err.find("--duration: checking the plan by executing it needs at least 2e+06 integration steps"),
            std::string::npos)
      << duration.err;
  EXPECT_FALSE(fs::exists(out));
  // Beyond the workbench's longest duration, even allowed.
  const testing::CommandResult absurd =
      runApp("srplan", srplan(target, out, {"--duration", "1e300", "--allow-long-run"}));
  EXPECT_EQ(absurd.exit_code, 2) << absurd.err;
  EXPECT_NE(absurd.err.find("--duration: at most 1e+06 s"), std::string::npos) << absurd.err;
  EXPECT_FALSE(fs::exists(out));
  // Allowed, both run (cheaply: this target is out of reach, the goal stage
  // ends the plan with exit 1 and a report carrying the budget asked for).
  const std::string unreachable = SRW_TEST_DATA_DIR "/planning/target_unreachable.yaml";
  const testing::CommandResult allowed = runApp(
      "srplan", srplan(unreachable, out, {"--time-budget", "1000", "--duration", "1e4", "--allow-long-run"}));
  EXPECT_EQ(allowed.exit_code, 1) << allowed.err;
  const nlohmann::json report = readJson(out + "/report.json");
  EXPECT_EQ(report["status"], "unreachable");
  EXPECT_EQ(report["time_budget_s"], 1000.0);
}

// --- executing the plan (needs srexec; srclear for the clearance check)

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream s(line);
  std::string f;
  while (std::getline(s, f, ',')) fields.push_back(f);
  return fields;
}

TEST(Srplan, ExecutedPlanPutsEveryToolOnItsHandle) {
  if (!fs::exists(kApps + "/srexec")) GTEST_SKIP() << "srexec not built";
  const std::string& plan = referencePlan();
  const std::string executed = scratch("executed");
  ASSERT_EQ(run("srexec", {plan + "/execute.yaml", "--output", executed, "--quiet"}), 0);
  // The final state from the history: base position, attitude, joints.
  std::ifstream history(executed + "/history.csv");
  std::string header, line, last;
  std::getline(history, header);
  while (std::getline(history, line))
    if (!line.empty() && line[0] != '#') last = line;
  const std::vector<std::string> names = splitCsv(header), values = splitCsv(last);
  auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return std::stod(values[i]);
    ADD_FAILURE() << "no column " << name;
    return 0.0;
  };
  const Model model = loadRobotFile(kRobot);
  VecX q(model.nq);
  q.head<3>() = Vec3(column("base_position_x_m"), column("base_position_y_m"), column("base_position_z_m"));
  q.segment<4>(3) = quaternionFromRotation(
      rotationFromRollPitchYaw(Vec3(column("base_roll_rad"), column("base_pitch_rad"), column("base_yaw_rad"))));
  for (int j = 0; j < model.nj; ++j) q[7 + j] = column(model.bodies[model.joint_body[j]].name + "_rad");
  const CaptureTarget target = loadCaptureTarget(model, SRW_DATA_DIR "/targets/capture_reference.yaml");
  Data data(model);
  forwardKinematics(model, data, q);
  for (const Handle& h : target.handles) {
    const Eigen::Isometry3d X = toolPose(model, data, h.arm), G = target.graspPose(h);
    EXPECT_LT((X.translation() - G.translation()).norm(), 1e-3) << model.arms[h.arm].name;
    EXPECT_LT(so3::log(X.linear().transpose() * G.linear()).norm(), 0.1 * M_PI / 180.0) << model.arms[h.arm].name;
  }
  const nlohmann::json summary = readJson(executed + "/summary.json");
  EXPECT_TRUE(summary["limits_respected"].get<bool>());

  // The executed motion's clearance with srclear: its trajectory columns
  // (time, base pose, joints) from the history, the target's geometry.
  if (!fs::exists(kApps + "/srclear")) GTEST_SKIP() << "srclear not built";
  const std::string csv = executed + "/executed_for_srclear.csv";
  {
    std::ifstream in(executed + "/history.csv");
    std::ofstream out(csv);
    std::getline(in, header);
    const std::vector<std::string> h = splitCsv(header);
    out << "time,base_x,base_y,base_z,roll,pitch,yaw";
    for (int j = 0; j < model.nj; ++j) out << "," << model.bodies[model.joint_body[j]].name;
    out << "\n";
    auto index = [&](const std::string& name) {
      return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
    };
    std::vector<std::size_t> columns{index("time_s"), index("base_position_x_m"), index("base_position_y_m"),
                                     index("base_position_z_m"), index("base_roll_rad"), index("base_pitch_rad"),
                                     index("base_yaw_rad")};
    for (int j = 0; j < model.nj; ++j) columns.push_back(index(model.bodies[model.joint_body[j]].name + "_rad"));
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      const std::vector<std::string> v = splitCsv(line);
      for (std::size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << v.at(columns[i]);
      out << "\n";
    }
  }
  const std::string geometry = executed + "/target_geometry.yaml";
  {
    std::ofstream out(geometry);
    const Eigen::Vector4d quat = quaternionFromRotation(target.geometry.X_IT.linear());
    const Vec3 p = target.geometry.X_IT.translation();
    out.precision(17);
    out << "format: srw-target/1\nname: " << target.geometry.name << "\npose: {position: [" << p[0] << ", " << p[1]
        << ", " << p[2] << "], attitude_quaternion: [" << quat[0] << ", " << quat[1] << ", " << quat[2] << ", "
        << quat[3] << "]}\nbox: {size: [" << target.geometry.box_size[0] << ", " << target.geometry.box_size[1]
        << ", " << target.geometry.box_size[2] << "]}\n";
  }
  // The plan's margin (0.02 m), over the whole executed motion and with the
  // tools' contact with the target not allowed: the handles keep them clear.
  EXPECT_EQ(run("srclear", {kRobot, "--trajectory", csv, "--target", geometry, "--margin", "0.02"}), 0);
}

}  // namespace
}  // namespace srw
