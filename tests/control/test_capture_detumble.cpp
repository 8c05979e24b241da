// The capture and the cooperative detumble (control/capture_detumble.hpp)
// on the reference robot holding the reference cube: a seeded battery of
// tumbles, each must end at rest within the limits with the momentum
// bookkeeping closed; and the grasp that cannot close.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "control/capture_detumble.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "tests/support/grasped_target.hpp"
#include "tests/support/reference_robot.hpp"

namespace srw {
namespace {

using testing::captureCase;
using testing::CaptureCase;
using testing::referenceCube;

TEST(CaptureDetumble, TumblingCubeIsBroughtToRestWithinTheLimits) {
  const Model& robot = testing::referenceRobot();
  std::mt19937 rng(1540);
  const double deg = M_PI / 180.0;
  int detumbled = 0;
  const std::vector<double> rates = {1.0 * deg, 3.0 * deg, 5.0 * deg};
  for (double rate : rates) {
    const CaptureCase c = captureCase(rate, rng);
    const ClosedChainModel model(robot, referenceCube(), c.welds);
    CaptureDetumbleSettings settings;
    const CaptureDetumbleResult result = captureAndDetumble(model, c.q, c.u, settings);
    EXPECT_EQ(result.status, CaptureDetumbleResult::Status::Detumbled) << rate / deg << " deg/s: " << result.message;
    if (result.status == CaptureDetumbleResult::Status::Detumbled) ++detumbled;
    EXPECT_TRUE(result.limits_respected);
    EXPECT_LE(result.peak_joint_torque, 50.0 * (1 + 1e-9));
    EXPECT_LE(result.peak_base_torque, 100.0 * (1 + 1e-9));
    EXPECT_LT(result.final_target_rate, 1e-4);
    EXPECT_LT(result.final_attitude_error, 1e-6);
    // The capture: an internal impulse.
    EXPECT_GT(result.capture.energy_lost, 0.0);
    EXPECT_LT(result.capture.linear_momentum_change, 1e-12 * 800.0 * 1.0);
    // Bookkeeping over the run.
    EXPECT_LT(result.max_position_drift, 1e-9);
    EXPECT_LT(result.max_rotation_drift, 1e-9);
    EXPECT_LT(result.linear_momentum_drift, 1e-9);
    EXPECT_GT(result.peak_internal_force, 0.0);
    std::printf("tumble %.1f deg/s: %s at %.2f s, peak joint %.2f N m, base %.2f N m, internal %.3f N, grasp %.2f N, "
                "saturated %.1f%%, angular balance %.2e\n",
                rate / deg, statusName(result.status), result.detumble_time, result.peak_joint_torque,
                result.peak_base_torque, result.peak_internal_force, result.peak_grasp_force,
                100.0 * result.saturated_fraction, result.angular_momentum_drift);
  }
  RecordProperty("detumbled", std::to_string(detumbled) + " of " + std::to_string(rates.size()));
}

// The net wrench the grasps exert on the target, G w, from the plant's
// forward dynamics (core/closed_chain.hpp) under generalised force Q.
Vec6 netGraspWrench(const ClosedChainModel& model, const VecX& q, const VecX& u, const VecX& Q) {
  ClosedChainData data(model);
  closedChainForwardDynamics(model, data, q, u, Q);
  std::vector<Vec3> points;
  for (int i = 0; i < static_cast<int>(model.welds.size()); ++i)
    points.push_back(graspFramePose(model, q, i).translation());
  return graspMatrix(points, targetState(model, q, u).p_ICm) * graspWrenches(model, data);
}

// Right after a capture, the law's joint torques must make the grasps exert
// the wrench W it commands on the target (its part beyond the wrench that
// the velocity-product compensation alone leaves), and its self-motion
// damping must exert none. Before the arms' operational-space inertia was
// compensated the realised wrench was 1/3 to 2/3 of W (the detumble ran at
// ~0.15 1/s for k_w = 0.5 1/s), and the kinematic null-space damping put
// ~10 |W| on the target.
TEST(CaptureDetumble, JointTorquesExertTheCommandedWrenchOnTheTarget) {
  const Model& robot = testing::referenceRobot();
  std::mt19937 rng(1560);
  for (double rate_deg : {2.0, 10.0, 30.0}) {
    const CaptureCase c = captureCase(rate_deg * M_PI / 180.0, rng);
    const ClosedChainModel model(robot, referenceCube(), c.welds);
    ClosedChainData data(model);
    VecX q = c.q, u = c.u;
    captureImpulse(model, data, q, u);
    DetumbleLimits none;
    none.joint_torque = 0.0;
    none.base_torque.setZero();
    DetumbleGains gains;
    const DetumbleCommand command = cooperativeDetumble(model, data, q, u, Vec3::Zero(), gains, none);
    VecX Q = command.Q;
    Q.segment<3>(3).setZero();  // the base torque acts on the whole system, not through the grasps
    // The velocity-product compensation alone, from the tree's own Newton-Euler.
    Data tree(robot);
    nonlinearEffects(robot, tree, q.head(robot.nq), u.head(robot.nv));
    VecX Q_passive = VecX::Zero(model.nv);
    Q_passive.segment(6, robot.nj) = tree.Q_N.tail(robot.nj);
    const Vec6 realised = netGraspWrench(model, q, u, Q) - netGraspWrench(model, q, u, Q_passive);
    const double size = command.target_wrench.norm();
    EXPECT_GT(size, 0.1 * rate_deg);  // not a vacuous comparison
    EXPECT_LT((realised - command.target_wrench).norm(), 0.05 * size)
        << rate_deg << " deg/s: realised " << realised.transpose() << ", commanded "
        << command.target_wrench.transpose();
    gains.self_motion_damping = 0.0;
    VecX Q_undamped = cooperativeDetumble(model, data, q, u, Vec3::Zero(), gains, none).Q;
    Q_undamped.segment<3>(3).setZero();
    EXPECT_GT((Q - Q_undamped).norm(), 0.5 * size / 10.0);  // the damping torque is there
    EXPECT_LT((netGraspWrench(model, q, u, Q) - netGraspWrench(model, q, u, Q_undamped)).norm(), 0.05 * size)
        << rate_deg << " deg/s";
  }
}

// The sweep's 12-40 deg/s tumbles were not detumbled within 60 s before the
// fix above (the slow mode); 20 deg/s is now within about the time the base
// attitude loop needs (its 3 deg slew at 100 N m).
TEST(CaptureDetumble, FastTumbleIsDetumbledWithinTheBaseLoopsTime) {
  std::mt19937 rng(1550);
  const CaptureCase c = captureCase(20.0 * M_PI / 180.0, rng);
  const ClosedChainModel model(testing::referenceRobot(), referenceCube(), c.welds);
  CaptureDetumbleSettings settings;
  settings.duration = 40.0;
  settings.capture_velocity_tolerance = 2.0;
  const CaptureDetumbleResult result = captureAndDetumble(model, c.q, c.u, settings);
  EXPECT_EQ(result.status, CaptureDetumbleResult::Status::Detumbled) << result.message;
  EXPECT_LT(result.detumble_time, 35.0);
  EXPECT_TRUE(result.limits_respected);
}

// The holding figure (CaptureReport::closing_*) against an independent
// computation on one grasp: the mean force and torque are the target's own
// momentum jumps over the closing time (m dv, and I dw less the force's
// moment about the grasp point), and the joint torques are F . (the tool's
// twist per unit joint rate) by central finite differences of the tool
// pose, not the tool Jacobian.
TEST(CaptureDetumble, ClosingLoadIsTheTargetsMomentumJumpOverTheClosingTime) {
  const Model& robot = testing::referenceRobot();
  std::mt19937 rng(1570);
  const CaptureCase c = captureCase(8.0 * M_PI / 180.0, rng);
  const ClosedChainModel model(robot, referenceCube(), {c.welds[0]});
  CaptureDetumbleSettings settings;
  settings.duration = 0.01;
  settings.closing_time = 0.25;
  settings.capture_velocity_tolerance = 2.0;
  const CaptureDetumbleResult result = captureAndDetumble(model, c.q, c.u, settings);
  ASSERT_EQ(result.capture.closing_force.size(), 1u);

  ClosedChainData data(model);
  VecX q = c.q, u = c.u;
  const FreeBodyState before = targetState(model, q, u);
  captureImpulse(model, data, q, u);
  const FreeBodyState after = targetState(model, q, u);
  const FreeBody& cube = model.target;
  const Vec3 momentum_jump = cube.mass * (after.v_ICm - before.v_ICm);
  const Mat3 I_I = before.R_IT * cube.I_Cm_T * before.R_IT.transpose();
  const Vec3 spin_jump = I_I * (after.R_IT * after.w_IT_T - before.R_IT * before.w_IT_T);
  const Vec3 p_grasp = graspFramePose(model, q, 0).translation();
  const Vec3 torque_at_grasp = spin_jump - (p_grasp - before.p_ICm).cross(momentum_jump);
  const double dt = settings.closing_time;
  EXPECT_GT(momentum_jump.norm(), 1.0);  // a real capture, not zero against zero
  EXPECT_NEAR(result.capture.closing_force[0], momentum_jump.norm() / dt, 1e-9 * momentum_jump.norm() / dt);
  EXPECT_NEAR(result.capture.closing_torque[0], torque_at_grasp.norm() / dt, 1e-8 * (1.0 + spin_jump.norm() / dt));

  // The tool's wrench on the target is (momentum_jump, torque_at_grasp) / dt;
  // the arm transmits it with tau_j = F . dX_tool/dq_j.
  const Vec6 F = (Vec6() << momentum_jump, torque_at_grasp).finished() / dt;
  const Arm& arm = robot.arms[model.welds[0].arm];
  Data kinematics(robot);
  double peak = 0.0;
  const double h = 1e-6;
  for (int j = 0; j < static_cast<int>(arm.bodies.size()); ++j) {
    VecX plus = c.q.head(robot.nq), minus = plus;
    plus[7 + arm.first_joint + j] += h;
    minus[7 + arm.first_joint + j] -= h;
    forwardKinematics(robot, kinematics, plus);
    const Eigen::Isometry3d X_plus = toolPose(robot, kinematics, model.welds[0].arm);
    forwardKinematics(robot, kinematics, minus);
    const Eigen::Isometry3d X_minus = toolPose(robot, kinematics, model.welds[0].arm);
    const Vec3 velocity = (X_plus.translation() - X_minus.translation()) / (2 * h);
    const Eigen::AngleAxisd turn(X_plus.linear() * X_minus.linear().transpose());
    const Vec3 spin = turn.angle() * turn.axis() / (2 * h);
    peak = std::max(peak, std::abs(F.head<3>().dot(velocity) + F.tail<3>().dot(spin)));
  }
  std::printf("one grasp, 8 deg/s, dt = %.2f s: mean force %.2f N, torque %.2f N m, peak joint %.3f N m\n", dt,
              result.capture.closing_force[0], result.capture.closing_torque[0], peak);
  EXPECT_GT(peak, 0.1);
  EXPECT_NEAR(result.capture.closing_joint_torque[0], peak, 1e-6 * peak);
  EXPECT_EQ(result.capture.closing_within_limits, peak <= settings.limits.joint_torque);
}

TEST(CaptureDetumble, GraspFarFromItsHandleDoesNotClose) {
  const Model& robot = testing::referenceRobot();
  std::mt19937 rng(1541);
  CaptureCase c = captureCase(0.05, rng);
  c.welds[1].X_TG.translation() += Vec3(0.05, 0.0, 0.0);  // arm 2's handle 5 cm off
  const ClosedChainModel model(robot, referenceCube(), c.welds);
  const CaptureDetumbleResult result = captureAndDetumble(model, c.q, c.u, CaptureDetumbleSettings{});
  EXPECT_EQ(result.status, CaptureDetumbleResult::Status::GraspTooFar);
  EXPECT_NE(result.message.find("arm2"), std::string::npos) << result.message;
  EXPECT_TRUE(result.history.empty());
  // A handle that moves too fast relative to the tool.
  CaptureCase fast = captureCase(0.05, rng);
  fast.u.tail<6>().head<3>() = Vec3(0.5, 0.0, 0.0);
  const ClosedChainModel fast_model(robot, referenceCube(), fast.welds);
  const CaptureDetumbleResult fast_result = captureAndDetumble(fast_model, fast.q, fast.u, CaptureDetumbleSettings{});
  EXPECT_EQ(fast_result.status, CaptureDetumbleResult::Status::GraspTooFar);
  EXPECT_NE(fast_result.message.find("m/s"), std::string::npos) << fast_result.message;
  // Non-finite state: misuse.
  fast.u[0] = std::nan("");
  EXPECT_THROW(captureAndDetumble(fast_model, fast.q, fast.u, CaptureDetumbleSettings{}), std::invalid_argument);
}


TEST(CaptureDetumble, GraspsClosingOneByOneConserveMomentumThroughEachClosing) {
  // One arm, then two, then three, 0.1 s apart, on a slowly tumbling cube:
  // each closing is an internal impulse of the grasps closed so far.
  const Model& robot = testing::referenceRobot();
  std::mt19937 rng(1542);
  const CaptureCase c = captureCase(0.5 * M_PI / 180.0, rng);
  const ClosedChainModel model(robot, referenceCube(), c.welds);
  CaptureDetumbleSettings settings;
  settings.duration = 1.0;
  settings.closing_interval = 0.1;
  const CaptureDetumbleResult result = captureAndDetumble(model, c.q, c.u, settings);
  ASSERT_NE(result.status, CaptureDetumbleResult::Status::GraspTooFar) << result.message;
  ASSERT_EQ(result.capture.closings.size(), 3u);
  double total_lost = 0.0;
  for (int i = 0; i < 3; ++i) {
    const GraspClosing& closing = result.capture.closings[i];
    EXPECT_NEAR(closing.time, 0.1 * i, 1e-12);
    ASSERT_EQ(closing.arms.size(), 1u);
    EXPECT_EQ(closing.arms[0], c.welds[i].arm);
    EXPECT_EQ(closing.closed, i + 1);
    // Momentum through the closing (the cube's ~4 kg m/s and ~2 kg m^2/s).
    EXPECT_LT(closing.linear_momentum_change, 1e-12 * 800.0) << "closing " << i;
    EXPECT_LT(closing.angular_momentum_change, 1e-12 * 800.0) << "closing " << i;
    // The impulse's closed-form loss is the measured drop of kinetic energy.
    EXPECT_GT(closing.energy_lost, 0.0) << "closing " << i;
    EXPECT_NEAR(closing.kinetic_energy_before - closing.kinetic_energy_after, closing.energy_lost,
                1e-9 * closing.kinetic_energy_before)
        << "closing " << i;
    total_lost += closing.energy_lost;
    std::printf("closing %d (arm %d) at %.2f s: kinetic energy %.6g -> %.6g J, lost %.4g J\n", i + 1,
                closing.arms[0] + 1, closing.time, closing.kinetic_energy_before, closing.kinetic_energy_after,
                closing.energy_lost);
  }
  EXPECT_NEAR(result.capture.energy_lost, total_lost, 1e-15 * total_lost + 1e-300);
  // Between and after the closings: loops closed, linear momentum constant.
  EXPECT_LT(result.max_position_drift, 1e-9);
  EXPECT_LT(result.linear_momentum_drift, 1e-9);
  // The history's open grasps: the handles move off the waiting tools
  // (they start on them) until they close; none after.
  ASSERT_GT(result.history.size(), 3u);
  ASSERT_NEAR(result.history[1].time, 0.05, 1e-12);
  EXPECT_GT(result.history[1].grasp_gap, 0.0);
  EXPECT_EQ(result.history[1].grasp_force.size(), 1u);
  EXPECT_EQ(result.history.back().grasp_gap, 0.0);
  EXPECT_EQ(result.history.back().grasp_force.size(), 3u);
}

TEST(CaptureDetumble, LaterGraspFarFromItsHandleStopsTheRunWhenItShouldClose) {
  const Model& robot = testing::referenceRobot();
  std::mt19937 rng(1543);
  CaptureCase c = captureCase(0.5 * M_PI / 180.0, rng);
  c.welds[2].X_TG.translation() += Vec3(0.05, 0.0, 0.0);  // arm 3's handle 5 cm off
  const ClosedChainModel model(robot, referenceCube(), c.welds);
  CaptureDetumbleSettings settings;
  settings.duration = 1.0;
  settings.closing_interval = 0.1;
  const CaptureDetumbleResult result = captureAndDetumble(model, c.q, c.u, settings);
  EXPECT_EQ(result.status, CaptureDetumbleResult::Status::GraspTooFar);
  EXPECT_NE(result.message.find("arm3"), std::string::npos) << result.message;
  EXPECT_NE(result.message.find("t = 0.200 s"), std::string::npos) << result.message;
  EXPECT_EQ(result.capture.closings.size(), 2u);
  ASSERT_FALSE(result.history.empty());
  EXPECT_LT(result.history.back().time, 0.2 + 1e-12);
}

}  // namespace
}  // namespace srw
