// The URDF importer against MuJoCo reading the same URDF: the hand-written
// third-party arm (tests/data/robots/third_party_arm.urdf) and a seeded
// battery of random arms; and the MJCF export's limits as MuJoCo compiles
// them.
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
#include <sstream>
#include <array>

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

// Worst disagreements between our mounted arm and MuJoCo's fixed-base load
// of the same URDF over `states` random states.
struct Agreement {
  double M_norm = 0.0;         ///< |dM|_F / |M|_F, joint block
  double M_entry = 0.0;        ///< max |dM_ij| / sqrt(M_ii M_jj)
  double Q_N = 0.0;            ///< |dQ_N| / |Q_N|, joint part, base at rest
  double tool_position = 0.0;  ///< [m], tip link origin in the mount frame
  double tool_axes = 0.0;      ///< |dR|_F of the last moving link's axes
  double compiled_inertia = 0.0;  ///< MuJoCo's own inertia diagonalisation, relative
};

// Replaces MuJoCo's compiled principal inertias by exact ones (see the file
// comment), after checking they agree to 1e-5.
void useExactInertias(mjModel* m, const std::string& urdf_text, Agreement& agreement) {
  const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(urdf_text);
  ASSERT_TRUE(urdf_model);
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
    agreement.compiled_inertia = std::max(agreement.compiled_inertia, (I_theirs - I_L).norm() / I_L.norm());
    EXPECT_EQ(m->body_mass[b], inertial.mass);
    const Eigen::SelfAdjointEigenSolver<Mat3> eigen(I_L);
    Mat3 R_Lp = eigen.eigenvectors();
    if (R_Lp.determinant() < 0) R_Lp.col(2) *= -1.0;
    const Eigen::Vector4d q = quaternionFromRotation(R_Lp);
    for (int i = 0; i < 4; ++i) m->body_iquat[4 * b + i] = q[i];
    for (int i = 0; i < 3; ++i) m->body_inertia[3 * b + i] = eigen.eigenvalues()[i];
  }
}

// Sets MuJoCo's fixed-base state (joint angles, rates), runs mj_forward and
// returns its mass matrix (d->qfrc_bias then holds the bias).
MatX fixedBaseMassMatrix(const mjModel* m, mjData* d, const VecX& joints, const VecX& rates) {
  Eigen::Map<VecX>(d->qpos, m->nq) = joints;
  Eigen::Map<VecX>(d->qvel, m->nv) = rates;
  mj_forward(m, d);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M(m->nv, m->nv);
  mj_fullM(m, M.data(), d->qM);
  return M;
}

// `model` has one arm, taken from `urdf_file` with its base_link at the
// mount (R_BMount, p_BMount); `tip_link` is its tip, `last_link` its last
// moving link.
Agreement compareWithMujoco(const std::string& urdf_file, const Model& model, const Mat3& R_BMount,
                            const Vec3& p_BMount, const std::string& tip_link, const std::string& last_link,
                            int states, std::mt19937& rng) {
  Agreement agreement;
  std::unique_ptr<MujocoRobot> mujoco = MujocoRobot::fromFile(urdf_file);
  mjModel* m = mujoco->mutableModel();
  mjData* d = mujoco->d();
  for (int i = 0; i < 3; ++i) m->opt.gravity[i] = 0.0;
  EXPECT_EQ(m->nv, model.nj);
  if (m->nv != model.nj) return agreement;
  useExactInertias(m, testing::readFile(urdf_file), agreement);
  Data data(model);
  const int tool_body = mj_name2id(m, mjOBJ_BODY, tip_link.c_str());
  const int last_body = mj_name2id(m, mjOBJ_BODY, last_link.c_str());
  EXPECT_GE(tool_body, 0);
  EXPECT_GE(last_body, 0);
  if (tool_body < 0 || last_body < 0) return agreement;
  for (int trial = 0; trial < states; ++trial) {
    const VecX q = testing::randomConfiguration(model, rng);
    VecX u = testing::randomSpeeds(model, rng, 0.2, 1.0);
    u.head<6>().setZero();  // base at rest: the joint part of Q_N is the fixed-base bias
    const MatX M_theirs = fixedBaseMassMatrix(m, d, q.tail(model.nj), u.tail(model.nj));
    const MatX M_ours = massMatrix(model, data, q).bottomRightCorner(model.nj, model.nj);
    for (int i = 0; i < model.nj; ++i)
      for (int j = 0; j < model.nj; ++j)
        agreement.M_entry = std::max(agreement.M_entry, std::abs(M_ours(i, j) - M_theirs(i, j)) /
                                                            std::sqrt(M_theirs(i, i) * M_theirs(j, j)));
    agreement.M_norm = std::max(agreement.M_norm, (M_ours - M_theirs).norm() / M_theirs.norm());
    const VecX bias_theirs = Eigen::Map<const VecX>(d->qfrc_bias, m->nv);
    const VecX bias_ours = nonlinearEffects(model, data, q, u).tail(model.nj);
    agreement.Q_N = std::max(agreement.Q_N, (bias_ours - bias_theirs).norm() / bias_theirs.norm());

    // Poses in the mount frame: tool point = the tip link's origin; tool
    // axes = the last moving link's axes.
    forwardKinematics(model, data, q);
    const Eigen::Isometry3d X_IT = toolPose(model, data, 0);
    const Mat3 R_IMount = data.R_IL[0] * R_BMount;
    const Vec3 p_IMount = data.p_IL[0] + data.R_IL[0] * p_BMount;
    const Vec3 p_MountTool = R_IMount.transpose() * (X_IT.translation() - p_IMount);
    const Mat3 R_MountLast = R_IMount.transpose() * X_IT.linear();
    agreement.tool_position = std::max(agreement.tool_position, (p_MountTool - Vec3(d->xpos + 3 * tool_body)).norm());
    agreement.tool_axes = std::max(agreement.tool_axes, (R_MountLast - rowMajor(d->xmat + 9 * last_body)).norm());
  }
  return agreement;
}

TEST(MujocoUrdfImport, ThirdPartyArmMatchesMujocoLoadingTheSameUrdf) {
  TemporaryDirectory directory;
  const std::string urdf_file =
      directory.write("third_party_arm.urdf", testing::readFile(SRW_TEST_DATA_DIR "/robots/third_party_arm.urdf"));
  writeBoxStl(directory.file("forearm.stl"));
  const Model model = loadRobotFile(SRW_TEST_DATA_DIR "/robots/third_party_mounted.yaml");
  ASSERT_EQ(model.nj, 5);
  // The mount, as third_party_mounted.yaml gives it.
  const Mat3 R_BMount = rotationFromRollPitchYaw(Vec3(20, -35, 40) * (3.14159265358979323846 / 180.0));
  std::mt19937 rng(1207);
  const Agreement a = compareWithMujoco(urdf_file, model, R_BMount, Vec3(0.6, 0.1, 0.5), "tool0", "hand_link", 20, rng);
  // Entry by entry the worst is the wrist's diagonal M_44 (5e-4 kg m^2, the
  // hand alone): MuJoCo forms it in local frames, our massMatrix about the
  // base centre of mass ~1.5 m away, where m |c|^2 / M_44 ~ 3e3 costs three
  // digits to cancellation (measured 9.6e-13 here). The block as a whole
  // agrees to round-off.
  EXPECT_LT(a.M_norm, 1e-12);
  EXPECT_LT(a.M_entry, 2e-12);
  EXPECT_LT(a.Q_N, 1e-12);
  EXPECT_LT(a.tool_position, 1e-12);
  EXPECT_LT(a.tool_axes, 1e-12);
  std::printf("third-party arm vs MuJoCo, 20 states: M %.1e (Frobenius), %.1e (worst scaled entry), Q_N %.1e "
              "(relative), tool %.1e m, axes %.1e; MuJoCo's own inertia diagonalisation %.1e (replaced)\n",
              a.M_norm, a.M_entry, a.Q_N, a.tool_position, a.tool_axes, a.compiled_inertia);
}

// ---------------------------------------------------------------------------
// A seeded battery of random URDF arms nobody tuned the importer to: 2-7
// revolute/continuous joints with random origins (rpy anywhere, some with
// pitch exactly +-pi/2), random axes, 0-2 fixed links (massive or massless)
// between joints, fixed side links, random inertias in random inertial
// frames, and a fixed tool chain at the end.

std::string number(double value) {
  std::ostringstream s;
  s.precision(17);
  s << value;
  return s.str();
}

struct RandomArm {
  std::string urdf;
  std::string last_link, tip_link;
};

RandomArm randomUrdfArm(std::mt19937& rng, int index) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0), positive(0.2, 1.0);
  std::uniform_int_distribution<int> joints_count(2, 7), fixed_count(0, 2), coin(0, 1), die(0, 5);
  const double half_pi = 1.5707963267948966;
  auto rpy = [&] {
    Vec3 v(3.1 * unit(rng), 1.5 * unit(rng), 3.1 * unit(rng));
    if (die(rng) == 0) v[1] = coin(rng) ? half_pi : -half_pi;
    return number(v[0]) + " " + number(v[1]) + " " + number(v[2]);
  };
  auto xyz = [&](double scale) {
    return number(scale * unit(rng)) + " " + number(scale * unit(rng)) + " " + number(scale * unit(rng));
  };
  auto inertial = [&](double mass) {
    // Principal moments obeying the triangle inequality, in a random frame.
    const double a = 0.01 * positive(rng), b = 0.01 * positive(rng);
    const double c = std::abs(a - b) + (a + b - std::abs(a - b)) * (0.05 + 0.9 * positive(rng));
    Eigen::Quaterniond quat(unit(rng), unit(rng), unit(rng), unit(rng));
    quat.normalize();
    const Mat3 I = quat.toRotationMatrix() * Vec3(a, b, c).asDiagonal() * quat.toRotationMatrix().transpose();
    return "    <inertial>\n      <origin xyz=\"" + xyz(0.1) + "\" rpy=\"" + rpy() + "\"/>\n      <mass value=\"" +
           number(mass) + "\"/>\n      <inertia ixx=\"" + number(I(0, 0)) + "\" ixy=\"" + number(I(0, 1)) +
           "\" ixz=\"" + number(I(0, 2)) + "\" iyy=\"" + number(I(1, 1)) + "\" iyz=\"" + number(I(1, 2)) +
           "\" izz=\"" + number(I(2, 2)) + "\"/>\n    </inertial>\n";
  };
  std::string text = "<?xml version=\"1.0\"?>\n<robot name=\"random_" + std::to_string(index) +
                     "\">\n  <mujoco><compiler fusestatic=\"false\"/></mujoco>\n  <link name=\"base_link\">\n" +
                     inertial(2.0) + "  </link>\n";
  std::string parent = "base_link";
  int links = 0;
  auto fixedLink = [&](bool massive) {
    const std::string name = "fixed" + std::to_string(++links);
    text += "  <joint name=\"" + name + "_joint\" type=\"fixed\">\n    <parent link=\"" + parent +
            "\"/>\n    <child link=\"" + name + "\"/>\n    <origin xyz=\"" + xyz(0.2) + "\" rpy=\"" + rpy() +
            "\"/>\n  </joint>\n  <link name=\"" + name + "\">\n" + (massive ? inertial(0.3 + positive(rng)) : "") +
            "  </link>\n";
    return name;
  };
  const int n = joints_count(rng);
  RandomArm arm;
  for (int j = 0; j < n; ++j) {
    for (int f = fixed_count(rng); f > 0; --f) parent = fixedLink(coin(rng));
    const std::string name = "link" + std::to_string(j + 1);
    const bool revolute = coin(rng);
    Vec3 axis(unit(rng), unit(rng), unit(rng));
    if (coin(rng)) axis = Vec3::Unit(die(rng) % 3) * (coin(rng) ? 1.0 : -1.0);
    text += "  <joint name=\"joint" + std::to_string(j + 1) + "\" type=\"" + (revolute ? "revolute" : "continuous") +
            "\">\n    <parent link=\"" + parent + "\"/>\n    <child link=\"" + name + "\"/>\n    <origin xyz=\"" +
            xyz(0.4) + "\" rpy=\"" + rpy() + "\"/>\n    <axis xyz=\"" + number(axis[0]) + " " + number(axis[1]) +
            " " + number(axis[2]) + "\"/>\n" +
            (revolute ? "    <limit lower=\"-2\" upper=\"2.5\" effort=\"30\" velocity=\"2\"/>\n" : "") +
            "  </joint>\n  <link name=\"" + name + "\">\n" + inertial(0.5 + 3.0 * positive(rng)) + "  </link>\n";
    parent = name;
    if (die(rng) == 0) {  // a fixed side link (e.g. a sensor), then back on the chain
      const std::string chain = parent;
      fixedLink(true);
      parent = chain;
    }
  }
  arm.last_link = parent;
  for (int f = 1 + fixed_count(rng); f > 0; --f) parent = fixedLink(coin(rng));
  arm.tip_link = parent;
  text += "</robot>\n";
  arm.urdf = text;
  return arm;
}

TEST(MujocoUrdfImport, RandomUrdfArmsMatchMujoco) {
  std::mt19937 rng(1213);
  TemporaryDirectory directory;
  const int arms = 40;
  int agreeing = 0;
  Agreement worst;
  for (int k = 0; k < arms; ++k) {
    SCOPED_TRACE("random arm " + std::to_string(k));
    const RandomArm arm = randomUrdfArm(rng, k);
    const std::string urdf_file = directory.write("random_" + std::to_string(k) + ".urdf", arm.urdf);
    const std::string robot = R"(format: srw-robot/1
name: random
base: {mass: 300.0, com: [0, 0, 0], inertia: {about: com, diagonal: [50, 60, 70]}}
arms:
  - name: arm
    mount: {position: [0.3, -0.2, 0.4], rpy_deg: [15, 25, -50]}
    urdf: {file: )" + urdf_file + ", base_link: base_link, tip_link: " + arm.tip_link + "}\n";
    const Model model = loadRobotFile(directory.write("random_" + std::to_string(k) + ".yaml", robot));
    const Mat3 R_BMount = rotationFromRollPitchYaw(Vec3(15, 25, -50) * (3.14159265358979323846 / 180.0));
    const Agreement a =
        compareWithMujoco(urdf_file, model, R_BMount, Vec3(0.3, -0.2, 0.4), arm.tip_link, arm.last_link, 5, rng);
    const bool ok = a.M_norm < 1e-12 && a.M_entry < 1e-11 && a.Q_N < 1e-12 && a.tool_position < 1e-12 &&
                    a.tool_axes < 1e-12;
    EXPECT_TRUE(ok) << "M " << a.M_norm << " / " << a.M_entry << ", Q_N " << a.Q_N << ", tool " << a.tool_position
                    << " m, axes " << a.tool_axes << "\n" << arm.urdf;
    agreeing += ok;
    worst.M_norm = std::max(worst.M_norm, a.M_norm);
    worst.M_entry = std::max(worst.M_entry, a.M_entry);
    worst.Q_N = std::max(worst.Q_N, a.Q_N);
    worst.tool_position = std::max(worst.tool_position, a.tool_position);
    worst.tool_axes = std::max(worst.tool_axes, a.tool_axes);
  }
  std::printf("random URDF arms vs MuJoCo: %d / %d agree; worst M %.1e (Frobenius), %.1e (scaled entry), Q_N %.1e, "
              "tool %.1e m, axes %.1e\n",
              agreeing, arms, worst.M_norm, worst.M_entry, worst.Q_N, worst.tool_position, worst.tool_axes);
}

// The exported URDF read by a second, independent URDF parser: MuJoCo loads
// it with the base welded to the world, so its M and bias are our joint
// block of M and joint part of Q_N at zero base velocity.
TEST(MujocoUrdfExport, MujocoReadsTheExportedUrdfToTheSameJointDynamics) {
  TemporaryDirectory directory;
  std::mt19937 rng(1237);
  for (const char* path : {SRW_DATA_DIR "/robots/he2013.yaml", SRW_TEST_DATA_DIR "/robots/two_arm.yaml",
                           SRW_TEST_DATA_DIR "/robots/third_party_mounted.yaml"}) {
    const Model model = loadRobotFile(path);
    SCOPED_TRACE(model.name);
    std::unique_ptr<MujocoRobot> mujoco =
        MujocoRobot::fromFile(directory.write(model.name + ".urdf", exportUrdf(model)));
    mjModel* m = mujoco->mutableModel();
    mjData* d = mujoco->d();
    for (int i = 0; i < 3; ++i) m->opt.gravity[i] = 0.0;
    ASSERT_EQ(m->nv, model.nj);
    Agreement unused;
    useExactInertias(m, testing::readFile(directory.file(model.name + ".urdf")), unused);
    Data data(model);
    for (int trial = 0; trial < 5; ++trial) {
      const VecX q = testing::randomConfiguration(model, rng);
      VecX u = testing::randomSpeeds(model, rng);
      u.head<6>().setZero();
      const MatX M_theirs = fixedBaseMassMatrix(m, d, q.tail(model.nj), u.tail(model.nj));
      const MatX M_ours = massMatrix(model, data, q).bottomRightCorner(model.nj, model.nj);
      EXPECT_LT((M_ours - M_theirs).norm(), 1e-12 * M_theirs.norm());
      const VecX bias_theirs = Eigen::Map<const VecX>(d->qfrc_bias, m->nv);
      EXPECT_LT((nonlinearEffects(model, data, q, u).tail(model.nj) - bias_theirs).norm(), 1e-12 * bias_theirs.norm());
    }
  }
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
