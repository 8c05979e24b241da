// The capture impulse (core/closed_chain.hpp: rigidImpulse, captureImpulse)
// against closed forms for free bodies, and its invariants on the robot.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/closed_chain.hpp"
#include "core/dynamics.hpp"
#include "tests/support/grasped_target.hpp"
#include "tests/support/reference_robot.hpp"

namespace srw {
namespace {

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Speeds of a free body: [v_ICm (I); w (body axes)]; mass matrix diag(m 1, I).
MatX bodyMassMatrix(double mass, const Mat3& I) {
  MatX M = MatX::Zero(6, 6);
  M.topLeftCorner<3, 3>() = mass * Mat3::Identity();
  M.bottomRightCorner<3, 3>() = I;
  return M;
}

// [v_p; w] in I of the body point at r (body axes) from the centre of mass.
Eigen::Matrix<double, 6, 6> pointTwistJacobian(const Mat3& R, const Vec3& r_body) {
  Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();
  J.topLeftCorner<3, 3>().setIdentity();
  J.topRightCorner<3, 3>() = -R * skew(r_body);
  J.bottomRightCorner<3, 3>() = R;
  return J;
}

// A body translating at v (no spin) whose point at r is suddenly pinned:
// the impulse acts at the pin, so along r the body stops like a point mass
// (loss 1/2 m v_par^2) and across r the effective mass is
// 1 / (1/m + |r|^2 / I) for an isotropic inertia I.
TEST(CaptureImpulse, PinnedFreeBodyLosesTheClosedFormEnergy) {
  std::mt19937 rng(1530);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double mass = 800.0, I = 400.0 / 3.0;
  for (int trial = 0; trial < 10; ++trial) {
    const Mat3 R = Eigen::Quaterniond(Eigen::Vector4d::Random().normalized()).toRotationMatrix();
    const Vec3 r_body = 0.7 * Vec3(unit(rng), unit(rng), unit(rng));
    const Vec3 v = 0.05 * Vec3(unit(rng), unit(rng), unit(rng));
    VecX u = VecX::Zero(6);
    u.head<3>() = v;
    const MatX J = pointTwistJacobian(R, r_body).topRows<3>();
    const ImpulseResult result = rigidImpulse(bodyMassMatrix(mass, I * Mat3::Identity()), J, u);
    const Vec3 r_I = R * r_body;
    const Vec3 along = r_I.normalized();
    const double v_par = v.dot(along);
    const double v_perp2 = (v - v_par * along).squaredNorm();
    const double expected = 0.5 * mass * v_par * v_par + 0.5 * v_perp2 / (1.0 / mass + r_I.squaredNorm() / I);
    EXPECT_LT(std::abs(result.energy_lost - expected), 1e-12 * expected) << "trial " << trial;
    const VecX after = u + result.delta_u;
    EXPECT_LT((J * after).norm(), 1e-14);
    // Energy bookkeeping by hand, and angular momentum about the pin kept.
    const double before_energy = 0.5 * mass * v.squaredNorm();
    const Vec3 w_I = R * after.tail<3>();
    const double after_energy = 0.5 * mass * after.head<3>().squaredNorm() + 0.5 * I * w_I.squaredNorm();
    EXPECT_LT(std::abs(before_energy - after_energy - expected), 1e-12 * before_energy);
    const Vec3 L_before = -r_I.cross(mass * v);
    const Vec3 L_after = -r_I.cross(mass * after.head<3>()) + I * w_I;
    EXPECT_LT((L_after - L_before).norm(), 1e-12 * L_before.norm());
  }
}

// Two free bodies welded rigidly: afterwards they move as one body, whose
// speeds follow from the conserved momenta alone, so the energy left is
// |P|^2 / 2 m + 1/2 L . I_c^-1 L (L about the joint centre of mass).
TEST(CaptureImpulse, WeldedFreeBodiesKeepTheEnergyOfTheCombinedBody) {
  std::mt19937 rng(1531);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    const double m_a = 3000.0, m_b = 800.0;
    const Mat3 I_a = Vec3(4500, 5876, 5913).asDiagonal(), I_b = Vec3(110, 140, 175).asDiagonal();
    const Mat3 R_a = Eigen::Quaterniond(Eigen::Vector4d::Random().normalized()).toRotationMatrix();
    const Mat3 R_b = Eigen::Quaterniond(Eigen::Vector4d::Random().normalized()).toRotationMatrix();
    const Vec3 p_a(0, 0, 0), p_b = Vec3(3.0, 0.4, -0.2) + 0.2 * Vec3(unit(rng), unit(rng), unit(rng));
    const Vec3 p_weld = 0.5 * (p_a + p_b) + 0.3 * Vec3(unit(rng), unit(rng), unit(rng));
    VecX u(12);
    for (int i = 0; i < 12; ++i) u[i] = (i % 6 < 3 ? 0.05 : 0.02) * unit(rng);
    MatX M = MatX::Zero(12, 12);
    M.topLeftCorner(6, 6) = bodyMassMatrix(m_a, I_a);
    M.bottomRightCorner(6, 6) = bodyMassMatrix(m_b, I_b);
    MatX J(6, 12);
    J << pointTwistJacobian(R_a, R_a.transpose() * (p_weld - p_a)), -pointTwistJacobian(R_b, R_b.transpose() * (p_weld - p_b));
    const ImpulseResult result = rigidImpulse(M, J, u);
    ASSERT_EQ(result.status, GraspStatus::Regular);

    // Closed form from the momenta.
    const double m = m_a + m_b;
    const Vec3 c = (m_a * p_a + m_b * p_b) / m;
    const Vec3 P = m_a * u.head<3>() + m_b * u.segment<3>(6);
    const Vec3 L = R_a * I_a * u.segment<3>(3) + (p_a - c).cross(m_a * u.head<3>()) + R_b * I_b * u.tail<3>() +
                   (p_b - c).cross(m_b * u.segment<3>(6));
    auto shift = [](double mass, const Vec3& d) { return mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()); };
    const Mat3 I_c = R_a * I_a * R_a.transpose() + shift(m_a, p_a - c) + R_b * I_b * R_b.transpose() + shift(m_b, p_b - c);
    const double before = 0.5 * u.dot(M * u);
    const double after = 0.5 * P.squaredNorm() / m + 0.5 * L.dot(I_c.inverse() * L);
    EXPECT_LT(std::abs(result.energy_lost - (before - after)), 1e-12 * before) << "trial " << trial;
    EXPECT_GT(result.energy_lost, 0.0);
  }
}

// The capture of the target by three tools arriving with small relative
// velocities: total momentum unchanged, welds at rest afterwards, the
// energy lost equal to the kinetic energy's drop, the same jump as the
// dense solve.
TEST(CaptureImpulse, ThreeGraspCaptureConservesMomentum) {
  const Model& robot = testing::referenceRobot();
  std::mt19937 rng(1532);
  for (int trial = 0; trial < 8; ++trial) {
    const FreeBody target = testing::asymmetricTarget();
    const testing::Grasped g = testing::graspAt(robot, target, {0, 1, 2}, rng);
    const ClosedChainModel model(robot, target, g.welds);
    ClosedChainData data(model);
    VecX u(model.nv);
    u.head(robot.nv) = testing::randomSpeeds(robot, rng, 0.02, 0.05);
    u.tail<6>() = 0.05 * VecX::Random(6);
    const VecX u_before = u;
    const Momentum before = closedChainMomentum(model, data, g.q, u);
    const double energy_before = closedChainKineticEnergy(model, data, g.q, u);
    const ImpulseResult result = captureImpulse(model, data, g.q, u);
    ASSERT_EQ(result.status, GraspStatus::Regular);
    const Momentum after = closedChainMomentum(model, data, g.q, u);
    EXPECT_LT((after.linear - before.linear).norm(), 1e-12 * before.linear.norm()) << "trial " << trial;
    EXPECT_LT((after.angular_about_com - before.angular_about_com).norm(), 1e-12 * before.angular_about_com.norm())
        << "trial " << trial;
    weldKinematics(model, data, g.q, u);
    EXPECT_LT((data.J * u).norm(), 1e-12 * (data.J * u_before).norm());
    const double energy_after = closedChainKineticEnergy(model, data, g.q, u);
    EXPECT_GT(result.energy_lost, 0.0);
    EXPECT_LT(std::abs(energy_before - energy_after - result.energy_lost), 1e-10 * energy_before);
    // Dense reference with the same M and J.
    weldKinematics(model, data, g.q, u_before);
    const MatX J = data.J;
    const ImpulseResult dense = rigidImpulse(closedChainMassMatrix(model, data, g.q), J, u_before);
    EXPECT_LT((dense.delta_u - result.delta_u).norm(), 1e-10 * result.delta_u.norm());
    EXPECT_LT((dense.impulse - result.impulse).norm(), 1e-9 * result.impulse.norm());
  }
}

TEST(CaptureImpulse, DependentConstraintRowsAreSingularButStillStopTheBody) {
  // The same pin twice: the rows are dependent, the status says so, and
  // the body still ends with the pinned point at rest.
  const MatX M = bodyMassMatrix(10.0, Vec3(1, 2, 3).asDiagonal());
  const MatX pin = pointTwistJacobian(Mat3::Identity(), Vec3(0.5, 0, 0)).topRows<3>();
  MatX J(6, 6);
  J << pin, pin;
  VecX u(6);
  u << 0.1, -0.2, 0.05, 0.3, 0.0, -0.1;
  const ImpulseResult twice = rigidImpulse(M, J, u);
  const ImpulseResult once = rigidImpulse(M, pin, u);
  EXPECT_EQ(twice.status, GraspStatus::SingularGrasp);
  EXPECT_EQ(once.status, GraspStatus::Regular);
  EXPECT_LT((twice.delta_u - once.delta_u).norm(), 1e-8 * once.delta_u.norm());
  EXPECT_LT(std::abs(twice.energy_lost - once.energy_lost), 1e-8 * once.energy_lost);
}


TEST(CaptureImpulse, GraspClosingAGapStaysInternalAndItsPullInKeepsTheMomentum) {
  // The tools 3 mm off their handles when the grasps close: the impulse
  // (tool rows at the grasp point) conserves momentum; pulling the tools
  // onto the handles (projection at fixed u) changes it by O(gap |u|),
  // which restoreMomentum puts back without reopening the welds' velocities.
  const Model& robot = testing::referenceRobot();
  std::mt19937 rng(1535);
  for (int trial = 0; trial < 3; ++trial) {
    const FreeBody target = testing::asymmetricTarget();
    const testing::Grasped g = testing::graspAt(robot, target, {0, 1, 2}, rng);
    const ClosedChainModel model(robot, target, g.welds);
    ClosedChainData data(model);
    VecX q = g.q;
    q.segment<3>(model.targetConfigIndex()) += Vec3(0.003, -0.001, 0.002);
    VecX u(model.nv);
    u.head(robot.nv) = testing::randomSpeeds(robot, rng, 0.05, 0.1);
    std::uniform_real_distribution<double> unit(-0.05, 0.05);
    for (int k = 0; k < 6; ++k) u[robot.nv + k] = unit(rng);
    const Momentum before = closedChainMomentum(model, data, q, u);
    const double scale_linear = before.linear.norm(), scale_angular = before.angular_about_com.norm();
    const ImpulseResult impulse = captureImpulse(model, data, q, u);
    ASSERT_EQ(impulse.status, GraspStatus::Regular);
    const Momentum after = closedChainMomentum(model, data, q, u);
    EXPECT_LT((after.linear - before.linear).norm(), 1e-12 * scale_linear) << "trial " << trial;
    EXPECT_LT((after.angular_about_com - before.angular_about_com).norm(), 1e-12 * scale_angular) << "trial " << trial;
    projectClosedChainState(model, data, q, u, 1e-13, 30);  // Newton from millimetres: more chord steps
    const Momentum pulled = closedChainMomentum(model, data, q, u);
    const double moved = (pulled.linear - before.linear).norm() + (pulled.angular_about_com - before.angular_about_com).norm();
    EXPECT_GT(moved, 1e-8) << "trial " << trial;  // the pull-in alone does change it
    restoreMomentum(model, data, q, u, before);
    const Momentum restored = closedChainMomentum(model, data, q, u);
    EXPECT_LT((restored.linear - before.linear).norm(), 1e-12 * scale_linear) << "trial " << trial;
    EXPECT_LT((restored.angular_about_com - before.angular_about_com).norm(), 1e-12 * scale_angular)
        << "trial " << trial;
    weldKinematics(model, data, q, u);
    EXPECT_LT(data.error.cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((data.J * u).norm(), 1e-12 * u.norm()) << "trial " << trial;
  }
}

}  // namespace
}  // namespace srw
