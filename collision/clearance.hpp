#pragma once
/// @file
/// Collision and clearance queries on a configuration q (size model.nq,
/// ordering: core/model.hpp), their gradients, and a point Jacobian.
///
/// Distances are signed (geometry.hpp): positive apart, minus the penetration
/// depth when overlapping. "In collision" means some checked pair has a
/// negative distance (touching, distance 0, is not a collision); "clear above
/// a margin" means every checked pair has distance >= margin.
/// Every query runs updatePlacements (forward kinematics) itself; pass a
/// CollisionData made for the same CollisionModel (one per thread).
#include <array>
#include <limits>

#include "collision/collision_model.hpp"

namespace srw {

/// Distance of one checked pair with its witness points p_IA (on the pair's
/// first object) and p_IB (on its second), in I [m], and the unit normal in
/// I: moving the second object along it increases the distance;
/// distance == normal_I . (p_IB - p_IA).
struct PairDistance {
  int pair = -1;  ///< index into CollisionModel::pairs(); -1: no pair (empty category)
  double distance = std::numeric_limits<double>::infinity();
  Vec3 p_IA = Vec3::Zero();
  Vec3 p_IB = Vec3::Zero();
  Vec3 normal_I = Vec3::UnitX();
};

struct ClearanceOptions {
  /// Also find the minimum of every category (default). Off, the query
  /// finds the overall minimum only and prunes harder.
  bool per_category = true;
};

struct ClearanceResult {
  PairDistance minimum;  ///< over every checked pair
  std::array<PairDistance, kPairCategoryCount> by_category;  ///< valid when per_category
  int pairs_evaluated = 0;  ///< narrow-phase evaluations (how much the broad phase left)
  const PairDistance& category(PairCategory c) const { return by_category[static_cast<int>(c)]; }
};

/// True when some checked pair overlaps (signed distance < 0); stops at the
/// first one found.
bool inCollision(const CollisionModel& cm, CollisionData& cd, const ConstVectorRef& q);

/// True when every checked pair is at least `margin` apart (margin >= 0 m);
/// stops at the first pair closer than that.
bool isClearAbove(const CollisionModel& cm, CollisionData& cd, const ConstVectorRef& q, double margin);

/// Minimum signed distance over the checked pairs (and per category), with
/// the pair and its witness points.
ClearanceResult clearance(const CollisionModel& cm, CollisionData& cd, const ConstVectorRef& q,
                          const ClearanceOptions& options = {});

/// Distance of checked pair `pair` at the placements of the last update
/// (updatePlacements or any query).
PairDistance pairDistance(const CollisionModel& cm, CollisionData& cd, int pair);

/// Gradient of a pair's signed distance, size nv, at the last update:
/// d/dt distance = g . u. Its joint part is the partial derivative with
/// respect to the joint angles [m/rad]; its base part is along the base
/// speeds (v_IB in I, w_IB_B in B), zero for robot-robot pairs (a rigid
/// motion of the whole robot leaves them unchanged). From the witness points
/// (envelope theorem): g = J_B(p_IB)^T n - J_A(p_IA)^T n. Valid where the
/// witness points are unique (not for parallel capsules at their minimum).
VecX distanceGradient(const CollisionModel& cm, const CollisionData& cd, const PairDistance& pair_distance);

/// The same collision query through FCL only: its DynamicAABBTreeCollisionManager
/// as broad phase and fcl::collide as narrow phase, on the same pair
/// filter. Slower and, for capsule-box and capsule-cylinder, less exact
/// (GJK); kept as an independent cross-check and a benchmark reference.
bool inCollisionFclBroadphase(const CollisionModel& cm, CollisionData& cd, const ConstVectorRef& q);

}  // namespace srw
