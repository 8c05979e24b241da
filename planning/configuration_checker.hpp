#pragma once
/// @file
/// The collision questions the planner asks, in the joint space of the whole
/// robot (size nj). The planner's stages see only this interface (OMPL's
/// separation of state space and validity checker); `CollisionChecker` answers
/// it with the collision library, placing the base where momentum
/// conservation puts it: attitude fixed (the start's), position such that the
/// system centre of mass stays at its start (core/base_motion.hpp).
#include <memory>
#include <string>

#include "collision/clearance.hpp"
#include "collision/motion_check.hpp"
#include "core/base_motion.hpp"

namespace srw {

class ConfigurationChecker {
 public:
  virtual ~ConfigurationChecker() = default;
  /// Number of joints (the dimension of the planning space).
  virtual int dimension() const = 0;
  /// True when every checked pair is at least the margin apart.
  virtual bool isValid(const VecX& joints) = 0;
  /// True when the straight joint-space segment between two valid
  /// configurations stays clear (a conservative continuous check).
  virtual bool isMotionValid(const VecX& from, const VecX& to) = 0;
  /// Minimum signed distance over the pairs that involve arm `arm` (every
  /// pair when arm < 0) [m]; with `other_arms` false, leaving out the pairs
  /// with the other arms (an arm's posture judged on its own).
  virtual double clearance(const VecX& joints, int arm = -1, bool other_arms = true) = 0;
  /// True when every checked pair between arm `arm_a`'s and arm `arm_b`'s
  /// objects is at least the margin apart.
  virtual bool armsClear(const VecX& joints, int arm_a, int arm_b) = 0;
  /// The closest pair as clearance() selects it, with its distance, for
  /// messages ("arm1/link7 - target at 0.012 m").
  virtual std::string closestPair(const VecX& joints, int arm = -1, bool other_arms = true) = 0;
  /// An independent checker for another thread (shares the geometry).
  virtual std::unique_ptr<ConfigurationChecker> clone() const = 0;

  long validity_checks = 0;
  long motion_checks = 0;
};

/// ConfigurationChecker on the collision library.
class CollisionChecker : public ConfigurationChecker {
 public:
  /// `collision_model` must outlive the checker. The base attitude R_IB and
  /// the system centre of mass c_I (inertial) place the base for every
  /// query; margin >= 0 and resolution > 0 as in MotionCheckOptions.
  CollisionChecker(const CollisionModel& collision_model, const Mat3& R_IB, const Vec3& c_I, double margin,
                   double resolution);

  int dimension() const override { return cm_.model().nj; }
  bool isValid(const VecX& joints) override;
  bool isMotionValid(const VecX& from, const VecX& to) override;
  double clearance(const VecX& joints, int arm = -1, bool other_arms = true) override;
  bool armsClear(const VecX& joints, int arm_a, int arm_b) override;
  std::string closestPair(const VecX& joints, int arm = -1, bool other_arms = true) override;
  std::unique_ptr<ConfigurationChecker> clone() const override;

  /// The full configuration (size nq) of a joint vector.
  VecX configuration(const VecX& joints);
  double margin() const { return options_.margin; }
  const CollisionModel& collisionModel() const { return cm_; }

 private:
  /// The closest of the pairs clearance(joints, arm, other_arms) looks at.
  PairDistance closest(const VecX& joints, int arm, bool other_arms);
  const CollisionModel& cm_;
  CollisionData cd_;
  BaseMotionData base_;
  Mat3 R_IB_;
  Vec3 c_I_;
  MotionCheckOptions options_;
};

}  // namespace srw
