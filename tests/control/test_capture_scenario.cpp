// Capture scenario files (srw-capture-scenario/1) and srexec running one:
// bad input is an error naming the file and the field (exit 2, no output);
// a run writes history, summary and plots with the phases in them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "control/capture_scenario.hpp"
#include "core/input_error.hpp"
#include "core/rotation.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"

namespace srw {
namespace {

const std::string kShort = SRW_TEST_DATA_DIR "/control/short_capture.yaml";

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The short scenario with one line replaced (`from` must occur in it).
std::string variant(const testing::TemporaryDirectory& dir, const std::string& name, const std::string& from,
                    const std::string& to) {
  std::string text = readAll(kShort);
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  // Paths stay relative to the original's directory.
  const std::string data = SRW_DATA_DIR;
  for (const char* key : {"robot: ", "target: "}) {
    const std::size_t k = text.find(key);
    const std::size_t end = text.find('\n', k);
    const std::string value = text.substr(k + std::string(key).size(), end - k - std::string(key).size());
    text.replace(k, end - k, std::string(key) + data + "/" + value.substr(value.find("data/") + 5));
  }
  const std::string file = dir.file(name);
  std::ofstream(file) << text;
  return file;
}

struct Bad {
  const char* name;
  const char* from;
  const char* to;
  const char* field;
};

const Bad kBad[] = {
    {"no_detumble.yaml", "  detumble:\n    duration: 5", "  detumbling:\n    duration: 5", "phases"},
    {"no_capture.yaml", "  capture: {", "  grasp: {", "phases"},
    {"bad_period.yaml", "    duration: 5", "    duration: 5\n    period: -0.01", "phases.detumble.period"},
    {"interval.yaml", "    output_interval: 0.1", "    output_interval: 0.001", "phases.detumble.output_interval"},
    {"moving.yaml", "  joints: {unit: deg,", "  joints: {unit: deg, all_arms_rates: [0, 0, 1, 0, 0, 0, 0],",
     "initial_state"},
    {"tolerance.yaml", "position_tolerance: 0.01", "position_tolerance: 0", "phases.capture.position_tolerance"},
};

TEST(CaptureScenarioFile, ShortScenarioReadsItsPhases) {
  const LoadedCaptureScenario loaded = loadCaptureScenarioFile(kShort);
  EXPECT_EQ(loaded.scenario.name, "short_capture");
  EXPECT_DOUBLE_EQ(loaded.scenario.drift_duration, 0.5);
  EXPECT_DOUBLE_EQ(loaded.scenario.settings.duration, 5.0);
  EXPECT_DOUBLE_EQ(loaded.scenario.settings.rate_tolerance, 0.05);
  EXPECT_NEAR(loaded.scenario.settings.capture_rotation_tolerance, M_PI / 180.0, 1e-15);
  EXPECT_EQ(scenarioFormat(kShort), "srw-capture-scenario/1");
}

TEST(CaptureScenarioFile, RejectsBadScenariosNamingFileAndField) {
  const testing::TemporaryDirectory dir("capture_bad");
  for (const Bad& bad : kBad) {
    const std::string file = variant(dir, bad.name, bad.from, bad.to);
    try {
      loadCaptureScenarioFile(file);
      ADD_FAILURE() << bad.name << " was accepted";
    } catch (const InputError& error) {
      EXPECT_EQ(error.file(), file);
      EXPECT_NE(error.field().find(bad.field), std::string::npos) << bad.name << ": " << error.what();
    }
  }
}

testing::CommandResult srexec(const std::vector<std::string>& arguments) {
  const testing::TemporaryDirectory scratch("srexec_capture_log");
  return testing::runCommand(SRW_APPS_DIR "/srexec", arguments, scratch.path());
}

TEST(SrexecCaptureCli, BadScenarioExitsTwoAndLeavesNoOutput) {
  const testing::TemporaryDirectory dir("srexec_capture_bad");
  const std::string file = variant(dir, "no_detumble.yaml", kBad[0].from, kBad[0].to);
  const std::string out = dir.file("out");
  const testing::CommandResult run = srexec({file, "--output", out});
  EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
  EXPECT_NE(run.err.find("phases"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(SrexecCaptureCli, WritesPhasesHistorySummaryAndPlots) {
  const testing::TemporaryDirectory dir("srexec_capture");
  const std::string out = dir.file("run");
  const testing::CommandResult run = srexec({kShort, "--output", out, "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  std::ifstream summary_file(out + "/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(summary_file);
  EXPECT_EQ(summary["status"], "detumbled");
  EXPECT_TRUE(summary["detumble"]["limits_respected"].get<bool>());
  EXPECT_GT(summary["capture"]["energy_lost_J"].get<double>(), 0.0);
  EXPECT_LT(summary["capture"]["linear_momentum_change_kg_m_s"].get<double>(), 1e-10);
  EXPECT_EQ(summary["capture"]["impulse_force_N_s"].size(), 3u);
  EXPECT_LT(summary["detumble"]["max_position_drift_m"].get<double>(), 1e-9);
  // Drift rows (phase 0) then detumble rows (phase 2), all as wide as the header.
  std::ifstream csv(out + "/history.csv");
  std::string line;
  std::getline(csv, line);
  const auto width = std::count(line.begin(), line.end(), ',');
  int drift = 0, detumble = 0;
  while (std::getline(csv, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), width);
    const std::string phase = line.substr(line.find(',') + 1, 1);
    (phase == "0" ? drift : detumble)++;
  }
  EXPECT_EQ(drift, 5);      // 0, 0.1, .., 0.4 s
  EXPECT_EQ(detumble, 51);  // 0 .. 5 s every 0.1 s
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) {
    for (const char* plot : {"target_rate.png", "base_attitude.png", "internal_force.png", "momentum_balance.png"})
      EXPECT_GT(std::filesystem::file_size(out + "/" + plot), 1000u) << plot;
  }
}


// ---------------------------------------------------------------------------
// The approach phase: srplan's trajectory tracked on the full plant, then the
// grasps close on the tolerances (data/scenarios/capture_approach.yaml).

const std::string kApproach = SRW_DATA_DIR "/scenarios/capture_approach.yaml";

// The shipped approach scenario with its detumble cut short, written beside
// the shipped files' absolute paths.
std::string shortApproach(const testing::TemporaryDirectory& dir, const std::string& name,
                          const std::string& extra_capture_keys, const std::string& target = "capture_reference.yaml") {
  const std::string data = SRW_DATA_DIR;
  std::ofstream(dir.file(name)) << "format: srw-capture-scenario/1\nname: short_approach\n"
                                << "robot: " << data << "/robots/he2013.yaml\n"
                                << "target: " << data << "/targets/" << target << "\n"
                                << "phases:\n  approach: {scenario: " << data
                                << "/scenarios/capture_approach/execute.yaml}\n"
                                << "  capture: {position_tolerance: 0.01, rotation_tolerance_deg: 1.0, "
                                   "velocity_tolerance: 0.05"
                                << extra_capture_keys << "}\n"
                                << "  detumble: {duration: 1, output_interval: 0.1, tolerances: {rate: 0.05, "
                                   "attitude: 0.05}}\n";
  return dir.file(name);
}

TEST(CaptureScenarioFile, ApproachReadsTheTrackingScenario) {
  const LoadedCaptureScenario loaded = loadCaptureScenarioFile(kApproach);
  ASSERT_TRUE(loaded.scenario.approach.has_value());
  const CaptureApproach& approach = *loaded.scenario.approach;
  EXPECT_TRUE(approach.scenario.reference.isTrajectory());
  EXPECT_GT(approach.trajectory_end, 1.0);
  EXPECT_GE(approach.scenario.simulation.duration, approach.trajectory_end);
  EXPECT_LT(loaded.scenario.capture_time, 0.0);  // closes on the tolerances
  // The initial state is the approach's.
  EXPECT_EQ(loaded.scenario.initial_state.q, approach.scenario.initial_state.q);
}

TEST(CaptureScenarioFile, InconsistentPhasesAreErrorsNamingTheField) {
  const testing::TemporaryDirectory dir("capture_approach_bad");
  const double end = loadCaptureScenarioFile(kApproach).scenario.approach->trajectory_end;
  const struct {
    std::string file, field;
  } cases[] = {
      // The grasps cannot close before the arms have arrived.
      {shortApproach(dir, "early.yaml", ", time: " + std::to_string(0.5 * end)), "phases.capture.time"},
      // A schedule off the control period's grid.
      {shortApproach(dir, "off_grid.yaml", ", time: " + std::to_string(std::ceil(end) + 0.0013)),
       "phases.capture.time"},
  };
  for (const auto& c : cases) {
    try {
      loadCaptureScenarioFile(c.file);
      ADD_FAILURE() << c.file << " was accepted";
    } catch (const InputError& error) {
      EXPECT_EQ(error.file(), c.file);
      EXPECT_EQ(error.field(), c.field) << error.what();
    }
  }
  // A drift and an approach, an initial state beside the approach's, a
  // set-point instead of a trajectory.
  const std::string data = SRW_DATA_DIR;
  const std::string head = "format: srw-capture-scenario/1\nrobot: " + data + "/robots/he2013.yaml\ntarget: " + data +
                           "/targets/capture_reference.yaml\n";
  const std::string tail = "  capture: {}\n  detumble: {duration: 1}\n";
  const struct {
    std::string text, field;
  } texts[] = {
      {head + "phases:\n  drift: {duration: 1}\n  approach: {scenario: " + data +
           "/scenarios/capture_approach/execute.yaml}\n" + tail,
       "phases.approach"},
      {head + "initial_state: {joints: {unit: deg, all_arms_positions: [0, 0, 0, 0, 0, 0, 0]}}\n" +
           "phases:\n  approach: {scenario: " + data + "/scenarios/capture_approach/execute.yaml}\n" + tail,
       "initial_state"},
      {head + "phases:\n  approach: {scenario: " + data + "/scenarios/paper.yaml}\n" + tail,
       "phases.approach.scenario"},
      {head + "initial_state: {joints: {unit: deg, all_arms_positions: [0, 0, 0, 0, 0, 0, 0]}}\n" +
           "phases:\n  capture: {time: 3}\n  detumble: {duration: 1}\n",
       "phases.capture.time"},
  };
  int k = 0;
  for (const auto& t : texts) {
    const std::string file = dir.file("text" + std::to_string(k++) + ".yaml");
    std::ofstream(file) << t.text;
    try {
      loadCaptureScenarioFile(file);
      ADD_FAILURE() << t.text << " was accepted";
    } catch (const InputError& error) {
      EXPECT_EQ(error.file(), file);
      EXPECT_EQ(error.field(), t.field) << error.what();
    }
  }
}

nlohmann::json readSummary(const std::string& directory) {
  std::ifstream in(directory + "/summary.json");
  return nlohmann::json::parse(in);
}

TEST(SrexecCaptureCli, ApproachReachesTheHandlesOnTheFullPlantAndTheGraspsClose) {
  const testing::TemporaryDirectory dir("srexec_capture_approach");
  const std::string out = dir.file("run");
  const testing::CommandResult run = srexec({shortApproach(dir, "short.yaml", ""), "--output", out, "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const nlohmann::json summary = readSummary(out);
  const nlohmann::json& approach = summary["approach"];
  EXPECT_EQ(approach["closing"], "tolerances");
  EXPECT_TRUE(approach["within_tolerances"].get<bool>());
  EXPECT_TRUE(approach["limits_respected"].get<bool>());
  // Closed on arrival: at or after the trajectory's end, within the
  // tolerances in position and closing speed for every arm.
  const double closing = summary["capture"]["time_s"].get<double>();
  EXPECT_GE(closing, approach["trajectory_end_s"].get<double>() - 1e-9);
  ASSERT_EQ(summary["capture"]["position_gap_m"].size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(summary["capture"]["position_gap_m"][i].get<double>(), 0.01);
    EXPECT_LT(summary["capture"]["closing_speed_m_s"][i].get<double>(), 0.05);
  }
  EXPECT_NE(summary["status"], "grasp_too_far");
  EXPECT_LT(summary["capture"]["linear_momentum_change_kg_m_s"].get<double>(), 1e-10);
  EXPECT_LT(summary["detumble"]["max_position_drift_m"].get<double>(), 1e-9);
  // Approach rows (phase 1) with the tool-handle gap shrinking to the
  // tolerance, then the detumble rows (phase 2), from the closing on.
  std::ifstream csv(out + "/history.csv");
  std::string line;
  std::getline(csv, line);
  const auto gap_column = std::count(line.begin(), line.end(), ',');  // the last column
  ASSERT_EQ(line.substr(line.rfind(',') + 1), "grasp_gap");
  double first_gap = -1.0, last_gap = -1.0, last_time = -1.0;
  int approach_rows = 0, detumble_rows = 0;
  while (std::getline(csv, line)) {
    ASSERT_EQ(std::count(line.begin(), line.end(), ','), gap_column);
    const double time = std::stod(line.substr(0, line.find(',')));
    EXPECT_GT(time, last_time - 1e-9);
    last_time = time;
    const std::string phase = line.substr(line.find(',') + 1, 1);
    if (phase == "1") {
      const double gap = std::stod(line.substr(line.rfind(',') + 1));
      if (first_gap < 0.0) first_gap = gap;
      last_gap = gap;
      ++approach_rows;
    } else {
      EXPECT_EQ(phase, "2");
      ++detumble_rows;
    }
  }
  EXPECT_GT(first_gap, 0.3);  // the arms start far from the handles
  EXPECT_LT(last_gap, 0.01);
  EXPECT_GT(approach_rows, 10);
  EXPECT_EQ(detumble_rows, 11);
}

TEST(SrexecCaptureCli, ApproachToHandlesThatAreElsewhereEndsGraspTooFar) {
  // The trajectory was planned for the reference cube; the rotated cube's
  // handles are elsewhere, so the tools never reach them: the approach runs
  // to its deadline and the grasp does not close (exit 1, outputs written).
  const testing::TemporaryDirectory dir("srexec_capture_too_far");
  const std::string out = dir.file("run");
  const testing::CommandResult run =
      srexec({shortApproach(dir, "far.yaml", "", "capture_rotated.yaml"), "--output", out, "--quiet"});
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  const nlohmann::json summary = readSummary(out);
  EXPECT_EQ(summary["status"], "grasp_too_far");
  EXPECT_EQ(summary["approach"]["closing"], "deadline");
  EXPECT_FALSE(summary["approach"]["within_tolerances"].get<bool>());
  EXPECT_NE(summary["message"].get<std::string>().find("cannot close"), std::string::npos);
}


TEST(SrexecCaptureCli, ViewIsWrittenWithTheTargetAndItsGrasps) {
  const testing::TemporaryDirectory dir("srexec_capture_view");
  const std::string out = dir.file("run");
  const testing::CommandResult run = srexec({kShort, "--output", out, "--quiet", "--view"});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  ASSERT_TRUE(std::filesystem::exists(out + "/view.html"));
  const std::string page = readAll(out + "/view.html");
  EXPECT_NE(page.find("\"target_tumbling\""), std::string::npos);  // the target's box, by name
  for (const char* frame : {"arm1 grasp", "arm2 grasp", "arm3 grasp"})
    EXPECT_NE(page.find(frame), std::string::npos) << frame;
  // Every recorded instant (drift 5 + detumble 51) is a frame of the page.
  std::size_t frames = 0;
  for (std::size_t at = page.find("\"poses\""); at != std::string::npos; at = page.find("\"poses\"", at + 1)) ++frames;
  EXPECT_EQ(frames, 56u);

  // The target moves in the page: each frame's world_motion D carries the
  // box as given (its capture pose) to the target's pose at that instant.
  const std::string open = "<script type=\"application/json\" id=\"srview-data\">";
  const std::size_t begin = page.find(open) + open.size();
  const nlohmann::json data = nlohmann::json::parse(page.substr(begin, page.find("</script>", begin) - begin));
  const auto pose = [](const nlohmann::json& a, std::size_t at) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Vec3(a[at], a[at + 1], a[at + 2]);
    X.linear() = Eigen::Quaterniond(a[at + 3], a[at + 4], a[at + 5], a[at + 6]).normalized().toRotationMatrix();
    return X;
  };
  Eigen::Isometry3d box_given = Eigen::Isometry3d::Identity();
  for (const auto& o : data["objects"])
    if (o["body"] == -1 && o["type"] == "box")
      box_given = pose(nlohmann::json::array({o["center"][0], o["center"][1], o["center"][2], o["quaternion"][0],
                                              o["quaternion"][1], o["quaternion"][2], o["quaternion"][3]}),
                       0);
  // Independent: the file's cube (isotropic inertia, centre of mass at the
  // box centre) drifts as X(t) = (p0 + v t, exp([w_I] t) R0), closed form.
  const Vec3 p0(3.4, 0.0, 0.0), v(0.005, 0.0, 0.0);
  const Vec3 w = Vec3(2.0, -1.5, 2.5) * M_PI / 180.0;
  const auto free_pose = [&](double t) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(w.norm() * t, w.normalized()).toRotationMatrix();
    X.translation() = p0 + v * t;
    return X;
  };
  const double capture = 0.5;
  EXPECT_LT((box_given.translation() - free_pose(capture).translation()).norm(), 1e-4);
  // history.csv's target attitude, by time.
  std::map<long, Mat3> history_attitude;
  {
    std::ifstream csv(out + "/history.csv");
    std::string line;
    std::getline(csv, line);
    while (std::getline(csv, line)) {
      std::vector<double> cells;
      std::stringstream row(line);
      for (std::string cell; std::getline(row, cell, ',');) cells.push_back(std::atof(cell.c_str()));
      history_attitude[std::lround(cells[0] * 1000)] = rotationFromRollPitchYaw(Vec3(cells[5], cells[6], cells[7]));
    }
  }
  int drifting = 0, carried = 0;
  for (const auto& f : data["frames_data"]) {
    ASSERT_TRUE(f.contains("world_motion"));
    const double t = f["time"];
    const Eigen::Isometry3d box = pose(f["world_motion"], 0) * box_given;
    if (t < capture - 1e-9) {
      const Eigen::Isometry3d expected = free_pose(t) * free_pose(capture).inverse() * box_given;
      EXPECT_LT((box.translation() - expected.translation()).norm(), 1e-4) << "t = " << t;
      EXPECT_LT(Eigen::AngleAxisd(box.linear() * expected.linear().transpose()).angle(), 1e-4) << "t = " << t;
      ++drifting;
    } else {
      // Carried by the grasp: its attitude is the simulated one, and the
      // moved grasp frames are where the robot's tools are.
      const Mat3& R_IT = history_attitude.at(std::lround(t * 1000));
      const Mat3 expected = R_IT * history_attitude.at(std::lround(capture * 1000)).transpose() * box_given.linear();
      EXPECT_LT(Eigen::AngleAxisd(box.linear() * expected.transpose()).angle(), 1e-4) << "t = " << t;
      int arm = 0;
      for (const auto& g : data["frames"]) {
        if (g["kind"] != "grasp") continue;
        const Vec3 grasp = pose(f["world_motion"], 0) *
                           Vec3(g["position"][0], g["position"][1], g["position"][2]);
        const Vec3 tool(f["tools"][3 * arm], f["tools"][3 * arm + 1], f["tools"][3 * arm + 2]);
        EXPECT_LT((grasp - tool).norm(), 1e-4) << "t = " << t << ", arm " << arm;
        ++arm;
      }
      ++carried;
    }
  }
  EXPECT_EQ(drifting, 5);
  EXPECT_EQ(carried, 51);
  // The detumble turns the captured target: a fixed box would be wrong.
  const Eigen::Isometry3d last = pose(data["frames_data"].back()["world_motion"], 0);
  EXPECT_GT(Eigen::AngleAxisd(last.linear()).angle() + last.translation().norm(), 1e-3);
  // Without --view, no page.
  const std::string plain = dir.file("plain");
  ASSERT_EQ(srexec({kShort, "--output", plain, "--quiet"}).exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(plain + "/view.html"));
}

}  // namespace
}  // namespace srw
