// Capture target files: the shipped targets load, the grasp frames follow
// the file's definition, and every mistake is an InputError naming the field.
#include <gtest/gtest.h>

#include <cmath>

#include "core/input_error.hpp"
#include "core/robot_file.hpp"
#include "core/rotation.hpp"
#include "planning/capture_target.hpp"
#include "tests/support/reference_robot.hpp"

namespace srw {
namespace {

const Model& robot() { return testing::referenceRobot(); }

TEST(CaptureTarget, ShippedTargetsLoadWithAHandlePerArm) {
  for (const char* name : {"capture_reference", "capture_rotated", "capture_edge"}) {
    const CaptureTarget t = loadCaptureTarget(robot(), std::string(SRW_DATA_DIR "/targets/") + name + ".yaml");
    EXPECT_EQ(t.handles.size(), 3u) << name;
    EXPECT_DOUBLE_EQ(t.mass, 800.0) << name;  // Table 3
    EXPECT_NEAR(t.geometry.box_size.minCoeff(), 1.0, 1e-12) << name;
    EXPECT_NEAR(t.I_Cm_T(0, 0), 800.0 / 6.0, 1e-6) << name;  // a 1 m cube: m a^2 / 6
    for (int a = 0; a < 3; ++a) EXPECT_NE(t.handleOfArm(a), nullptr) << name;
  }
}

TEST(CaptureTarget, GraspFrameHasTheToolAxisAlongTheApproach) {
  const CaptureTarget t = loadCaptureTarget(robot(), SRW_DATA_DIR "/targets/capture_rotated.yaml");
  const Mat3 R_IT = rotationFromRollPitchYaw(Vec3(15, 8, 10) * M_PI / 180.0);  // the file's attitude
  for (const Handle& h : t.handles) {
    const Eigen::Isometry3d X_IG = t.graspPose(h);
    // Tool axis = the tool frame's -z (link 7's -z) points along the approach.
    EXPECT_LT((-X_IG.linear().col(2) - R_IT * h.approach_T).norm(), 1e-12);
    EXPECT_LT((X_IG.linear().transpose() * X_IG.linear() - Mat3::Identity()).norm(), 1e-12);
    EXPECT_NEAR(X_IG.linear().determinant(), 1.0, 1e-12);
    // The pre-grasp sits `standoff` back along the approach, same orientation.
    const Eigen::Isometry3d X_IP = t.preGraspPose(h);
    EXPECT_LT((X_IG.translation() - X_IP.translation() - h.standoff * R_IT * h.approach_T).norm(), 1e-12);
    EXPECT_LT((X_IP.linear() - X_IG.linear()).norm(), 1e-15);
  }
  // tool_x is made orthogonal to the approach: arm 1's tool x is +x of T.
  const Handle* h1 = t.handleOfArm(0);
  EXPECT_LT((t.graspPose(*h1).linear().col(0) - R_IT.col(0)).norm(), 1e-12);
}

struct BadFile {
  const char* file;
  const char* field;  // expected in the error's field path
};

class BadTarget : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadTarget, IsAnInputErrorNamingTheField) {
  const std::string file = std::string(SRW_TEST_DATA_DIR "/planning/") + GetParam().file;
  try {
    loadCaptureTarget(robot(), file);
    FAIL() << "no error for " << file;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file);
    EXPECT_NE(e.field().find(GetParam().field), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Files, BadTarget,
                         ::testing::Values(BadFile{"bad_unknown_arm.yaml", "handles[0].arm"},
                                           BadFile{"bad_duplicate_handle.yaml", "handles[1].arm"},
                                           BadFile{"bad_parallel_tool_x.yaml", "handles[0].tool_x"},
                                           BadFile{"bad_zero_approach.yaml", "handles[0].approach"},
                                           BadFile{"bad_negative_standoff.yaml", "handles[0].standoff"},
                                           BadFile{"bad_missing_mass.yaml", "mass"},
                                           BadFile{"bad_inertia.yaml", "inertia"},
                                           BadFile{"bad_unknown_key.yaml", "twist"},
                                           BadFile{"bad_twist_not_finite.yaml", "twist.angular_deg"},
                                           BadFile{"bad_no_handles.yaml", "handles"}));

}  // namespace
}  // namespace srw
