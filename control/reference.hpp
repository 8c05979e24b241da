#pragma once
/// @file
/// What the controller tracks: a constant set-point of the control
/// coordinates, or a time-parameterised trajectory (joint_trajectory.hpp)
/// bound to the robot's coordinates.
#include <memory>
#include <string>

#include "core/joint_trajectory.hpp"
#include "control/tracking_law.hpp"
#include "core/model.hpp"

namespace srw {

class Reference {
 public:
  /// A set-point Theta_d (size 3 + nj), zero rate and acceleration.
  static Reference setpoint(const VecX& theta_desired);
  /// A trajectory; throws InputError (with `source`) when it does not fit
  /// the robot (bindTrajectory). Missing base-attitude columns mean zero.
  static Reference trajectory(const Model& model, JointTrajectory trajectory, const std::string& source);

  bool isTrajectory() const { return trajectory_ != nullptr; }
  const JointTrajectory* trajectoryData() const { return trajectory_.get(); }
  int size() const { return static_cast<int>(setpoint_.size()); }

  /// Theta_d, its rate and acceleration at time t [s]; `out` is resized.
  /// `scratch` is the caller's workspace (the object itself is immutable and
  /// can be shared between threads).
  void evaluate(double t, TrackingReference& out, TrackingReference& scratch) const;

 private:
  VecX setpoint_;
  std::shared_ptr<const JointTrajectory> trajectory_;
  std::vector<int> column_;
};

}  // namespace srw
