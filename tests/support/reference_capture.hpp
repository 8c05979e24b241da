#pragma once
// The shipped reference capture target (data/targets/capture_reference.yaml)
// on the reference robot, loaded once per test process.
#include "planning/capture_target.hpp"
#include "tests/support/reference_robot.hpp"

namespace srw::testing {

inline const CaptureTarget& referenceCaptureTarget() {
  static const CaptureTarget target =
      loadCaptureTarget(referenceRobot(), SRW_DATA_DIR "/targets/capture_reference.yaml");
  return target;
}

}  // namespace srw::testing
