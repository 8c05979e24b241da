// The srmodel command-line tool, run as a user would: exit codes (0 ok,
// 2 bad input), messages naming file and field, the JSON it prints at a
// state (checked for shape and against invariants of its own numbers), the
// free-drift output directory (complete or absent) and the exports.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/robot_file.hpp"
#include "core/state_file.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"

namespace srw {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kSrmodel = SRW_APPS_DIR "/srmodel";
const std::string kReferenceRobot = SRW_DATA_DIR "/robots/he2013.yaml";
const std::string kPaperInitial = SRW_DATA_DIR "/states/paper_initial.yaml";
const std::string kMovingState = SRW_TEST_DATA_DIR "/states/moving.yaml";

using testing::readFile;
using RunResult = testing::CommandResult;

class SrmodelCli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(kSrmodel)) << kSrmodel << " is not built (build the srmodel target first)";
  }

  RunResult run(const std::vector<std::string>& arguments) const {
    return testing::runCommand(kSrmodel, arguments, directory_);
  }

  std::string path(const std::string& name) const { return (directory_ / name).string(); }

  // Everything in the temporary directory but the given names.
  std::vector<std::string> entriesExcept(const std::vector<std::string>& expected) const {
    std::vector<std::string> others;
    for (const auto& entry : fs::directory_iterator(directory_)) {
      const std::string name = entry.path().filename().string();
      if (std::find(expected.begin(), expected.end(), name) == expected.end()) others.push_back(name);
    }
    return others;
  }

  // Removed with the fixture, whatever the test's outcome.
  const testing::TemporaryDirectory scratch_{"srw_srmodel_cli"};
  const fs::path directory_ = scratch_.path();
};

MatX matrixFromJson(const json& rows) {
  MatX M(rows.size(), rows.empty() ? 0 : rows[0].size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r].size(), static_cast<std::size_t>(M.cols())) << "row " << r;
    for (std::size_t c = 0; c < rows[r].size() && c < static_cast<std::size_t>(M.cols()); ++c)
      M(r, c) = rows[r][c].get<double>();
  }
  return M;
}

Vec3 vec3FromJson(const json& v) {
  EXPECT_EQ(v.size(), 3u);
  return Vec3(v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>());
}

// The keys the issue asks for, with the sizes of the reference robot.
void expectStateJsonShape(const json& result) {
  for (const char* key : {"M", "Q_N", "linear_momentum", "angular_momentum", "kinetic_energy", "tools"})
    EXPECT_TRUE(result.contains(key)) << "no key " << key;
  ASSERT_TRUE(result["M"].is_array());
  ASSERT_EQ(result["M"].size(), 27u);
  for (const json& row : result["M"]) EXPECT_EQ(row.size(), 27u);
  EXPECT_EQ(result["Q_N"].size(), 27u);
  EXPECT_EQ(result["linear_momentum"].size(), 3u);
  EXPECT_EQ(result["angular_momentum"].size(), 3u);
  EXPECT_TRUE(result["kinetic_energy"].is_number());
  ASSERT_EQ(result["tools"].size(), 3u);
  for (const json& tool : result["tools"]) {
    ASSERT_TRUE(tool.contains("position"));
    ASSERT_TRUE(tool.contains("rotation"));
    EXPECT_EQ(tool["position"].size(), 3u);
    ASSERT_EQ(tool["rotation"].size(), 3u);
    for (const json& row : tool["rotation"]) EXPECT_EQ(row.size(), 3u);
    // A rotation: orthonormal, right-handed.
    const MatX R = matrixFromJson(tool["rotation"]);
    EXPECT_LT((R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  }
}

TEST_F(SrmodelCli, HelpExitsZeroAndDescribesTheOptions) {
  const RunResult help = run({"--help"});
  EXPECT_EQ(help.exit_code, 0) << help.err;
  for (const char* word : {"srmodel", "--state", "--export-mjcf", "--export-urdf", "--drift", "--output"})
    EXPECT_NE(help.out.find(word), std::string::npos) << word << " not in --help:\n" << help.out;
}

TEST_F(SrmodelCli, SummaryOfTheReferenceRobot) {
  const RunResult summary = run({kReferenceRobot});
  EXPECT_EQ(summary.exit_code, 0) << summary.err;
  // Table 3: 3600 kg + 3 x 70 kg.
  EXPECT_NE(summary.out.find("3810 kg"), std::string::npos) << summary.out;
  EXPECT_NE(summary.out.find("joints 21"), std::string::npos) << summary.out;
  EXPECT_NE(summary.out.find("nv = 27"), std::string::npos) << summary.out;
  for (const char* arm : {"arm1", "arm2", "arm3"}) EXPECT_NE(summary.out.find(arm), std::string::npos) << arm;
  EXPECT_EQ(summary.err, "");
}

TEST_F(SrmodelCli, StateJsonAtThePaperInitialState) {
  const RunResult result = run({kReferenceRobot, "--state", kPaperInitial});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const json output = json::parse(result.out);
  expectStateJsonShape(output);
  const MatX M = matrixFromJson(output["M"]);
  EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-12 * M.cwiseAbs().maxCoeff());
  EXPECT_EQ(Eigen::LLT<MatX>(M).info(), Eigen::Success) << "M not positive definite";
  // The total mass sits on the diagonal of the translational block.
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(M(i, i), 3810.0, 1e-9);
  // At rest: no velocity-product forces, no momentum, no energy.
  for (const json& value : output["Q_N"]) EXPECT_EQ(value.get<double>(), 0.0);
  EXPECT_EQ(vec3FromJson(output["linear_momentum"]).norm(), 0.0);
  EXPECT_EQ(vec3FromJson(output["angular_momentum"]).norm(), 0.0);
  EXPECT_EQ(output["kinetic_energy"].get<double>(), 0.0);

  // The numbers are the library's at that state, printed without loss.
  const Model model = loadRobotFile(kReferenceRobot);
  const RobotState state = loadStateFile(model, kPaperInitial);
  Data data(model);
  EXPECT_EQ(M, massMatrix(model, data, state.q));
  forwardKinematics(model, data, state.q);
  for (int a = 0; a < 3; ++a) {
    const Eigen::Isometry3d X = toolPose(model, data, a);
    EXPECT_EQ(vec3FromJson(output["tools"][a]["position"]), X.translation()) << "arm " << a;
    EXPECT_EQ(matrixFromJson(output["tools"][a]["rotation"]), MatX(X.linear())) << "arm " << a;
  }
}

// Every speed non-zero. The printed momenta and energy must agree with the
// printed M: T = u^T M u / 2; the rows of M for v_IB give the linear momentum
// (dT/dv_IB = P); the rows for w_IB_B give the angular momentum about the base
// centre of mass in base axes, H_B = R_IB^T (L_com + (c - p_IB) x P).
TEST_F(SrmodelCli, StateJsonIsConsistentWithItsMassMatrix) {
  const RunResult result = run({kReferenceRobot, "--state", kMovingState});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const json output = json::parse(result.out);
  expectStateJsonShape(output);
  const MatX M = matrixFromJson(output["M"]);

  const Model model = loadRobotFile(kReferenceRobot);
  const RobotState state = loadStateFile(model, kMovingState);
  const VecX Mu = M * state.u;
  const double T = output["kinetic_energy"].get<double>();
  EXPECT_GT(T, 0.0);
  EXPECT_NEAR(T, 0.5 * state.u.dot(Mu), 1e-12 * T);

  const Vec3 P = vec3FromJson(output["linear_momentum"]);
  EXPECT_LT((P - Mu.head<3>()).norm(), 1e-12 * P.norm());

  ASSERT_TRUE(output.contains("center_of_mass"));
  const Vec3 c = vec3FromJson(output["center_of_mass"]);
  Data data(model);
  forwardKinematics(model, data, state.q);
  Vec3 weighted = Vec3::Zero();
  for (std::size_t k = 0; k < model.bodies.size(); ++k) weighted += model.bodies[k].mass * data.p_ICm[k];
  EXPECT_LT((c - weighted / model.total_mass).norm(), 1e-12);

  const Mat3 R_IB = Eigen::Quaterniond(state.q[3], state.q[4], state.q[5], state.q[6]).toRotationMatrix();
  const Vec3 L_com = vec3FromJson(output["angular_momentum"]);
  const Vec3 H_B = R_IB.transpose() * (L_com + (c - Vec3(state.q.head<3>())).cross(P));
  EXPECT_LT((H_B - Mu.segment<3>(3)).norm(), 1e-10 * (1.0 + H_B.norm()));

  double largest = 0.0;
  for (const json& value : output["Q_N"]) largest = std::max(largest, std::abs(value.get<double>()));
  EXPECT_GT(largest, 0.0) << "Q_N is zero at a moving state";
}

TEST_F(SrmodelCli, BadRobotFileExitsTwoNamingFileAndField) {
  const std::string file = SRW_TEST_DATA_DIR "/robots/bad/negative_mass.yaml";
  const RunResult result = run({file});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find(file), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("arms[0].links[1].mass"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("positive"), std::string::npos) << result.err;
  EXPECT_EQ(result.out, "");
}

TEST_F(SrmodelCli, NonPhysicalInertiaExitsTwo) {
  const std::string file = SRW_TEST_DATA_DIR "/robots/bad/inertia_triangle_about_com.yaml";
  const RunResult result = run({file, "--state", kPaperInitial});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find(file), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("arms[0].links[1].inertia"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("triangle inequality"), std::string::npos) << result.err;
}

TEST_F(SrmodelCli, MalformedYamlExitsTwo) {
  const std::string file = SRW_TEST_DATA_DIR "/robots/bad/malformed_indentation.yaml";
  const RunResult result = run({file});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find(file), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("line 7"), std::string::npos) << result.err;
}

TEST_F(SrmodelCli, MissingRobotFileExitsTwo) {
  const std::string file = path("no_such_robot.yaml");
  const RunResult result = run({file});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find(file), std::string::npos) << result.err;
}

TEST_F(SrmodelCli, BadStateFileExitsTwoNamingFileAndField) {
  const std::string file = SRW_TEST_DATA_DIR "/states/bad/unknown_unit.yaml";
  const RunResult result = run({kReferenceRobot, "--state", file});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find(file), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("joints.unit"), std::string::npos) << result.err;
  EXPECT_EQ(result.out, "");
}

TEST_F(SrmodelCli, DriftWritesItsOutputDirectory) {
  const std::string output = path("drift");
  const RunResult result =
      run({kReferenceRobot, "--state", kMovingState, "--drift", "0.2", "--output", output, "--quiet"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  ASSERT_TRUE(fs::is_directory(output));
  EXPECT_TRUE(fs::exists(output + "/drift_summary.json"));
  const json summary = json::parse(readFile(output + "/drift_summary.json"));
  EXPECT_EQ(summary["duration_s"].get<double>(), 0.2);

  // drift.csv: a header, then t = 0, 0.02, ..., 0.2 s.
  std::ifstream csv(output + "/drift.csv");
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line.rfind("time_s,", 0), 0u) << line;
  std::vector<std::string> header;
  {
    std::stringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) header.push_back(field);
  }
  const std::size_t energy_column =
      std::find(header.begin(), header.end(), "kinetic_energy_J") - header.begin();
  ASSERT_LT(energy_column, header.size()) << line;
  std::vector<double> times, energies;
  while (std::getline(csv, line)) {
    std::stringstream fields(line);
    std::string field;
    std::vector<double> values;
    while (std::getline(fields, field, ',')) values.push_back(std::stod(field));
    ASSERT_GT(values.size(), energy_column);
    times.push_back(values[0]);
    energies.push_back(values[energy_column]);
  }
  ASSERT_EQ(times.size(), 11u);
  for (std::size_t k = 0; k < times.size(); ++k) EXPECT_NEAR(times[k], 0.02 * k, 1e-12);
  // No force, no torque: the energy the file reports stays put.
  for (double T : energies) EXPECT_NEAR(T, energies[0], 1e-9 * energies[0]);
  EXPECT_GT(energies[0], 0.0);
  // Nothing but the committed directory is left beside it.
  EXPECT_EQ(entriesExcept({"drift"}), std::vector<std::string>{});
}

TEST_F(SrmodelCli, FailedDriftLeavesNoOutputDirectory) {
  const std::string output = path("drift");
  const RunResult result = run({kReferenceRobot, "--state", SRW_TEST_DATA_DIR "/states/bad/wrong_joint_count.yaml",
                                "--drift", "0.1", "--output", output, "--quiet"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("joints.positions[1]"), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(output));
  EXPECT_EQ(entriesExcept({}), std::vector<std::string>{});
}

TEST_F(SrmodelCli, FailedDriftKeepsAnEarlierOutputIntact) {
  const std::string output = path("drift");
  fs::create_directories(output);
  std::ofstream(output + "/earlier.txt") << "earlier run\n";
  const RunResult result = run({kReferenceRobot, "--state", SRW_TEST_DATA_DIR "/states/bad/unknown_unit.yaml",
                                "--drift", "0.1", "--output", output, "--quiet"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(readFile(output + "/earlier.txt"), "earlier run\n");
  EXPECT_EQ(entriesExcept({"drift"}), std::vector<std::string>{});
}

TEST_F(SrmodelCli, DriftWithoutOutputIsBadInput) {
  const RunResult result = run({kReferenceRobot, "--state", kPaperInitial, "--drift", "0.1"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("--output"), std::string::npos) << result.err;
}

TEST_F(SrmodelCli, ExportsWriteMjcfAndUrdf) {
  const std::string mjcf = path("he2013.xml"), urdf = path("he2013.urdf");
  const RunResult result = run({kReferenceRobot, "--export-mjcf", mjcf, "--export-urdf", urdf});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string mjcf_text = readFile(mjcf), urdf_text = readFile(urdf);
  EXPECT_NE(mjcf_text.find("<mujoco model=\"he2013\">"), std::string::npos);
  EXPECT_NE(mjcf_text.find("</mujoco>"), std::string::npos);
  EXPECT_EQ(urdf_text.rfind("<?xml", 0), 0u);
  EXPECT_NE(urdf_text.find("<robot name=\"he2013\">"), std::string::npos);
  EXPECT_NE(urdf_text.find("</robot>"), std::string::npos);
  EXPECT_EQ(result.out, "") << "exports print no summary";
  EXPECT_EQ(entriesExcept({"he2013.xml", "he2013.urdf"}), std::vector<std::string>{}) << "temporary files left";
}

TEST_F(SrmodelCli, ExportOfABadRobotWritesNothing) {
  const std::string mjcf = path("bad.xml");
  const RunResult result = run({SRW_TEST_DATA_DIR "/robots/bad/zero_axis.yaml", "--export-mjcf", mjcf});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("arms[0].links[1].joint.axis"), std::string::npos) << result.err;
  EXPECT_EQ(entriesExcept({}), std::vector<std::string>{});
}

// Known app bugs (see the report of issue 2's loader tests). Enable when fixed.

// The exit-code contract says 2 for bad usage; CLI11_PARSE returns CLI11's own
// codes (106 for a missing argument, 109 for an unknown option).
TEST_F(SrmodelCli, UsageErrorsExitTwo) {
  EXPECT_EQ(run({}).exit_code, 2);
  EXPECT_EQ(run({kReferenceRobot, "--no-such-option"}).exit_code, 2);
  EXPECT_EQ(run({kReferenceRobot, "--drift", "not-a-number"}).exit_code, 2);
}

// Bad input must leave no output: the exports are written before the state
// file (and --drift's value) are checked.
TEST_F(SrmodelCli, BadStateWithExportWritesNothing) {
  const std::string mjcf = path("he2013.xml");
  const RunResult result =
      run({kReferenceRobot, "--export-mjcf", mjcf, "--state", SRW_TEST_DATA_DIR "/states/bad/unknown_unit.yaml"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_FALSE(fs::exists(mjcf));
}

}  // namespace
}  // namespace srw
