#pragma once
/// @file
/// The start of a capture scenario without an approach (srexec, and the
/// capture benchmark): the capture target file's target as a free body with
/// its initial state, the welds of its handles, and the arms waiting, at
/// rest, at the grasp frames the handles reach at the capture.
#include <string>
#include <vector>

#include "core/closed_chain.hpp"
#include "core/free_body.hpp"
#include "planning/capture_target.hpp"

namespace srw {

/// The target of a capture target file for the closed-chain model.
struct CaptureSetup {
  FreeBody body;         ///< mass, centre of mass in T, inertia about it
  FreeBodyState start;   ///< at t = 0: the file's pose and twist (the twist's angular part given in I)
  std::vector<GraspWeld> welds;  ///< one per handle, in the file's order
};

CaptureSetup captureSetup(const CaptureTarget& target);

/// The arms placed so that each tool is on its handle's grasp frame when the
/// target is at `at_capture`: inverse kinematics of each arm (solveArmIk,
/// joint bounds +-2 pi) from q_robot, then from that arm straight when the
/// first fails; the base stays where q_robot has it.
struct ArmsAtHandles {
  VecX q_robot;             ///< size model.nq
  bool reached = true;
  std::string failed_arm;   ///< when not reached: the arm's name, and its errors
  double position_error = 0.0, angle_error = 0.0;  ///< [m], [rad]
};

ArmsAtHandles armsAtHandles(const Model& model, const CaptureTarget& target, const CaptureSetup& setup,
                            const FreeBodyState& at_capture, const VecX& q_robot);

}  // namespace srw
