#pragma once
/// @file
/// Capture targets: the target file of the collision library (`srw-target/1`:
/// pose in I, box) extended with what a capture needs: the target's mass
/// properties and, per arm, a handle (the grasp frame and its approach).
///
///   format: srw-target/1
///   name: reference
///   pose: {position: [3.2, 0, 0], attitude_rpy_deg: [0, 0, 0]}   # T in I
///   box: {size: [1, 1, 1]}
///   mass: 800                              # kg (Table 3)
///   com: [0, 0, 0]                         # m, in T (optional, default 0)
///   inertia: {about: com, diagonal: [133.333, 133.333, 133.333]}  # kg m^2, T axes
///   handles:
///     - arm: arm1
///       point: [-0.58, 0, 0.35]   # m, in T: where the tool point goes
///       approach: [1, 0, 0]       # in T: the direction the tool moves on the final approach
///       tool_x: [0, 0, 1]         # in T: the tool frame's x axis at the grasp
///       standoff: 0.15            # m: pre-grasp distance back along the approach
///
/// The grasp frame G. The tool frame (link 7's frame translated to the tool
/// point; its -z axis is the tool axis) coincides with G at the grasp: G's
/// origin is `point`, its z axis is `-approach` (the tool axis points along
/// the approach), its x axis is `tool_x` made orthogonal to the approach.
/// The pre-grasp frame is G moved back by `standoff` along the approach.
///
/// Validation names the file and the field (srw::InputError): mass > 0,
/// inertia physical (core's centralInertia), approach non-zero, tool_x not
/// parallel to the approach, standoff >= 0, the arm one of the robot's and
/// at most one handle per arm. An arm without a handle keeps its start
/// joints as its goal. Optional `twist: {linear: [m/s], angular: [rad/s] |
/// angular_deg: [deg/s]}`: the target's motion at t = 0, velocity of its
/// centre of mass and angular velocity, both in I (default at rest); the
/// planner ignores it, srexec's capture scenarios move the target with it
/// (control/capture_scenario.hpp).
#include <string>
#include <vector>

#include "collision/target_file.hpp"
#include "core/model.hpp"

namespace srw {

/// One arm's handle on the target.
struct Handle {
  int arm = -1;                    ///< arm index in the model
  std::string arm_name;
  Vec3 p_TG = Vec3::Zero();        ///< grasp point in T [m]
  Vec3 approach_T = Vec3::UnitX(); ///< unit approach direction in T
  Mat3 R_TG = Mat3::Identity();    ///< grasp frame axes in T
  double standoff = 0.0;           ///< [m]
};

/// A target to capture: geometry and pose (collision library), mass
/// properties and handles.
struct CaptureTarget {
  Target geometry;
  double mass = 0.0;                ///< [kg]
  Vec3 p_TCm = Vec3::Zero();        ///< centre of mass in T [m]
  Mat3 I_Cm_T = Mat3::Zero();       ///< inertia about the centre of mass, T axes [kg m^2]
  std::vector<Handle> handles;
  Vec3 v_ICm = Vec3::Zero();   ///< velocity of the centre of mass at t = 0, in I [m/s] (`twist`)
  Vec3 w_IT_I = Vec3::Zero();  ///< angular velocity at t = 0, in I [rad/s] (`twist`)

  /// Handle of an arm; nullptr when the arm has none.
  const Handle* handleOfArm(int arm) const;
  /// The grasp frame in I (the tool frame's pose at the grasp).
  Eigen::Isometry3d graspPose(const Handle& handle) const;
  /// The pre-grasp frame in I: the grasp frame moved back by the standoff.
  Eigen::Isometry3d preGraspPose(const Handle& handle) const;
  /// Approach direction in I (unit).
  Vec3 approachDirection(const Handle& handle) const;
};

/// Reads a capture target file (format above) for a robot. Throws InputError
/// naming the file and the field.
CaptureTarget loadCaptureTarget(const Model& model, const std::string& file_name);

}  // namespace srw
