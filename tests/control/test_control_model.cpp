// The control model Mc: checked against the kinetic energy that core's
// independent recursion computes (T = 1/2 Theta_dot^T Mc Theta_dot).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "control/control_coordinates.hpp"
#include "control/control_model.hpp"
#include "core/dynamics.hpp"
#include "core/robot_file.hpp"
#include "tests/support/random_state.hpp"

namespace srw {
namespace {

struct ControlModelTest : ::testing::Test {
  Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  Data data{model};
  int n = 3 + model.nj;
  std::mt19937 rng{11};

  // A random configuration with pitch away from the singularity, and rates.
  void randomState(VecX& q, VecX& theta_dot) {
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    VecX theta(n);
    theta.head<3>() = Vec3(3.0 * unit(rng), 1.2 * unit(rng), 3.0 * unit(rng));
    for (int j = 0; j < model.nj; ++j) theta[3 + j] = 3.0 * unit(rng);
    theta_dot = VecX::Random(n);
    VecX u(model.nv);
    q.resize(model.nq);
    plantStateFromControlState(model, theta, theta_dot, Vec3(unit(rng), unit(rng), unit(rng)), Vec3::Zero(), q, u);
  }
  VecX speeds(const VecX& q, const VecX& theta_dot, const Vec3& v_IB) {
    VecX theta(n), q_out(model.nq), u(model.nv);
    controlCoordinates(model, q, theta);
    plantStateFromControlState(model, theta, theta_dot, q.head<3>(), v_IB, q_out, u);
    return u;
  }
};

// Base translation neglected: the kinetic energy with v_IB = 0.
TEST_F(ControlModelTest, PaperModelIsTheKineticEnergyWithTheBaseNotTranslating) {
  MatX Mc;
  for (int trial = 0; trial < 20; ++trial) {
    VecX q, theta_dot;
    randomState(q, theta_dot);
    controlMassMatrix(model, data, q, ControlModelKind::Paper, Mc);
    const double T = kineticEnergy(model, data, q, speeds(q, theta_dot, Vec3::Zero()));
    EXPECT_NEAR(0.5 * theta_dot.dot(Mc * theta_dot), T, 1e-11 * T) << "trial " << trial;
  }
}

// Base translation eliminated: the kinetic energy when the base moves so
// that the linear momentum is zero (v_IB found from core's momentum, which
// is linear in v_IB with coefficient the total mass).
TEST_F(ControlModelTest, ReducedModelIsTheKineticEnergyAtZeroLinearMomentum) {
  MatX Mc;
  for (int trial = 0; trial < 20; ++trial) {
    VecX q, theta_dot;
    randomState(q, theta_dot);
    const Vec3 P_still = momentum(model, data, q, speeds(q, theta_dot, Vec3::Zero())).linear;
    const VecX u = speeds(q, theta_dot, -P_still / model.total_mass);
    ASSERT_LT(momentum(model, data, q, u).linear.norm(), 1e-10 * (1.0 + P_still.norm()));
    controlMassMatrix(model, data, q, ControlModelKind::ZeroLinearMomentum, Mc);
    const double T = kineticEnergy(model, data, q, u);
    EXPECT_NEAR(0.5 * theta_dot.dot(Mc * theta_dot), T, 1e-11 * T) << "trial " << trial;
  }
}

// Eliminating translation removes inertia: Mc_paper - Mc_reduced is
// positive semi-definite (rank <= 3), both positive definite.
TEST_F(ControlModelTest, ReducedModelIsLighterAndBothArePositiveDefinite) {
  MatX Mc_paper, Mc_reduced;
  for (int trial = 0; trial < 10; ++trial) {
    VecX q, theta_dot;
    randomState(q, theta_dot);
    controlMassMatrix(model, data, q, ControlModelKind::Paper, Mc_paper);
    controlMassMatrix(model, data, q, ControlModelKind::ZeroLinearMomentum, Mc_reduced);
    EXPECT_EQ(Mc_paper, Mc_paper.transpose());
    const VecX reduced = Eigen::SelfAdjointEigenSolver<MatX>(Mc_reduced).eigenvalues();
    EXPECT_GT(reduced.minCoeff(), 0.0);
    const VecX difference = Eigen::SelfAdjointEigenSolver<MatX>(Mc_paper - Mc_reduced).eigenvalues();
    EXPECT_GT(difference.minCoeff(), -1e-9 * Mc_paper.norm());
    EXPECT_LE((difference.array() > 1e-9 * Mc_paper.norm()).count(), 3);
  }
}

// Mc depends on the joints, roll and pitch only (not on the base position
// or yaw): the r-block of M is in base axes and M_tt = m 1.
TEST_F(ControlModelTest, IndependentOfBasePositionAndYaw) {
  for (ControlModelKind kind : {ControlModelKind::Paper, ControlModelKind::ZeroLinearMomentum}) {
    VecX q, theta_dot;
    randomState(q, theta_dot);
    MatX Mc1, Mc2;
    controlMassMatrix(model, data, q, kind, Mc1);
    VecX theta(n), q2(model.nq), u(model.nv);
    controlCoordinates(model, q, theta);
    theta[2] += 1.234;
    plantStateFromControlState(model, theta, theta_dot, Vec3(5, -7, 9), Vec3::Zero(), q2, u);
    controlMassMatrix(model, data, q2, kind, Mc2);
    EXPECT_LT((Mc1 - Mc2).cwiseAbs().maxCoeff(), 1e-9 * Mc1.cwiseAbs().maxCoeff());
  }
}

}  // namespace
}  // namespace srw
