#pragma once
/// @file
/// The collision description of a robot and its world (immutable
/// `CollisionModel`, shared across threads) and the per-thread workspace
/// (`CollisionData`), after Pinocchio's GeometryModel / GeometryData split.
///
/// Objects. Every collision shape of every body (Body::collision, in the body
/// frame) becomes one object named after its body ("arm2/link5"; a body's
/// second shape is "arm2/link5#2"), then every world object (e.g. the target
/// box, fixed in the inertial frame I). Each object holds its FCL geometry
/// (std::shared_ptr, shared by every CollisionData).
///
/// Pairs. Checked: every pair of objects except those on the same body, those
/// whose bodies share a joint (base-link 1 of each arm, link j - link j+1),
/// the pairs the robot file allows (Arm::allowed_collisions: an SRDF's
/// disabled collisions), the pairs allowed by `CollisionModelOptions` (e.g. a
/// grasp letting arm 1's tool capsule touch the target), and world-world
/// pairs (world objects do not move). Each checked pair has a category:
///   arm-arm    links of two different arms,
///   arm-self   two links of one arm (non-adjacent, not allowed),
///   arm-base   a link and the base,
///   arm-world  a link and a world object (the target),
///   base-world the base and a world object.
///
/// Broad phase. Objects are grouped (the base, each arm, the world); a query
/// bounds each group and each object by an axis-aligned box in I and skips a
/// whole group pair, then an object pair, when the boxes prove it cannot
/// matter (apart for a collision query; farther than the best distance so far
/// of its category for a distance query). A fixed two-level hierarchy fits a
/// robot of a few dozen objects with this structure better than FCL's
/// generic dynamic AABB tree, which prunes a distance query with one global
/// bound and so cannot give per-category minima; `inCollisionFclBroadphase`
/// keeps FCL's tree as an independent cross-check (tests, benchmark).
#include <array>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <fcl/geometry/collision_geometry.h>
#include <fcl/narrowphase/collision_object.h>

#include "collision/geometry.hpp"
#include "core/model.hpp"

namespace fcl {
template <typename S>
class DynamicAABBTreeCollisionManager;
}

namespace srw {

enum class PairCategory { ArmArm = 0, ArmSelf = 1, ArmBase = 2, ArmWorld = 3, BaseWorld = 4 };
constexpr int kPairCategoryCount = 5;
/// "arm-arm", "arm-self", "arm-base", "arm-world", "base-world".
const char* pairCategoryName(PairCategory category);

/// A shape fixed in the inertial frame: `shape`'s centre, axes and segment
/// points are in I (CollisionShape's "body" is I).
struct WorldObject {
  std::string name;
  CollisionShape shape;
};

struct CollisionModelOptions {
  /// Pairs never checked, by object name: a body name ("arm1/link7": every
  /// shape of that body) or a world object's name ("target"). Unknown names
  /// throw std::invalid_argument.
  std::vector<std::pair<std::string, std::string>> allowed_pairs;
  /// Every body must carry at least one collision shape (default): a robot
  /// file that forgot a link's geometry is bad input (srw::InputError naming
  /// the field), not a link that silently passes through everything.
  bool require_geometry_on_every_body = true;
};

/// One collision object.
struct GeometryObject {
  std::string name;
  int body = -1;   ///< body index; -1 for a world object
  int arm = -1;    ///< arm index; -1 for the base and world objects
  int group = 0;   ///< 0 base, 1 + arm, 1 + number of arms for the world
  CollisionShape shape;  ///< in the body frame (world objects: in I)
  std::shared_ptr<fcl::CollisionGeometryd> geometry;  ///< FCL geometry (capsules along z, centred)
  Eigen::Isometry3d X_BodyGeometry = Eigen::Isometry3d::Identity();  ///< FCL geometry frame in the body frame
};

/// A checked pair of objects (first < second).
struct CollisionPair {
  int first = -1, second = -1;
  PairCategory category = PairCategory::ArmArm;
};

/// Immutable; share it across threads (each thread has its own CollisionData).
class CollisionModel {
 public:
  /// Builds the objects and the checked pairs. Throws srw::InputError (naming
  /// the robot file's field) for a body without geometry when required, and
  /// std::invalid_argument for unknown names in `options.allowed_pairs` or
  /// duplicate world object names.
  explicit CollisionModel(const Model& model, std::vector<WorldObject> world = {},
                          const CollisionModelOptions& options = {});

  /// The same objects (and FCL geometries) with more pairs allowed (e.g. a
  /// grasp's tool-handle contact). A CollisionData made for this model works
  /// with the derived one and vice versa.
  CollisionModel withAllowedPairs(const std::vector<std::pair<std::string, std::string>>& pairs) const;

  const Model& model() const;
  const std::vector<GeometryObject>& objects() const;
  const std::vector<CollisionPair>& pairs() const { return pairs_; }
  int groupCount() const;
  /// Object index by name ("arm1/link7", "target"); -1 when absent.
  int objectIndex(const std::string& name) const;
  /// Index into pairs() of the pair of two objects; -1 when not checked.
  int pairIndex(int object_a, int object_b) const;
  /// "arm1/link7 - target".
  std::string pairName(int pair) const;

  /// Pairs are stored by block: one block per group pair, all of one
  /// category; [begin, end) into pairs().
  struct Block {
    int group_a = 0, group_b = 0;
    PairCategory category = PairCategory::ArmArm;
    int begin = 0, end = 0;
  };
  const std::vector<Block>& blocks() const { return blocks_; }

  /// Motion bounds of one pair (see motion_check.hpp): along a path on which
  /// joint r turns by dtheta_r, the base translates by dp and turns by phi,
  /// the pair's distance changes by at most
  ///   sum_r |dtheta_r| w_r + base_rotation_weight * phi + base_translation * |dp|.
  struct MotionTerm {
    int joint = 0;
    double weight = 0.0;  ///< [m per rad]
  };
  struct PairMotionBound {
    int begin = 0, end = 0;  ///< into motionTerms()
    double base_rotation_weight = 0.0;  ///< [m per rad]; robot-world pairs only
    double base_translation = 0.0;      ///< 1 for robot-world pairs, 0 for robot-robot pairs
  };
  const std::vector<MotionTerm>& motionTerms() const { return motion_terms_; }
  const std::vector<PairMotionBound>& motionBounds() const { return motion_bounds_; }

  /// Identity of the object set, shared by models derived with
  /// withAllowedPairs; a CollisionData checks it.
  const void* objectSetId() const { return shared_.get(); }

 private:
  struct Shared;
  CollisionModel() = default;
  void buildPairs(const std::vector<std::pair<int, int>>& extra_allowed);
  std::vector<std::pair<int, int>> resolveAllowed(const std::vector<std::pair<std::string, std::string>>& pairs) const;

  std::shared_ptr<const Shared> shared_;
  std::vector<std::pair<int, int>> allowed_;  ///< object pairs allowed by options
  std::vector<CollisionPair> pairs_;
  std::vector<Block> blocks_;
  std::vector<int> pair_lookup_;  ///< objects x objects -> pair index or -1
  std::vector<MotionTerm> motion_terms_;
  std::vector<PairMotionBound> motion_bounds_;

  friend struct CollisionData;
};

/// An axis-aligned box in I; empty when min > max.
struct Aabb {
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());
};

/// Squared distance between two boxes (0 when they overlap or touch) [m^2].
double aabbGapSquared(const Aabb& x, const Aabb& y);

/// An object placed in I by the last update (all quantities in I).
struct PlacedShape {
  CollisionShape::Type type = CollisionShape::Type::Sphere;
  Capsule capsule;    ///< capsule, and sphere (a == b)
  Box box;
  Cylinder cylinder;
};

/// Per-thread workspace: one per thread, made from the model it serves.
struct CollisionData {
  explicit CollisionData(const CollisionModel& collision_model);
  ~CollisionData();
  CollisionData(CollisionData&&) noexcept;
  CollisionData& operator=(CollisionData&&) noexcept;

  Data kinematics;                   ///< forward kinematics of the last query
  VecX q;                            ///< configuration of the last update
  std::vector<PlacedShape> placed;   ///< per object
  std::vector<Aabb> aabb;            ///< per object
  std::vector<Aabb> group_aabb;      ///< per group
  /// FCL objects (one per object, sharing the model's geometries); their
  /// transforms are brought up to date only when an FCL routine needs them.
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> fcl_objects;
  std::vector<bool> fcl_transform_current;
  std::unique_ptr<fcl::DynamicAABBTreeCollisionManager<double>> fcl_manager;  ///< lazily, for the cross-check

  /// Distances of the base-world pairs (FCL's GJK, the slowest narrow
  /// phase: ~5 us) depend on the base pose only: kept per pair with the base
  /// pose (q[0..6]) they were computed at.
  struct BasePairCache {
    bool valid = false;
    Eigen::Matrix<double, 7, 1> base_pose;
    double distance = 0.0;
    Vec3 p_IA, p_IB, normal_I;
  };
  std::vector<BasePairCache> base_pair_cache;

  // Scratch for the queries.
  std::vector<double> scratch_lower_bound;
  std::vector<double> scratch_certified;
  std::vector<double> scratch_rate;

  const void* object_set_id = nullptr;
};

/// Forward kinematics at q (size model.nq) and the placement and bounding
/// boxes of every object. Every query calls it; call it directly before
/// reading CollisionData or calling pairDistance on the same q.
void updatePlacements(const CollisionModel& cm, CollisionData& cd, const ConstVectorRef& q);

/// Places the objects of one body at the pose X_IL instead of where the last
/// update put them (for a question about a body pose no configuration has
/// yet, such as a tool on its grasp frame); pairDistance then reads it. The
/// next query's update undoes it.
void placeBody(const CollisionModel& cm, CollisionData& cd, int body, const Eigen::Isometry3d& X_IL);

/// Brings the FCL object of `object` to the current placement.
void updateFclObject(const CollisionModel& cm, CollisionData& cd, int object);

}  // namespace srw
