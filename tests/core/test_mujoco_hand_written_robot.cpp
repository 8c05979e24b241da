// The reference robot as core loads it (data/robots/he2013.yaml through
// loadRobotFile) against a description written by hand from the digest's
// tables (tests/data/robots/he2013_by_hand.xml), compiled by MuJoCo. The
// other cross-check (test_mujoco_crosscheck) feeds MuJoCo core's own export
// of the loaded Model, so a misreading of the robot file or of the digest's
// conventions (an axis sign, the mount rotation, the inertia reference
// point, a static moment) would appear on both sides and pass; here the two
// sides share nothing but the digest. Compared at seeded random states: the
// mass matrix, Q_N, every body's pose and centre of mass, and the tools'
// poses; the entry-by-entry scales are those of test_mujoco_crosscheck. The
// same comparison is made on what srmodel prints for seeded random state
// files, the user's way in.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>

#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "tests/support/mujoco_robot.hpp"
#include "tests/support/random_state.hpp"
#include "tests/support/reference_robot.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"

namespace srw {
namespace {

using testing::MujocoRobot;
using testing::position;
using testing::rotation;

constexpr double kTolerance = 1e-9;
constexpr int kStates = 20;

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

const MujocoRobot& byHand() {
  static const MujocoRobot robot(readFile(SRW_TEST_DATA_DIR "/robots/he2013_by_hand.xml"));
  return robot;
}

// core's "arm2/link5" is the hand-written file's "a2_link5".
std::string handName(const std::string& core_name) {
  const std::size_t slash = core_name.find('/');
  if (slash == std::string::npos) return core_name;
  return "a" + core_name.substr(3, slash - 3) + "_" + core_name.substr(slash + 1);
}

TEST(HandWrittenReferenceRobot, HasCoresOrderingOfCoordinates) {
  const Model& model = testing::referenceRobot();
  const mjModel* m = byHand().m();
  ASSERT_EQ(m->nq, model.nq);
  ASSERT_EQ(m->nv, model.nv);
  ASSERT_EQ(m->nbody, static_cast<int>(model.bodies.size()) + 1);
  for (std::size_t k = 1; k < model.bodies.size(); ++k) {
    const Body& body = model.bodies[k];
    const int id = byHand().id(mjOBJ_BODY, handName(body.name));
    const int joint = m->body_jntadr[id];
    EXPECT_EQ(m->jnt_qposadr[joint], model.jointConfigIndex(body.joint)) << body.name;
    EXPECT_EQ(m->jnt_dofadr[joint], model.jointVelocityIndex(body.joint)) << body.name;
    EXPECT_EQ(m->body_parentid[id], byHand().id(mjOBJ_BODY, handName(model.bodies[body.parent].name))) << body.name;
  }
  EXPECT_NEAR(mj_getTotalmass(m), 3810.0, 1e-9);
  EXPECT_NEAR(model.total_mass, 3810.0, 1e-9);
}

TEST(HandWrittenReferenceRobot, BodyCentreOfMassAndToolPosesMatch) {
  const Model& model = testing::referenceRobot();
  Data data(model);
  const mjModel* m = byHand().m();
  mjData* d = byHand().d();
  std::mt19937 rng(1601);
  for (int trial = 0; trial < kStates; ++trial) {
    SCOPED_TRACE("state " + std::to_string(trial));
    const VecX q = testing::randomConfiguration(model, rng);
    byHand().setState(q, VecX::Zero(model.nv), VecX::Zero(model.nv));
    mj_forward(m, d);
    forwardKinematics(model, data, q);
    for (std::size_t k = 0; k < model.bodies.size(); ++k) {
      const int id = byHand().id(mjOBJ_BODY, handName(model.bodies[k].name));
      EXPECT_LT((data.p_IL[k] - position(d->xpos + 3 * id)).norm(), kTolerance) << model.bodies[k].name;
      EXPECT_LT((data.R_IL[k] - rotation(d->xmat + 9 * id)).norm(), kTolerance) << model.bodies[k].name;
      EXPECT_LT((data.p_ICm[k] - position(d->xipos + 3 * id)).norm(), kTolerance) << model.bodies[k].name;
    }
    for (int a = 0; a < 3; ++a) {
      const int site = byHand().id(mjOBJ_SITE, "a" + std::to_string(a + 1) + "_tool");
      const Eigen::Isometry3d X_IT = toolPose(model, data, a);
      EXPECT_LT((X_IT.translation() - position(d->site_xpos + 3 * site)).norm(), kTolerance) << "arm " << a + 1;
      EXPECT_LT((X_IT.linear() - rotation(d->site_xmat + 9 * site)).norm(), kTolerance) << "arm " << a + 1;
    }
  }
}

TEST(HandWrittenReferenceRobot, MassMatrixMatches) {
  const Model& model = testing::referenceRobot();
  Data data(model);
  const mjModel* m = byHand().m();
  mjData* d = byHand().d();
  std::mt19937 rng(1602);
  for (int trial = 0; trial < kStates; ++trial) {
    SCOPED_TRACE("state " + std::to_string(trial));
    const VecX q = testing::randomConfiguration(model, rng);
    byHand().setState(q, VecX::Zero(model.nv), VecX::Zero(model.nv));
    mj_forward(m, d);
    const MatX theirs = byHand().massMatrix();
    const MatX ours = massMatrix(model, data, q);
    EXPECT_LT(testing::worstScaledMatrixError(ours, theirs), kTolerance);
  }
}

TEST(HandWrittenReferenceRobot, NonlinearEffectsMatchMujocosBiasForces) {
  const Model& model = testing::referenceRobot();
  Data data(model);
  const mjModel* m = byHand().m();
  mjData* d = byHand().d();
  std::mt19937 rng(1603);
  for (int trial = 0; trial < kStates; ++trial) {
    SCOPED_TRACE("state " + std::to_string(trial));
    const VecX q = testing::randomConfiguration(model, rng);
    const VecX u = testing::randomSpeeds(model, rng);
    byHand().setState(q, u, VecX::Zero(model.nv));
    mj_forward(m, d);
    const VecX theirs = byHand().vector(d->qfrc_bias);  // no gravity, springs or dampers
    const VecX ours = nonlinearEffects(model, data, q, u);
    ASSERT_GT(theirs.norm(), 0.0);
    EXPECT_LT(testing::worstScaledForceError(ours, theirs, byHand().massMatrix()), kTolerance);
  }
}

std::string numbers(const VecX& values) {
  std::string out = "[";
  char buffer[32];
  for (int i = 0; i < values.size(); ++i) {
    std::snprintf(buffer, sizeof buffer, "%s%.17g", i ? ", " : "", values[i]);
    out += buffer;
  }
  return out + "]";
}

// A state file (srw-state/1, radians) for q and u of the reference robot.
std::string stateFile(const Model& model, const VecX& q, const VecX& u) {
  std::string text = "format: srw-state/1\nbase:\n";
  text += "  position: " + numbers(q.head<3>()) + "\n";
  text += "  attitude_quaternion: " + numbers(q.segment<4>(3)) + "\n";
  text += "  velocity: " + numbers(u.head<3>()) + "\n";
  text += "  angular_velocity: " + numbers(u.segment<3>(3)) + "\n";
  text += "joints:\n  unit: rad\n  positions:\n";
  for (const Arm& arm : model.arms) text += "    - " + numbers(q.segment(7 + arm.first_joint, 7)) + "\n";
  text += "  rates:\n";
  for (const Arm& arm : model.arms) text += "    - " + numbers(u.segment(6 + arm.first_joint, 7)) + "\n";
  return text;
}

MatX matrixFromJson(const nlohmann::json& rows) {
  MatX M(rows.size(), rows.at(0).size());
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < rows[r].size(); ++c) M(r, c) = rows[r][c].get<double>();
  return M;
}

TEST(HandWrittenReferenceRobot, SrmodelsPrintedStateMatchesAtRandomStates) {
  const std::string srmodel = SRW_APPS_DIR "/srmodel";
  ASSERT_TRUE(std::ifstream(srmodel).good()) << srmodel << " is not built";
  const Model& model = testing::referenceRobot();
  const mjModel* m = byHand().m();
  mjData* d = byHand().d();
  const testing::TemporaryDirectory directory("srw_hand_written");
  std::mt19937 rng(1604);
  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE("state " + std::to_string(trial));
    const VecX q = testing::randomConfiguration(model, rng);
    const VecX u = testing::randomSpeeds(model, rng);
    const std::string state = directory.write("state.yaml", stateFile(model, q, u));
    const testing::CommandResult result =
        testing::runCommand(srmodel, {SRW_DATA_DIR "/robots/he2013.yaml", "--state", state}, directory.path());
    ASSERT_EQ(result.exit_code, 0) << result.err;
    const nlohmann::json printed = nlohmann::json::parse(result.out);
    byHand().setState(q, u, VecX::Zero(model.nv));
    mj_forward(m, d);
    const MatX M = byHand().massMatrix();
    EXPECT_LT(testing::worstScaledMatrixError(matrixFromJson(printed["M"]), M), kTolerance);
    VecX Q_N(model.nv);
    for (int i = 0; i < model.nv; ++i) Q_N[i] = printed["Q_N"].at(i).get<double>();
    EXPECT_LT(testing::worstScaledForceError(Q_N, byHand().vector(d->qfrc_bias), M), kTolerance);
    for (int a = 0; a < 3; ++a) {
      const int site = byHand().id(mjOBJ_SITE, "a" + std::to_string(a + 1) + "_tool");
      const nlohmann::json& tool = printed["tools"].at(a);
      const Vec3 p(tool["position"][0].get<double>(), tool["position"][1].get<double>(), tool["position"][2].get<double>());
      EXPECT_LT((p - position(d->site_xpos + 3 * site)).norm(), kTolerance) << "arm " << a + 1;
      EXPECT_LT((matrixFromJson(tool["rotation"]) - rotation(d->site_xmat + 9 * site)).norm(), kTolerance)
          << "arm " << a + 1;
    }
  }
}

}  // namespace
}  // namespace srw
