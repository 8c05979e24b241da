#pragma once
/// @file
/// The continuous motion check (a planner's edge check): is a straight path
/// between two configurations clear of collisions?
///
/// The path. q(s), s in [0, 1]: joint angles linear in s, base position
/// linear, base attitude along the shortest rotation (slerp). For the
/// planner, which plans in JOINT space with the base pose fixed as given,
/// pass two configurations with the same base pose: then only the joints
/// move. (A free-floating base would move with the arms; the planner's
/// trajectory optimiser and `srclear`, which checks executed motions whose
/// base does move, use the base terms.)
///
/// The resolution comes from a distance bound, not a fixed step. Along the
/// path a point of a link moves, per unit s, at most
///   sum over the joints r on its path of |dtheta_r| * R_r
/// (R_r bounds |a_r x (p - o_r)| from the link lengths and shape sizes; see
/// CollisionModel::motionBounds), plus |dp| + phi * R_base for the base's
/// translation dp and rotation angle phi (robot-world pairs only: a rigid
/// motion of the whole robot leaves robot-robot distances unchanged). So a
/// pair's distance d changes at most at a rate L per unit s, and a pair found
/// at distance d >= margin at s cannot go below the margin before
/// s + (d - margin) / L (conservative advancement). Each pair is re-evaluated
/// only when its own certificate runs out or is about to (within one more step
/// like the last, so that the pairs share the forward kinematics of a step);
/// a pair's step never falls below resolution / L, so the check always ends.
///
/// Guarantee. `Free`: every checked pair stays at or above
/// margin - resolution along the whole path (and at or above the margin at
/// every evaluated configuration). `Collision`: a configuration q(s) of the
/// path with a pair closer than the margin was found (a real violation; the
/// first one, to within the resolution). A violation deeper than the
/// resolution is never missed.
#include "collision/clearance.hpp"

namespace srw {

struct MotionCheckOptions {
  double margin = 0.0;        ///< required clearance [m], >= 0
  double resolution = 1e-3;   ///< [m], > 0: how far below the margin an unseen dip may go
  int max_steps = 100000;     ///< configurations evaluated before giving up (StepLimit)
};

enum class MotionStatus { Free, Collision, StepLimit };

struct MotionCheckResult {
  MotionStatus status = MotionStatus::Free;
  double s = 1.0;              ///< path parameter of the violation (Collision) or of the last step
  PairDistance violation;      ///< the pair closer than the margin (Collision)
  int steps = 0;               ///< configurations evaluated (forward kinematics runs)
  int pair_evaluations = 0;    ///< exact pair distances computed
};

/// The configuration at s of the path above (size nq).
VecX interpolateConfiguration(const Model& model, const ConstVectorRef& q_from, const ConstVectorRef& q_to,
                              double s);

/// Checks the path from q_from to q_to. Throws std::invalid_argument on
/// wrong sizes or options.
MotionCheckResult checkMotion(const CollisionModel& cm, CollisionData& cd, const ConstVectorRef& q_from,
                              const ConstVectorRef& q_to, const MotionCheckOptions& options = {});

/// Rate bound L of every checked pair along the path (m per unit s), as used
/// by checkMotion (exposed for tests).
std::vector<double> pairRateBounds(const CollisionModel& cm, const ConstVectorRef& q_from, const ConstVectorRef& q_to);

}  // namespace srw
