// The URDF importer against MuJoCo reading the same hand-written
// third-party URDF (tests/data/robots/third_party_arm.urdf), and the MJCF
// export's limits as MuJoCo compiles them.
//
// MuJoCo 2.2.2 loads a URDF as a fixed-base model (root link welded to the
// world) with gravity on; the test sets gravity to zero. The file keeps its
// fixed links as bodies (`<mujoco><compiler fusestatic="false"/>`), so the
// tool frame tool0 is a body whose pose MuJoCo computes. Our model mounts the
// arm on a free-floating base: the joint block of M and the joint part of
// Q_N at zero base velocity are the fixed-base quantities, and poses are
// compared in the mount (= MuJoCo world) frame.
//
// Inertias: MuJoCo diagonalises each URDF full inertia with its own Jacobi
// solver, accurate to ~1e-7 relative only (see test_mujoco_crosscheck.cpp).
// The test checks that, then replaces each body's principal frame and moments
// with an exact eigen-decomposition of the file's inertia rotated by the
// file's inertial rpy (the only computation of ours on MuJoCo's side), so the
// 1e-12 comparison sees the importer's merging and frames, not MuJoCo's
// eigen-solver.
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <cstdint>
#include <fstream>
#include <random>
#include <set>

#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/model_export.hpp"
#include "core/robot_file.hpp"
#include "core/rotation.hpp"
#include "tests/support/mujoco_robot.hpp"
#include "tests/support/random_state.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"

namespace srw {
namespace {

using testing::MujocoRobot;
using testing::TemporaryDirectory;

// A closed box mesh (binary STL) for the forearm's mesh collision, which
// MuJoCo loads and the importer skips.
void writeBoxStl(const std::string& path) {
  const float h[3] = {0.12f, 0.04f, 0.04f};
  std::vector<std::array<float, 3>> v;
  for (int i = 0; i < 8; ++i) v.push_back({(i & 1 ? 1 : -1) * h[0], (i & 2 ? 1 : -1) * h[1], (i & 4 ? 1 : -1) * h[2]});
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  std::ofstream out(path, std::ios::binary);
  const char header[80] = "box";
  out.write(header, 80);
  const std::uint32_t count = 12;
  out.write(reinterpret_cast<const char*>(&count), 4);
  for (const auto& face : faces) {
    const float normal[3] = {0, 0, 0};
    out.write(reinterpret_cast<const char*>(normal), 12);
    for (int corner : face) out.write(reinterpret_cast<const char*>(v[corner].data()), 12);
    const std::uint16_t attribute = 0;
    out.write(reinterpret_cast<const char*>(&attribute), 2);
  }
}

Mat3 rowMajor(const mjtNum* r) {
  Mat3 R;
  R << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
  return R;
}

TEST(MujocoUrdfImport, ThirdPartyArmMatchesMujocoLoadingTheSameUrdf) {
  TemporaryDirectory directory;
  const std::string urdf_text = testing::readFile(SRW_TEST_DATA_DIR "/robots/third_party_arm.urdf");
  const std::string urdf_file = directory.write("third_party_arm.urdf", urdf_text);
  writeBoxStl(directory.file("forearm.stl"));
  std::unique_ptr<MujocoRobot> mujoco = MujocoRobot::fromFile(urdf_file);
  mjModel* m = mujoco->mutableModel();
  mjData* d = mujoco->d();
  for (int i = 0; i < 3; ++i) m->opt.gravity[i] = 0.0;
  ASSERT_EQ(m->nv, 5);

  // Exact inertias on MuJoCo's side (see the file comment).
  const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(urdf_text);
  ASSERT_TRUE(urdf_model);
  double worst_compiled_inertia = 0.0;
  for (int b = 1; b < m->nbody; ++b) {
    const urdf::LinkConstSharedPtr link = urdf_model->getLink(mj_id2name(m, mjOBJ_BODY, b));
    ASSERT_TRUE(link) << mj_id2name(m, mjOBJ_BODY, b);
    if (!link->inertial || link->inertial->mass == 0.0) continue;
    const urdf::Inertial& inertial = *link->inertial;
    Mat3 I;
    I << inertial.ixx, inertial.ixy, inertial.ixz, inertial.ixy, inertial.iyy, inertial.iyz, inertial.ixz,
        inertial.iyz, inertial.izz;
    double roll, pitch, yaw;
    inertial.origin.rotation.getRPY(roll, pitch, yaw);
    const Mat3 R_LI = rotationFromRollPitchYaw(Vec3(roll, pitch, yaw));
    const Mat3 I_L = R_LI * I * R_LI.transpose();
    const Mat3 R_Lp_theirs =
        Eigen::Quaterniond(m->body_iquat[4 * b], m->body_iquat[4 * b + 1], m->body_iquat[4 * b + 2],
                           m->body_iquat[4 * b + 3])
            .toRotationMatrix();
    const Mat3 I_theirs = R_Lp_theirs * Vec3(m->body_inertia + 3 * b).asDiagonal() * R_Lp_theirs.transpose();
    EXPECT_LT((I_theirs - I_L).norm(), 1e-5 * I_L.norm()) << link->name << ": MuJoCo compiled another inertia";
    worst_compiled_inertia = std::max(worst_compiled_inertia, (I_theirs - I_L).norm() / I_L.norm());
    EXPECT_EQ(m->body_mass[b], inertial.mass);
    const Eigen::SelfAdjointEigenSolver<Mat3> eigen(I_L);
    Mat3 R_Lp = eigen.eigenvectors();
    if (R_Lp.determinant() < 0) R_Lp.col(2) *= -1.0;
    const Eigen::Vector4d q = quaternionFromRotation(R_Lp);
    for (int i = 0; i < 4; ++i) m->body_iquat[4 * b + i] = q[i];
    for (int i = 0; i < 3; ++i) m->body_inertia[3 * b + i] = eigen.eigenvalues()[i];
  }

  std::printf("MuJoCo's own diagonalisation of the URDF inertias: %.1e relative (replaced by exact ones)\n",
              worst_compiled_inertia);
  const Model model = loadRobotFile(SRW_TEST_DATA_DIR "/robots/third_party_mounted.yaml");
  ASSERT_EQ(model.nj, 5);
  Data data(model);
  // The mount frame in the base (from the robot file).
  const Mat3 R_BMount = rotationFromRollPitchYaw(Vec3(20, -35, 40) * (3.14159265358979323846 / 180.0));
  const Vec3 p_BMount(0.6, 0.1, 0.5);
  const int tool_body = mj_name2id(m, mjOBJ_BODY, "tool0");
  const int hand_body = mj_name2id(m, mjOBJ_BODY, "hand_link");
  ASSERT_GE(tool_body, 0);
  ASSERT_GE(hand_body, 0);

  std::mt19937 rng(1207);
  double worst_M = 0.0, worst_M_norm = 0.0, worst_Q = 0.0, worst_position = 0.0, worst_rotation = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE("state " + std::to_string(trial));
    const VecX q = testing::randomConfiguration(model, rng);
    VecX u = testing::randomSpeeds(model, rng, 0.2, 1.0);
    u.head<6>().setZero();  // base at rest: the joint part of Q_N is the fixed-base bias
    const VecX joints = q.tail(model.nj);
    Eigen::Map<VecX>(d->qpos, m->nq) = joints;
    Eigen::Map<VecX>(d->qvel, m->nv) = u.tail(model.nj);
    mj_forward(m, d);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M_theirs(m->nv, m->nv);
    mj_fullM(m, M_theirs.data(), d->qM);
    const MatX M_ours = massMatrix(model, data, q).bottomRightCorner(model.nj, model.nj);
    for (int i = 0; i < model.nj; ++i)
      for (int j = 0; j < model.nj; ++j)
        worst_M = std::max(worst_M, std::abs(M_ours(i, j) - M_theirs(i, j)) / std::sqrt(M_theirs(i, i) * M_theirs(j, j)));
    worst_M_norm = std::max(worst_M_norm, (M_ours - M_theirs).norm() / M_theirs.norm());
    const VecX bias_theirs = Eigen::Map<const VecX>(d->qfrc_bias, m->nv);
    const VecX bias_ours = nonlinearEffects(model, data, q, u).tail(model.nj);
    ASSERT_GT(bias_theirs.norm(), 0.0);
    worst_Q = std::max(worst_Q, (bias_ours - bias_theirs).norm() / bias_theirs.norm());

    // Poses in the mount frame: tool point = tool0's origin; tool axes = the
    // last moving link's (hand_link) axes.
    forwardKinematics(model, data, q);
    const Eigen::Isometry3d X_IT = toolPose(model, data, 0);
    const Mat3 R_IB = data.R_IL[0];
    const Mat3 R_IMount = R_IB * R_BMount;
    const Vec3 p_IMount = data.p_IL[0] + R_IB * p_BMount;
    const Vec3 p_MountTool = R_IMount.transpose() * (X_IT.translation() - p_IMount);
    const Mat3 R_MountHand = R_IMount.transpose() * X_IT.linear();
    worst_position = std::max(worst_position, (p_MountTool - Vec3(d->xpos + 3 * tool_body)).norm());
    worst_rotation = std::max(worst_rotation, (R_MountHand - rowMajor(d->xmat + 9 * hand_body)).norm());
  }
  // Entry by entry the worst is the wrist's diagonal M_44 (5e-4 kg m^2, the
  // hand alone): MuJoCo forms it in local frames, our massMatrix about the
  // base centre of mass ~1.5 m away, where m |c|^2 / M_44 ~ 3e3 costs three
  // digits to cancellation (measured 9.6e-13 here). The block as a whole
  // agrees to round-off.
  EXPECT_LT(worst_M_norm, 1e-12);
  EXPECT_LT(worst_M, 2e-12);
  EXPECT_LT(worst_Q, 1e-12);
  EXPECT_LT(worst_position, 1e-12);
  EXPECT_LT(worst_rotation, 1e-12);
  std::printf("third-party arm vs MuJoCo, 20 states: M %.1e (Frobenius), %.1e (worst scaled entry), Q_N %.1e (relative), tool %.1e m, axes %.1e\n",
              worst_M_norm, worst_M, worst_Q, worst_position, worst_rotation);
}

// The MJCF export's joint ranges, motor control and force ranges and
// contact excludes, as MuJoCo compiles them.
TEST(MujocoMjcfExport, RangesForceRangesAndExcludesLoad) {
  for (const char* path : {SRW_TEST_DATA_DIR "/robots/two_arm.yaml", SRW_TEST_DATA_DIR "/robots/one_arm.yaml",
                           SRW_TEST_DATA_DIR "/robots/third_party_mounted.yaml", SRW_DATA_DIR "/robots/he2013.yaml"}) {
    const Model model = loadRobotFile(path);
    SCOPED_TRACE(model.name);
    const MujocoRobot mujoco(exportMjcf(model));
    const mjModel* m = mujoco.m();
    ASSERT_EQ(m->nu, model.nj);
    for (std::size_t k = 1; k < model.bodies.size(); ++k) {
      const Body& body = model.bodies[k];
      SCOPED_TRACE(body.name);
      const int joint = m->body_jntadr[k + 1];
      const bool bounded = body.limits.position_min.has_value();
      EXPECT_EQ(m->jnt_limited[joint], bounded ? 1 : 0);
      if (bounded) {
        EXPECT_EQ(m->jnt_range[2 * joint], *body.limits.position_min);
        EXPECT_EQ(m->jnt_range[2 * joint + 1], *body.limits.position_max);
      }
      int actuator = -1;
      for (int a = 0; a < m->nu; ++a)
        if (m->actuator_trnid[2 * a] == joint) actuator = a;
      ASSERT_GE(actuator, 0);
      const bool torque = body.limits.torque.has_value();
      EXPECT_EQ(m->actuator_forcelimited[actuator], torque ? 1 : 0);
      EXPECT_EQ(m->actuator_ctrllimited[actuator], torque ? 1 : 0);
      if (torque) {
        EXPECT_EQ(m->actuator_forcerange[2 * actuator], -*body.limits.torque);
        EXPECT_EQ(m->actuator_forcerange[2 * actuator + 1], *body.limits.torque);
        EXPECT_EQ(m->actuator_ctrlrange[2 * actuator], -*body.limits.torque);
        EXPECT_EQ(m->actuator_ctrlrange[2 * actuator + 1], *body.limits.torque);
      }
    }
    // Excludes: every pair sharing a joint and every allowed pair, nothing else.
    std::set<std::pair<int, int>> expected, compiled;
    for (std::size_t k = 1; k < model.bodies.size(); ++k)
      expected.emplace(std::min<int>(model.bodies[k].parent, k) + 1, std::max<int>(model.bodies[k].parent, k) + 1);
    for (const Arm& arm : model.arms)
      for (const auto& [a, b] : arm.allowed_collisions) {
        const int i = model.bodyIndex(arm.name + "/" + a) + 1, j = model.bodyIndex(arm.name + "/" + b) + 1;
        expected.emplace(std::min(i, j), std::max(i, j));
      }
    for (int e = 0; e < m->nexclude; ++e) {
      const int signature = m->exclude_signature[e];
      const int i = (signature >> 16) - 1, j = (signature & 0xFFFF) - 1;
      compiled.emplace(std::min(i, j), std::max(i, j));
    }
    EXPECT_EQ(compiled, expected);
  }
}

}  // namespace
}  // namespace srw
