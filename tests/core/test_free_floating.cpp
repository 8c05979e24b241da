// The free-floating base physics of core/free_floating.hpp and
// core/base_motion.hpp against independent computations: momenta summed
// link by link from finite differences of the forward kinematics, the
// inverse of the full mass matrix (for the Schur complements), forward
// dynamics (for the inverse dynamics with a force-free or wrench-free base),
// the rate of angular momentum (for the held base's torque), and the per-arm
// sums of base_motion.hpp against the mass matrix's base rows.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <random>

#include "core/base_motion.hpp"
#include "core/dynamics.hpp"
#include "core/free_floating.hpp"
#include "core/kinematics.hpp"
#include "tests/support/random_state.hpp"
#include "tests/support/reference_robot.hpp"

namespace srw {
namespace {

const Model& robot() { return testing::referenceRobot(); }

Vec3 vee(const Mat3& W) { return Vec3(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) / 2.0; }

struct LinkMomenta {
  Vec3 linear = Vec3::Zero();
  Vec3 angular_about_com = Vec3::Zero();  // about the system centre of mass, in I
  double scale = 0.0;                     // sum of |m_k v_k|: what round-off is relative to
};

// Sum over the bodies of m v_Cm and (p_Cm - c) x m v_Cm + I_Cm w, the
// velocities by central differences of forward kinematics along the
// configuration rate: uses neither the mass matrix nor Newton-Euler.
LinkMomenta linkMomenta(const Model& model, Data& data, const VecX& q, const VecX& u) {
  VecX q_dot(model.nq);
  configurationRate(model, q, u, q_dot);
  const double h = 1e-6;
  VecX q_plus = q + h * q_dot, q_minus = q - h * q_dot;
  normalizeConfiguration(model, q_plus);
  normalizeConfiguration(model, q_minus);
  forwardKinematics(model, data, q_plus);
  const std::vector<Vec3> p_plus = data.p_ICm;
  const std::vector<Mat3> R_plus = data.R_IL;
  forwardKinematics(model, data, q_minus);
  const std::vector<Vec3> p_minus = data.p_ICm;
  const std::vector<Mat3> R_minus = data.R_IL;
  forwardKinematics(model, data, q);
  const Vec3 c = centerOfMass(model, data);
  LinkMomenta total;
  for (std::size_t k = 0; k < model.bodies.size(); ++k) {
    const Body& body = model.bodies[k];
    const Vec3 v = (p_plus[k] - p_minus[k]) / (2 * h);
    const Vec3 w_I = vee((R_plus[k] - R_minus[k]) / (2 * h) * data.R_IL[k].transpose());
    const Mat3 I_I = data.R_IL[k] * body.I_Cm_L * data.R_IL[k].transpose();
    total.linear += body.mass * v;
    total.angular_about_com += (data.p_ICm[k] - c).cross(body.mass * v) + I_I * w_I;
    total.scale += body.mass * v.norm();
  }
  return total;
}

TEST(FreeFloating, LinkMomentaAgreeWithCoresMomentum) {
  // The independent sum above is itself checked once against core's momentum.
  const Model& model = robot();
  Data data(model);
  std::mt19937 rng(20);
  for (int trial = 0; trial < 5; ++trial) {
    const VecX q = testing::randomConfiguration(model, rng);
    const VecX u = testing::randomSpeeds(model, rng);
    const LinkMomenta sum = linkMomenta(model, data, q, u);
    const Momentum h = momentum(model, data, q, u);
    EXPECT_LT((sum.linear - h.linear).norm(), 1e-7 * sum.scale);
    EXPECT_LT((sum.angular_about_com - h.angular_about_com).norm(), 1e-7 * sum.scale);
  }
}

TEST(FreeFloating, ZeroMomentumSpeedsCarryNoMomentum) {
  const Model& model = robot();
  Data data(model);
  std::mt19937 rng(21);
  for (int trial = 0; trial < 10; ++trial) {
    const VecX q = testing::randomConfiguration(model, rng);
    const VecX joint_rates = testing::randomSpeeds(model, rng).tail(model.nj);
    const VecX u = zeroMomentumSpeeds(model, data, q, joint_rates);
    EXPECT_EQ(u.tail(model.nj), joint_rates);
    const LinkMomenta sum = linkMomenta(model, data, q, u);
    ASSERT_GT(sum.scale, 1.0);  // the links do move
    EXPECT_LT(sum.linear.norm(), 1e-7 * sum.scale) << "trial " << trial;
    EXPECT_LT(sum.angular_about_com.norm(), 1e-7 * sum.scale) << "trial " << trial;
    // The map gives the same base speeds, and its angular rows are the
    // per-arm generalised Jacobian's -G.
    const Eigen::Matrix<double, 6, Eigen::Dynamic> J_bm = baseReactionMap(model, data, q);
    EXPECT_LT((J_bm * joint_rates - u.head<6>()).norm(), 1e-12 * (1.0 + u.head<6>().norm()));
    BaseMotionData base(model);
    computeBaseMotion(model, base, q.tail(model.nj));
    EXPECT_LT((J_bm.bottomRows<3>() + base.G).norm(), 1e-10 * (1.0 + base.G.norm()));
    EXPECT_LT((freeBaseAngularVelocity(base, joint_rates) - u.segment<3>(3)).norm(), 1e-10);
  }
}

TEST(FreeFloating, ZeroLinearMomentumSpeedsKeepTheCentreOfMassStill) {
  const Model& model = robot();
  Data data(model);
  std::mt19937 rng(22);
  for (int trial = 0; trial < 10; ++trial) {
    const VecX q = testing::randomConfiguration(model, rng);
    const VecX nu = testing::randomSpeeds(model, rng).tail(model.nv - 3);
    const VecX u = zeroLinearMomentumSpeeds(model, data, q, nu);
    EXPECT_EQ(u.tail(model.nv - 3), nu);
    const LinkMomenta sum = linkMomenta(model, data, q, u);
    EXPECT_LT(sum.linear.norm(), 1e-7 * sum.scale) << "trial " << trial;
  }
}

TEST(FreeFloating, SystemCentreOfMassMatchesThePerArmSumsAndItsJacobian) {
  const Model& model = robot();
  Data data(model);
  BaseMotionData base(model);
  std::mt19937 rng(12);
  for (int trial = 0; trial < 5; ++trial) {
    const VecX q = testing::randomConfiguration(model, rng);
    const Vec3 c_I = systemCenterOfMass(model, data, q);
    computeBaseMotion(model, base, q.tail(model.nj));
    const Mat3 R = baseRotation(q);
    EXPECT_LT((q.head<3>() + R * base.c_B - c_I).norm(), 1e-12);
    EXPECT_LT((systemCenterOfMass(model, base, q) - c_I).norm(), 1e-12);
    // Re-placing the base by the centre of mass reproduces the configuration.
    const VecX again = configurationWithCenterOfMass(model, base, R, c_I, q.tail(model.nj));
    EXPECT_LT((again.head<3>() - q.head<3>()).norm(), 1e-12);
    // dc_B/dq by central differences of core's centre of mass (base frame).
    computeBaseMotion(model, base, q.tail(model.nj));
    for (int j = 0; j < model.nj; j += 4) {
      VecX qp = q, qm = q;
      qp[7 + j] += 1e-6;
      qm[7 + j] -= 1e-6;
      const Vec3 cp = systemCenterOfMass(model, data, qp), cm = systemCenterOfMass(model, data, qm);
      EXPECT_LT((R * base.C.col(j) - (cp - cm) / 2e-6).norm(), 1e-8);
    }
  }
}

// The inverse of a diagonal block of M^-1 is the Schur complement of the rest.
MatX inverseOfTrailingBlockOfInverse(const MatX& M, int kept) {
  const MatX M_inverse = M.inverse();
  return M_inverse.bottomRightCorner(kept, kept).inverse();
}

TEST(FreeFloating, BaseEliminatedInertiaIsTheSchurComplement) {
  const Model& model = robot();
  Data data(model);
  std::mt19937 rng(23);
  MatX inertia;
  for (int trial = 0; trial < 5; ++trial) {
    const VecX q = testing::randomConfiguration(model, rng);
    const MatX M = massMatrix(model, data, q);
    for (BaseElimination which : {BaseElimination::Base, BaseElimination::Translation}) {
      const int kept = which == BaseElimination::Base ? model.nj : model.nv - 3;
      baseEliminatedInertia(model, data, q, which, inertia);
      ASSERT_EQ(inertia.rows(), kept);
      EXPECT_EQ(inertia, inertia.transpose());
      const Eigen::SelfAdjointEigenSolver<MatX> eigen(inertia);
      EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0);
      const MatX reference = inverseOfTrailingBlockOfInverse(M, kept);
      EXPECT_LT((inertia - reference).norm(), 1e-8 * reference.norm()) << "trial " << trial;
      // Eliminating a base speed never adds inertia: the block minus the
      // complement is positive semi-definite.
      const MatX removed = M.bottomRightCorner(kept, kept) - inertia;
      const Eigen::SelfAdjointEigenSolver<MatX> removed_eigen(0.5 * (removed + removed.transpose()));
      EXPECT_GT(removed_eigen.eigenvalues().minCoeff(), -1e-9 * M.norm());
    }
  }
}

TEST(FreeFloating, EliminateLeadingCoordinatesRejectsMisuse) {
  const MatX S = MatX::Identity(4, 4);
  EXPECT_THROW(eliminateLeadingCoordinates(S, 5), std::invalid_argument);
  EXPECT_THROW(eliminateLeadingCoordinates(MatX::Identity(3, 4), 1), std::invalid_argument);
  MatX indefinite = S;
  indefinite(0, 0) = -1.0;
  EXPECT_THROW(eliminateLeadingCoordinates(indefinite, 2), std::runtime_error);
  EXPECT_EQ(eliminateLeadingCoordinates(S, 0), S);
}

TEST(FreeFloating, ZeroBaseForceInverseDynamicsIsConsistentWithForwardDynamics) {
  const Model& model = robot();
  Data data(model);
  std::mt19937 rng(24);
  for (int trial = 0; trial < 10; ++trial) {
    const VecX q = testing::randomConfiguration(model, rng);
    const VecX u = testing::randomSpeeds(model, rng);  // any base velocity: forces are Galilean invariant
    const VecX nu_dot = testing::randomSpeeds(model, rng).tail(model.nv - 3);
    const VecX torques = zeroBaseForceInverseDynamics(model, data, q, u, nu_dot);
    ASSERT_EQ(torques.size(), model.nv - 3);
    VecX Q = VecX::Zero(model.nv);
    Q.tail(model.nv - 3) = torques;  // no base force
    const VecX u_dot = forwardDynamics(model, data, q, u, Q);
    EXPECT_LT((u_dot.tail(model.nv - 3) - nu_dot).norm(), 1e-8 * (1.0 + nu_dot.norm())) << "trial " << trial;
  }
}

TEST(FreeFloating, ZeroBaseWrenchInverseDynamicsIsConsistentWithForwardDynamics) {
  const Model& model = robot();
  Data data(model);
  std::mt19937 rng(25);
  MatX H;
  for (int trial = 0; trial < 10; ++trial) {
    const VecX q = testing::randomConfiguration(model, rng);
    const VecX u = zeroMomentumSpeeds(model, data, q, testing::randomSpeeds(model, rng).tail(model.nj));
    const VecX q_ddot = testing::randomSpeeds(model, rng).tail(model.nj);
    const VecX tau = zeroBaseWrenchInverseDynamics(model, data, q, u, q_ddot);
    VecX Q = VecX::Zero(model.nv);
    Q.tail(model.nj) = tau;  // nothing on the base
    const VecX u_dot = forwardDynamics(model, data, q, u, Q);
    EXPECT_LT((u_dot.tail(model.nj) - q_ddot).norm(), 1e-8 * (1.0 + q_ddot.norm())) << "trial " << trial;
    // tau is affine in q_ddot with the generalised inertia as its slope.
    const VecX bias = zeroBaseWrenchInverseDynamics(model, data, q, u, VecX::Zero(model.nj));
    baseEliminatedInertia(model, data, q, BaseElimination::Base, H);
    EXPECT_LT((tau - bias - H * q_ddot).norm(), 1e-8 * (1.0 + tau.norm())) << "trial " << trial;
  }
}

TEST(FreeFloating, HeldBaseTorqueIsTheRateOfAngularMomentum) {
  // A smooth joint motion with the base attitude held and its centre of mass
  // fixed: the torque the attitude controller applies equals dL/dt (L about
  // the fixed centre of mass, inertial) and the base force is zero.
  const Model& model = robot();
  Data data(model);
  BaseMotionData base(model);
  std::mt19937 rng(13);
  const VecX q0 = testing::randomConfiguration(model, rng);
  const VecX amplitude = 0.4 * testing::randomSpeeds(model, rng).tail(model.nj);
  const Mat3 R = baseRotation(q0);
  const Vec3 c_I = systemCenterOfMass(model, data, q0);
  auto state = [&](double t, VecX& q, VecX& u, VecX& nu_dot) {
    const VecX joints = q0.tail(model.nj) + amplitude * std::sin(0.7 * t);
    VecX nu = VecX::Zero(model.nv - 3);
    nu.tail(model.nj) = amplitude * 0.7 * std::cos(0.7 * t);
    nu_dot = VecX::Zero(model.nv - 3);
    nu_dot.tail(model.nj) = -amplitude * 0.49 * std::sin(0.7 * t);
    q = configurationWithCenterOfMass(model, base, R, c_I, joints);
    u = zeroLinearMomentumSpeeds(model, data, q, nu);
  };
  for (double t : {0.3, 1.1, 2.0}) {
    VecX q, u, nu_dot;
    state(t, q, u, nu_dot);
    const VecX torques = zeroBaseForceInverseDynamics(model, data, q, u, nu_dot);
    const double h = 1e-5;
    VecX qp, up, qm, um, unused;
    state(t + h, qp, up, unused);
    state(t - h, qm, um, unused);
    const Vec3 dL = (momentum(model, data, qp, up).angular_about_com - momentum(model, data, qm, um).angular_about_com) / (2 * h);
    EXPECT_LT((R * torques.head<3>() - dL).norm(), 1e-6 * (1.0 + dL.norm())) << "t = " << t;
    // The centre of mass stays put: the base translation is the one the
    // zero linear momentum gives.
    EXPECT_LT((systemCenterOfMass(model, data, qp) - systemCenterOfMass(model, data, qm)).norm() / (2 * h), 1e-8);
  }
}

}  // namespace
}  // namespace srw
