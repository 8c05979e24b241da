// Cross-check of the whole core against MuJoCo, an independent rigid-body
// code: the robot is exported as MJCF (core/model_export.hpp), compiled by
// MuJoCo, and both are evaluated at the same random states. MuJoCo builds its
// own tree from the XML (its own joint transforms, composite-rigid-body mass
// matrix, recursive Newton-Euler bias forces and sparse LDL^T solve), so an
// agreement to round-off here checks our kinematics, M, Q_N, forward and
// inverse dynamics, Jacobians and momenta, and the exporter at once.
//
// Orderings: the exporter gives MuJoCo's qpos/qvel exactly our q/u (model.hpp):
// the base body's origin is its centre of mass, and MuJoCo's free joint takes
// its linear velocity in the world frame and its angular velocity in the body
// frame, as our u does. The test checks those orderings first (body and dof
// addresses) instead of assuming them.
//
// Tolerances. A Frobenius-relative error of M would be dominated by the base
// (3600 kg) and would not see a wrong wrist entry (1e-3 kg m^2), so every
// comparison is also made entry by entry against the entry's natural scale:
//   |dM_ij|   <= tol sqrt(M_ii M_jj)                   (bounds |M_ij|, M SPD),
//   |dQ_i|    <= tol sqrt(M_ii) sqrt(Q^T M^-1 Q)       (bounds |Q_i|),
//   |du_dot_i| <= tol sqrt((M^-1)_ii) sqrt(a^T M a)     (bounds |a_i|),
// each a Cauchy-Schwarz bound on the entry itself in the metric of M.
//
// Inertias. MuJoCo 2.2.2 diagonalises a `fullinertia` itself only to about
// 1e-6 relative (its Jacobi solver stops once a rotation's cosine is within
// 1e-12 of 1), which no 1e-9 comparison would survive; the exporter therefore
// writes each body's principal frame and moments (`quat`, `diaginertia`) from
// an exact eigen-decomposition, and the test checks that the compiled inertia
// reproduces ours to round-off.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <ostream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/dynamics.hpp"
#include "core/free_floating.hpp"
#include "core/integrators.hpp"
#include "core/kinematics.hpp"
#include "core/model_export.hpp"
#include "core/robot_file.hpp"
#include "tests/support/mujoco_robot.hpp"
#include "tests/support/random_state.hpp"

namespace srw {
namespace {

using testing::MujocoRobot;
using testing::position;
using testing::relative;
using testing::rotation;
using testing::worstScaledAccelerationError;
using testing::worstScaledForceError;
using testing::worstScaledMatrixError;

constexpr double kTolerance = 1e-9;
constexpr int kStates = 20;

// The exporter's XML names: '/' is not allowed in them, it becomes '_'.
std::string mjcfName(const std::string& name) {
  std::string out = name;
  for (char& c : out)
    if (c == '/') c = '_';
  return out;
}

// Generalised forces of the size the robot sees: base force and torque up
// to 100 N / 100 N m per axis, joint torques up to 50 N m (the paper's limits).
VecX randomForces(const Model& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  VecX Q(model.nv);
  for (int i = 0; i < 6; ++i) Q[i] = 100.0 * unit(rng);
  for (int i = 6; i < model.nv; ++i) Q[i] = 50.0 * unit(rng);
  return Q;
}

// Accelerations of the size the robot sees.
VecX randomAccelerations(const Model& model, std::mt19937& rng) {
  return testing::randomSpeeds(model, rng, 0.05, 1.0);
}

struct RobotCase {
  const char* label;
  std::string path;
};

void PrintTo(const RobotCase& robot, std::ostream* out) { *out << robot.label; }

class MujocoCrossCheck : public ::testing::TestWithParam<RobotCase> {
 protected:
  void SetUp() override {
    const std::string& path = GetParam().path;
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " does not exist (yet)";
    model_ = std::make_unique<Model>(loadRobotFile(path));
    data_ = std::make_unique<Data>(*model_);
    mujoco_ = std::make_unique<MujocoRobot>(exportMjcf(*model_));
    // The export's joint ranges would add limit forces at random states
    // outside them; this check is of the unconstrained dynamics.
    mujoco_->disableJointLimits();
    for (std::size_t k = 0; k < model_->bodies.size(); ++k)
      compiled_inertia_.push_back(mujoco_->compiledInertia(static_cast<int>(k)));
  }

  const Model& model() const { return *model_; }
  Data& data() const { return *data_; }
  const MujocoRobot& mujoco() const { return *mujoco_; }
  /// Body inertias as MuJoCo compiled them from the XML.
  const std::vector<Mat3>& compiledInertia() const { return compiled_inertia_; }

 private:
  std::vector<Mat3> compiled_inertia_;
  std::unique_ptr<Model> model_;
  std::unique_ptr<Data> data_;
  std::unique_ptr<MujocoRobot> mujoco_;
};

TEST_P(MujocoCrossCheck, SizesOrderingsAndMassesMatch) {
  const mjModel* m = mujoco().m();
  ASSERT_EQ(m->nq, model().nq);
  ASSERT_EQ(m->nv, model().nv);
  ASSERT_EQ(m->nbody, static_cast<int>(model().bodies.size()) + 1);  // + MuJoCo's world body
  EXPECT_EQ(m->nu, model().nj);
  for (std::size_t k = 0; k < model().bodies.size(); ++k) {
    const Body& body = model().bodies[k];
    SCOPED_TRACE(body.name);
    const int id = mujoco().id(mjOBJ_BODY, mjcfName(body.name));
    const int joint = m->body_jntadr[id];
    ASSERT_EQ(m->body_jntnum[id], 1);
    if (k == 0) {
      EXPECT_EQ(m->jnt_type[joint], mjJNT_FREE);
      EXPECT_EQ(m->jnt_qposadr[joint], 0);
      EXPECT_EQ(m->jnt_dofadr[joint], 0);
    } else {
      EXPECT_EQ(m->jnt_type[joint], mjJNT_HINGE);
      EXPECT_EQ(m->jnt_qposadr[joint], model().jointConfigIndex(body.joint));
      EXPECT_EQ(m->jnt_dofadr[joint], model().jointVelocityIndex(body.joint));
      EXPECT_EQ(m->body_parentid[id], mujoco().id(mjOBJ_BODY, mjcfName(model().bodies[body.parent].name)));
    }
    EXPECT_NEAR(m->body_mass[id], body.mass, 1e-12 * body.mass);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(m->body_ipos[3 * id + i], body.p_LCm[i], 1e-15);
    EXPECT_LE((compiledInertia()[k] - body.I_Cm_L).norm(), 1e-13 * body.I_Cm_L.norm());
  }
  EXPECT_NEAR(mj_getTotalmass(m), model().total_mass, 1e-12 * model().total_mass);
}

TEST_P(MujocoCrossCheck, BodyToolAndCentreOfMassPosesMatch) {
  std::mt19937 rng(101);
  const mjModel* m = mujoco().m();
  mjData* d = mujoco().d();
  for (int trial = 0; trial < kStates; ++trial) {
    SCOPED_TRACE("state " + std::to_string(trial));
    const VecX q = testing::randomConfiguration(model(), rng);
    const VecX u = testing::randomSpeeds(model(), rng);
    mujoco().setState(q, u, VecX::Zero(model().nv));
    mj_forward(m, d);
    forwardKinematics(model(), data(), q);
    for (std::size_t k = 0; k < model().bodies.size(); ++k) {
      const int id = mujoco().id(mjOBJ_BODY, mjcfName(model().bodies[k].name));
      EXPECT_LT((data().p_IL[k] - position(d->xpos + 3 * id)).norm(), kTolerance) << model().bodies[k].name;
      EXPECT_LT((data().R_IL[k] - rotation(d->xmat + 9 * id)).norm(), kTolerance) << model().bodies[k].name;
      EXPECT_LT((data().p_ICm[k] - position(d->xipos + 3 * id)).norm(), kTolerance) << model().bodies[k].name;
    }
    for (std::size_t a = 0; a < model().arms.size(); ++a) {
      const int site = mujoco().id(mjOBJ_SITE, mjcfName(model().arms[a].name) + "_tool");
      const Eigen::Isometry3d X_IT = toolPose(model(), data(), static_cast<int>(a));
      EXPECT_LT((X_IT.translation() - position(d->site_xpos + 3 * site)).norm(), kTolerance);
      EXPECT_LT((X_IT.linear() - rotation(d->site_xmat + 9 * site)).norm(), kTolerance);
    }
    // Body 1 is the base, the root of the whole robot's subtree.
    EXPECT_LT((centerOfMass(model(), data()) - position(d->subtree_com + 3 * 1)).norm(), kTolerance);
  }
}

TEST_P(MujocoCrossCheck, ToolJacobiansMatch) {
  std::mt19937 rng(102);
  const mjModel* m = mujoco().m();
  mjData* d = mujoco().d();
  const int nv = model().nv;
  for (int trial = 0; trial < kStates; ++trial) {
    SCOPED_TRACE("state " + std::to_string(trial));
    const VecX q = testing::randomConfiguration(model(), rng);
    mujoco().setState(q, VecX::Zero(nv), VecX::Zero(nv));
    mj_forward(m, d);
    forwardKinematics(model(), data(), q);
    for (std::size_t a = 0; a < model().arms.size(); ++a) {
      const int site = mujoco().id(mjOBJ_SITE, mjcfName(model().arms[a].name) + "_tool");
      Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> linear(3, nv), angular(3, nv);
      mj_jacSite(m, d, linear.data(), angular.data(), site);
      MatX theirs(6, nv);
      theirs << linear, angular;
      const MatX ours = toolJacobian(model(), data(), static_cast<int>(a));
      EXPECT_LT(relative(ours, theirs), kTolerance) << model().arms[a].name;
      // Column by column too: a wrist column is small next to the base's.
      for (int c = 0; c < nv; ++c)
        EXPECT_LE((ours.col(c) - theirs.col(c)).norm(), kTolerance * std::max(1.0, theirs.col(c).norm()))
            << model().arms[a].name << " column " << c;
    }
  }
}

TEST_P(MujocoCrossCheck, MassMatrixMatches) {
  std::mt19937 rng(103);
  const mjModel* m = mujoco().m();
  mjData* d = mujoco().d();
  for (int trial = 0; trial < kStates; ++trial) {
    SCOPED_TRACE("state " + std::to_string(trial));
    const VecX q = testing::randomConfiguration(model(), rng);
    mujoco().setState(q, VecX::Zero(model().nv), VecX::Zero(model().nv));
    mj_forward(m, d);
    const MatX theirs = mujoco().massMatrix();
    const MatX ours = massMatrix(model(), data(), q);
    EXPECT_LT(relative(ours, theirs), kTolerance);
    EXPECT_LT(worstScaledMatrixError(ours, theirs), kTolerance);
  }
}

TEST_P(MujocoCrossCheck, BiasForcesMatchNonlinearEffects) {
  std::mt19937 rng(104);
  const mjModel* m = mujoco().m();
  mjData* d = mujoco().d();
  for (int trial = 0; trial < kStates; ++trial) {
    SCOPED_TRACE("state " + std::to_string(trial));
    const VecX q = testing::randomConfiguration(model(), rng);
    const VecX u = testing::randomSpeeds(model(), rng);
    mujoco().setState(q, u, VecX::Zero(model().nv));
    mj_forward(m, d);
    // No gravity, springs or dampers in the export: the bias is Q_N alone.
    const VecX theirs = mujoco().vector(d->qfrc_bias);
    const VecX ours = nonlinearEffects(model(), data(), q, u);
    ASSERT_GT(theirs.norm(), 0.0);
    EXPECT_LT((ours - theirs).norm() / theirs.norm(), kTolerance);
    EXPECT_LT(worstScaledForceError(ours, theirs, mujoco().massMatrix()), kTolerance);
  }
}

TEST_P(MujocoCrossCheck, ForwardDynamicsMatches) {
  std::mt19937 rng(105);
  const mjModel* m = mujoco().m();
  mjData* d = mujoco().d();
  for (int trial = 0; trial < kStates; ++trial) {
    SCOPED_TRACE("state " + std::to_string(trial));
    const VecX q = testing::randomConfiguration(model(), rng);
    const VecX u = testing::randomSpeeds(model(), rng);
    const VecX Q = randomForces(model(), rng);
    mujoco().setState(q, u, Q);
    mj_forward(m, d);
    const VecX theirs = mujoco().vector(d->qacc);
    const VecX ours = forwardDynamics(model(), data(), q, u, Q);
    EXPECT_LT((ours - theirs).norm() / theirs.norm(), kTolerance);
    EXPECT_LT(worstScaledAccelerationError(ours, theirs, mujoco().massMatrix()), kTolerance);
  }
}

TEST_P(MujocoCrossCheck, InverseDynamicsMatches) {
  std::mt19937 rng(106);
  const mjModel* m = mujoco().m();
  mjData* d = mujoco().d();
  for (int trial = 0; trial < kStates; ++trial) {
    SCOPED_TRACE("state " + std::to_string(trial));
    const VecX q = testing::randomConfiguration(model(), rng);
    const VecX u = testing::randomSpeeds(model(), rng);
    const VecX u_dot = randomAccelerations(model(), rng);
    mujoco().setState(q, u, VecX::Zero(model().nv));
    Eigen::Map<VecX>(d->qacc, model().nv) = u_dot;
    mj_inverse(m, d);
    const VecX theirs = mujoco().vector(d->qfrc_inverse);
    const VecX ours = inverseDynamics(model(), data(), q, u, u_dot);
    EXPECT_LT((ours - theirs).norm() / theirs.norm(), kTolerance);
    EXPECT_LT(worstScaledForceError(ours, theirs, mujoco().massMatrix()), kTolerance);
  }
}

TEST_P(MujocoCrossCheck, MomentaAndKineticEnergyMatch) {
  std::mt19937 rng(107);
  mjModel* m = mj_copyModel(nullptr, mujoco().m());
  m->opt.enableflags |= mjENBL_ENERGY;
  mjData* d = mj_makeData(m);
  for (int trial = 0; trial < kStates; ++trial) {
    SCOPED_TRACE("state " + std::to_string(trial));
    const VecX q = testing::randomConfiguration(model(), rng);
    const VecX u = testing::randomSpeeds(model(), rng);
    Eigen::Map<VecX>(d->qpos, m->nq) = q;
    Eigen::Map<VecX>(d->qvel, m->nv) = u;
    mj_forward(m, d);
    mj_subtreeVel(m, d);  // not part of mj_forward unless a sensor needs it
    const Momentum ours = momentum(model(), data(), q, u);
    // subtree_linvel: velocity of the subtree's centre of mass; subtree_angmom:
    // angular momentum about it, world frame. Body 1 = the whole robot.
    const Vec3 linear = mj_getTotalmass(m) * position(d->subtree_linvel + 3 * 1);
    const Vec3 angular = position(d->subtree_angmom + 3 * 1);
    EXPECT_LT((ours.linear - linear).norm(), kTolerance * linear.norm());
    EXPECT_LT((ours.angular_about_com - angular).norm(), kTolerance * angular.norm());
    EXPECT_LT((ours.com - position(d->subtree_com + 3 * 1)).norm(), kTolerance);
    const double energy = kineticEnergy(model(), data(), q, u);
    EXPECT_NEAR(energy, d->energy[1], kTolerance * d->energy[1]);
    EXPECT_EQ(d->energy[0], 0.0);  // no gravity, no springs
  }
  mj_deleteData(d);
  mj_deleteModel(m);
}

// The integrator, configurationRate and the projection against MuJoCo's RK4
// (mj_step with the RK4 the export selects, h = 1 ms) over 0.5 s of
// torque-driven motion. Joint angles, base position and all speeds agree to
// round-off level (measured <= 1e-11 against a motion > 0.01 rad, checked).
// The base attitude agrees less well, for a known reason on MuJoCo's side:
// its RK4 advances the quaternion by the exponential map of the stage-averaged
// angular velocity, which is not fourth-order on the rotation group when the
// rotation axis moves; measured against a Dormand-Prince reference at
// rtol 1e-13 ours is off by ~5e-15 and MuJoCo's by up to ~3e-9 here. The
// attitude bound is set for that.
TEST_P(MujocoCrossCheck, RungeKutta4TrajectoryMatchesMujocoRk4) {
  std::mt19937 rng(108);
  const mjModel* m = mujoco().m();
  mjData* d = mujoco().d();
  ASSERT_EQ(m->opt.integrator, mjINT_RK4);
  const double h = m->opt.timestep;
  ASSERT_DOUBLE_EQ(h, 1e-3);
  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE("trajectory " + std::to_string(trial));
    const VecX q0 = testing::randomConfiguration(model(), rng);
    const VecX u0 = testing::randomSpeeds(model(), rng);
    // Gentle torques (0.05 N m at most): a 50 N m torque on a 0.003 kg m^2
    // wrist would spin it to thousands of rad/s in 0.5 s, beyond h = 1 ms.
    const VecX Q = 1e-3 * randomForces(model(), rng);
    mj_resetData(m, d);
    mujoco().setState(q0, u0, Q);
    VecX y = stackState(q0, u0);
    RungeKutta4 rk4;
    const OdeRightHandSide f = freeFloatingRightHandSide(model(), data(), Q);
    const StateProjection project = freeFloatingProjection(model());
    const int steps = 500;
    for (int s = 0; s < steps; ++s) {
      rk4.step(f, s * h, y, h, project);
      mj_step(m, d);
    }
    const VecX q_theirs = Eigen::Map<const VecX>(d->qpos, m->nq);
    const VecX u_theirs = Eigen::Map<const VecX>(d->qvel, m->nv);
    VecX q_ours = y.head(model().nq);
    // Rotations, not quaternions: a quaternion's sign is free.
    const Mat3 R_ours = baseRotation(q_ours), R_theirs = baseRotation(q_theirs);
    EXPECT_LT((R_ours - R_theirs).norm(), 1e-7);
    EXPECT_LT((q_ours.head<3>() - q_theirs.head<3>()).norm(), kTolerance);
    EXPECT_LT((q_ours.tail(model().nj) - q_theirs.tail(model().nj)).lpNorm<Eigen::Infinity>(), kTolerance);
    EXPECT_LT((y.tail(model().nv) - u_theirs).lpNorm<Eigen::Infinity>(), kTolerance);
    // The motion is not trivial: the comparison above is meaningful.
    EXPECT_GT((q_ours.tail(model().nj) - q0.tail(model().nj)).lpNorm<Eigen::Infinity>(), 1e-2);
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, MujocoCrossCheck,
                         ::testing::Values(RobotCase{"he2013", SRW_DATA_DIR "/robots/he2013.yaml"},
                                           RobotCase{"one_arm", SRW_TEST_DATA_DIR "/robots/one_arm.yaml"},
                                           RobotCase{"two_arm", SRW_TEST_DATA_DIR "/robots/two_arm.yaml"}),
                         [](const ::testing::TestParamInfo<RobotCase>& info) { return std::string(info.param.label); });

// The reference robot's compiled MuJoCo model carries Table 3's total mass:
// base 3600 kg plus three arms of 70 kg (the spec), a number not taken from
// our loader.
TEST(MujocoReferenceRobot, TotalMassIs3810Kilograms) {
  const Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  const MujocoRobot mujoco(exportMjcf(model));
  EXPECT_NEAR(mj_getTotalmass(mujoco.m()), 3810.0, 1e-9);
}

}  // namespace
}  // namespace srw
