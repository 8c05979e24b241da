// The free-floating base relations of the planner against core's dynamics:
// the momentum map's generalised Jacobian against the base rows of the mass
// matrix, zero momentum by core's momentum(), the held base's torque against
// the time derivative of the angular momentum, and the predicted free drift
// against integrating the base's forward dynamics with the joints driven.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "core/dynamics.hpp"
#include "core/integrators.hpp"
#include "core/kinematics.hpp"
#include "core/robot_file.hpp"
#include "planning/base_motion.hpp"
#include "planning/joint_path.hpp"
#include "planning/so3.hpp"
#include "planning/trajectory_figures.hpp"
#include "tests/support/random_state.hpp"
#include "tests/support/reference_robot.hpp"

namespace srw {
namespace {

const Model& robot() { return testing::referenceRobot(); }

TEST(BaseMotion, GeneralisedJacobianMatchesTheMassMatrixBaseRows) {
  const Model& model = robot();
  Data data(model);
  BaseMotionData base(model);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const VecX q = testing::randomConfiguration(model, rng);
    const VecX qd = testing::randomSpeeds(model, rng).tail(model.nj);
    computeBaseMotion(model, base, q.tail(model.nj));
    const Vec3 w = freeBaseAngularVelocity(base, qd);
    const VecX u = zeroMomentumSpeeds(model, data, q, qd);  // -M_bb^-1 M_bm q_dot
    EXPECT_LT((w - u.segment<3>(3)).norm(), 1e-10 * (1.0 + w.norm()));
    // Those speeds carry no momentum (core's momentum, about the centre of mass).
    const Momentum h = momentum(model, data, q, u);
    EXPECT_LT(h.linear.norm(), 1e-9);
    EXPECT_LT(h.angular_about_com.norm(), 1e-9);
  }
}

TEST(BaseMotion, CenterOfMassAndItsJacobianMatchCore) {
  const Model& model = robot();
  Data data(model);
  BaseMotionData base(model);
  std::mt19937 rng(12);
  for (int trial = 0; trial < 5; ++trial) {
    const VecX q = testing::randomConfiguration(model, rng);
    forwardKinematics(model, data, q);
    const Vec3 c_I = centerOfMass(model, data);
    EXPECT_LT((systemCenterOfMass(model, base, q) - c_I).norm(), 1e-12);
    // Re-placing the base by the centre of mass reproduces the configuration.
    const VecX again = configurationWithCenterOfMass(model, base, baseRotation(q), c_I, q.tail(model.nj));
    EXPECT_LT((again.head<3>() - q.head<3>()).norm(), 1e-12);
    // dc_B/dq by central differences of core's centre of mass (base frame).
    computeBaseMotion(model, base, q.tail(model.nj));
    const Mat3 R = baseRotation(q);
    for (int j = 0; j < model.nj; j += 4) {
      VecX qp = q, qm = q;
      qp[7 + j] += 1e-6;
      qm[7 + j] -= 1e-6;
      forwardKinematics(model, data, qp);
      const Vec3 cp = centerOfMass(model, data);
      forwardKinematics(model, data, qm);
      const Vec3 cm = centerOfMass(model, data);
      EXPECT_LT((R * base.C.col(j) - (cp - cm) / 2e-6).norm(), 1e-8);
    }
  }
}

TEST(BaseMotion, HeldBaseTorqueIsTheRateOfAngularMomentum) {
  // A smooth joint motion with the base attitude held: the torque the
  // attitude controller applies equals dL/dt (L about the fixed centre of
  // mass, inertial), the base force is zero.
  const Model& model = robot();
  Data data(model);
  BaseMotionData base(model);
  std::mt19937 rng(13);
  const VecX q0 = testing::randomConfiguration(model, rng);
  const VecX amplitude = 0.4 * testing::randomSpeeds(model, rng).tail(model.nj);
  const Mat3 R = baseRotation(q0);
  const Vec3 c_I = systemCenterOfMass(model, base, q0);
  auto state = [&](double t, VecX& q, VecX& u, VecX& qdd) {
    const VecX joints = q0.tail(model.nj) + amplitude * std::sin(0.7 * t);
    const VecX qd = amplitude * 0.7 * std::cos(0.7 * t);
    qdd = -amplitude * 0.49 * std::sin(0.7 * t);
    q = configurationWithCenterOfMass(model, base, R, c_I, joints);
    u = VecX::Zero(model.nv);
    u.tail(model.nj) = qd;
    // Base translation that keeps the linear momentum zero (w = 0).
    const MatX& M = massMatrix(model, data, q);
    u.head<3>() = -M.topLeftCorner<3, 3>().llt().solve(M.topRightCorner(3, model.nj) * qd);
  };
  for (double t : {0.3, 1.1, 2.0}) {
    VecX q, u, qdd;
    state(t, q, u, qdd);
    const VecX Q = capturedMotionForces(model, data, q, u.tail(model.nj), qdd, true);
    EXPECT_LT(Q.head<3>().norm(), 1e-8);
    const double h = 1e-5;
    VecX qp, up, qm, um, unused;
    state(t + h, qp, up, unused);
    state(t - h, qm, um, unused);
    const Vec3 dL = (momentum(model, data, qp, up).angular_about_com - momentum(model, data, qm, um).angular_about_com) / (2 * h);
    EXPECT_LT((R * Q.segment<3>(3) - dL).norm(), 1e-6 * (1.0 + dL.norm())) << "t = " << t;
  }
}

TEST(BaseMotion, FreeDriftPredictionMatchesTheBaseDynamics) {
  // Drive the joints along a path and integrate only the base by its forward
  // dynamics (zero base wrench, the joints' accelerations prescribed): the
  // attitude at the end matches the planner's prediction from momentum
  // conservation (trajectory_figures.hpp).
  const Model& model = robot();
  Data data(model);
  BaseMotionData base(model);
  std::mt19937 rng(14);
  const VecX q0 = testing::randomConfiguration(model, rng);
  const VecX goal = q0.tail(model.nj) + 0.8 * testing::randomSpeeds(model, rng, 0.0, 1.0).tail(model.nj);
  const WaypointPath path({q0.tail(model.nj), goal}, {4.0});
  const Mat3 R0 = baseRotation(q0);
  const Vec3 c_I = systemCenterOfMass(model, base, q0);

  const TrajectorySamples predicted = sampleTrajectory(model, path, BaseMode::Free, R0, c_I, 20, 400, 4);

  VecX y(13);  // base configuration (7) and base speeds (6)
  y.head<7>() = q0.head<7>();
  y.tail<6>().setZero();
  const OdeRightHandSide f = [&](double t, const VecX& state, VecX& y_dot) {
    VecX joints, qd, qdd;
    path.evaluate(t, joints, qd, qdd);
    VecX q(model.nq), u(model.nv);
    q << state.head<7>(), joints;
    u << state.tail<6>(), qd;
    const MatX& M = massMatrix(model, data, q);
    const Eigen::Matrix<double, 6, 6> M_bb = M.topLeftCorner<6, 6>();
    const VecX Q_N = nonlinearEffects(model, data, q, u);
    const Vec6 rhs = -(M.topRightCorner(6, model.nj) * qdd + Q_N.head<6>());
    VecX q_dot(model.nq);
    configurationRate(model, q, u, q_dot);
    y_dot.resize(13);
    y_dot.head<7>() = q_dot.head<7>();
    y_dot.tail<6>() = M_bb.llt().solve(rhs);
  };
  AdaptiveOptions options;
  options.relative_tolerance = 1e-11;
  options.absolute_tolerance = 1e-13;
  DormandPrince integrator(options);
  ASSERT_EQ(integrator.integrate(f, 0.0, 4.0, y, [](VecX& s) { s.segment<4>(3).normalize(); }).status,
            AdaptiveResult::Status::Success);
  VecX q_end(model.nq);
  q_end << y.head<7>(), goal;
  const Mat3 R_end = baseRotation(q_end);
  const double drift = so3::log(R0.transpose() * R_end).norm();
  ASSERT_GT(drift, 1e-3);  // the motion does turn the base
  EXPECT_LT(so3::log(R_end.transpose() * predicted.R_IB_free.back()).norm(), 1e-6 * drift + 1e-9);
  // ... and the centre-of-mass placement of the base is right too.
  EXPECT_LT((q_end.head<3>() - predicted.configuration.back().head<3>()).norm(), 1e-7);
}

TEST(BaseMotion, FreeBaseForcesReproduceThePrescribedAccelerations) {
  const Model& model = robot();
  Data data(model);
  std::mt19937 rng(15);
  const VecX q = testing::randomConfiguration(model, rng);
  const VecX qd = testing::randomSpeeds(model, rng).tail(model.nj);
  const VecX qdd = testing::randomSpeeds(model, rng).tail(model.nj);
  const VecX Q = capturedMotionForces(model, data, q, qd, qdd, false);
  EXPECT_LT(Q.head<6>().norm(), 1e-8);  // nothing on the base
  const VecX u = zeroMomentumSpeeds(model, data, q, qd);
  const VecX u_dot = forwardDynamics(model, data, q, u, Q);
  EXPECT_LT((u_dot.tail(model.nj) - qdd).norm(), 1e-8);
}

}  // namespace
}  // namespace srw
