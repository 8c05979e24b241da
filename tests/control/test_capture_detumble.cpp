// The capture and the cooperative detumble (control/capture_detumble.hpp)
// on the reference robot holding the reference cube: a seeded battery of
// tumbles, each must end at rest within the limits with the momentum
// bookkeeping closed; and the grasp that cannot close.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "control/capture_detumble.hpp"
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

}  // namespace
}  // namespace srw
