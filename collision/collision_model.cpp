#include "collision/collision_model.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>
#include <tuple>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

#include "core/input_bounds.hpp"
#include "core/input_error.hpp"
#include "core/kinematics.hpp"

namespace srw {

struct CollisionModel::Shared {
  Model model;
  std::vector<GeometryObject> objects;
  int group_count = 0;
  // FCL's CollisionObject constructor writes the (shared) geometry's local
  // bounding box; serialise it so that workspaces can be made concurrently.
  mutable std::mutex fcl_construction;
};

const char* pairCategoryName(PairCategory category) {
  switch (category) {
    case PairCategory::ArmArm: return "arm-arm";
    case PairCategory::ArmSelf: return "arm-self";
    case PairCategory::ArmBase: return "arm-base";
    case PairCategory::ArmWorld: return "arm-world";
    case PairCategory::BaseWorld: return "base-world";
  }
  return "?";
}

namespace {

using Type = CollisionShape::Type;

Mat3 rotationFromZ(const Vec3& axis) {
  return Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), axis).toRotationMatrix();
}

// The FCL geometry of a shape and the geometry's frame in the shape's body
// frame (FCL's capsules and cylinders lie along their z axis, centred).
void makeFclGeometry(GeometryObject& object) {
  const CollisionShape& s = object.shape;
  // The loaders bound every size; this guards shapes built in code. FCL's GJK
  // segfaults on a box of 1e200 m and throws "degenerate triangle" at 1e150:
  // nothing beyond the workbench's limit reaches it.
  // (A capsule's segment runs between two points each within kMaxBodyOffset.)
  const double largest = std::max({s.radius, s.length, s.size.cwiseAbs().maxCoeff(),
                                   (s.to - s.from).norm() * bounds::kMaxGeometrySize / (4 * bounds::kMaxBodyOffset)});
  if (!(largest <= bounds::kMaxGeometrySize))
    throw std::invalid_argument("shape of '" + object.name + "': a dimension of " + std::to_string(largest) +
                                " m exceeds the limit of collision checking, " +
                                std::to_string(bounds::kMaxGeometrySize) + " m (core/input_bounds.hpp)");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  switch (s.type) {
    case Type::Capsule: {
      const Vec3 d = s.to - s.from;
      X.translation() = 0.5 * (s.from + s.to);
      if (d.norm() > 0.0) {
        X.linear() = rotationFromZ(d);
        object.geometry = std::make_shared<fcl::Capsuled>(s.radius, d.norm());
      } else {
        object.geometry = std::make_shared<fcl::Sphered>(s.radius);
      }
      break;
    }
    case Type::Cylinder:
      X.translation() = s.center;
      X.linear() = rotationFromZ(s.axis);
      object.geometry = std::make_shared<fcl::Cylinderd>(s.radius, s.length);
      break;
    case Type::Box:
      X.translation() = s.center;
      X.linear() = s.R_BodyShape;
      object.geometry = std::make_shared<fcl::Boxd>(s.size);
      break;
    case Type::Sphere:
      X.translation() = s.center;
      object.geometry = std::make_shared<fcl::Sphered>(s.radius);
      break;
  }
  object.geometry->computeLocalAABB();
  object.X_BodyGeometry = X;
}

void checkWorldShape(const WorldObject& w) {
  const CollisionShape& s = w.shape;
  auto bad = [&](const std::string& what) {
    throw std::invalid_argument("world object '" + w.name + "': " + what);
  };
  if (w.name.empty()) bad("needs a name");
  const bool radius_needed = s.type != Type::Box;
  if (radius_needed && !(s.radius > 0.0 && std::isfinite(s.radius))) bad("radius must be positive");
  if (s.type == Type::Cylinder && !(s.length > 0.0 && std::isfinite(s.length))) bad("length must be positive");
  if (s.type == Type::Box && !(s.size.minCoeff() > 0.0 && s.size.allFinite())) bad("box sizes must be positive");
  if (s.type == Type::Cylinder && std::abs(s.axis.norm() - 1.0) > 1e-9) bad("cylinder axis must be a unit vector");
}

// Largest distance of the shape's points from the body frame origin [m].
double extentFromOrigin(const CollisionShape& s) {
  switch (s.type) {
    case Type::Capsule: return std::max(s.from.norm(), s.to.norm()) + s.radius;
    case Type::Sphere: return s.center.norm() + s.radius;
    case Type::Cylinder: return s.center.norm() + std::hypot(0.5 * s.length, s.radius);
    case Type::Box: return s.center.norm() + 0.5 * s.size.norm();
  }
  return 0.0;
}

// Largest distance of the shape's points from the line through the body
// frame origin along the unit `axis` (distance to a line is convex, so a
// segment's largest is at an endpoint) [m].
double extentFromAxis(const CollisionShape& s, const Vec3& axis) {
  auto off_axis = [&](const Vec3& p) { return axis.cross(p).norm(); };
  switch (s.type) {
    case Type::Capsule: return std::max(off_axis(s.from), off_axis(s.to)) + s.radius;
    case Type::Sphere: return off_axis(s.center) + s.radius;
    case Type::Cylinder: return off_axis(s.center) + std::hypot(0.5 * s.length, s.radius);
    case Type::Box: return off_axis(s.center) + 0.5 * s.size.norm();
  }
  return 0.0;
}

// Bodies from `body` up to the base, the base excluded.
std::vector<int> pathToBase(const Model& model, int body) {
  std::vector<int> path;
  for (int k = body; k > 0; k = model.bodies[k].parent) path.push_back(k);
  return path;
}

}  // namespace

CollisionModel::CollisionModel(const Model& model, std::vector<WorldObject> world,
                               const CollisionModelOptions& options) {
  auto shared = std::make_shared<Shared>();
  shared->model = model;
  const int arm_count = static_cast<int>(model.arms.size());
  shared->group_count = arm_count + 2;
  for (std::size_t k = 0; k < model.bodies.size(); ++k) {
    const Body& body = model.bodies[k];
    if (body.collision.empty() && options.require_geometry_on_every_body) {
      std::string field = "base.collision";
      if (body.arm >= 0) {
        const Arm& arm = model.arms[body.arm];
        const auto position = std::find(arm.bodies.begin(), arm.bodies.end(), static_cast<int>(k)) - arm.bodies.begin();
        field = "arms[" + std::to_string(body.arm) + "].links[" + std::to_string(position) + "].collision";
      }
      throw InputError(model.source, field,
                       "missing: body '" + body.name + "' has no collision geometry (the collision checker needs "
                       "at least one shape per body)");
    }
    for (std::size_t s = 0; s < body.collision.size(); ++s) {
      GeometryObject object;
      object.name = s == 0 ? body.name : body.name + "#" + std::to_string(s + 1);
      object.body = static_cast<int>(k);
      object.arm = body.arm;
      object.group = body.arm + 1;
      object.shape = body.collision[s];
      makeFclGeometry(object);
      shared->objects.push_back(std::move(object));
    }
  }
  for (WorldObject& w : world) {
    checkWorldShape(w);
    for (const GeometryObject& existing : shared->objects)
      if (existing.name == w.name) throw std::invalid_argument("world object name '" + w.name + "' is already used");
    GeometryObject object;
    object.name = w.name;
    object.group = arm_count + 1;
    object.shape = w.shape;
    makeFclGeometry(object);
    shared->objects.push_back(std::move(object));
  }
  shared_ = std::move(shared);
  allowed_ = resolveAllowed(options.allowed_pairs);
  buildPairs(allowed_);
}

CollisionModel CollisionModel::withAllowedPairs(const std::vector<std::pair<std::string, std::string>>& pairs) const {
  CollisionModel derived;
  derived.shared_ = shared_;
  derived.allowed_ = allowed_;
  for (const auto& pair : resolveAllowed(pairs)) derived.allowed_.push_back(pair);
  derived.buildPairs(derived.allowed_);
  return derived;
}

std::vector<std::pair<int, int>> CollisionModel::resolveAllowed(
    const std::vector<std::pair<std::string, std::string>>& pairs) const {
  // A name matches an object by its own name or by its body's name.
  auto matching = [&](const std::string& name) {
    std::vector<int> indices;
    for (std::size_t i = 0; i < objects().size(); ++i) {
      const GeometryObject& o = objects()[i];
      if (o.name == name || (o.body >= 0 && model().bodies[o.body].name == name)) indices.push_back(static_cast<int>(i));
    }
    if (indices.empty()) throw std::invalid_argument("allowed pair: no collision object or body named '" + name + "'");
    return indices;
  };
  std::vector<std::pair<int, int>> resolved;
  for (const auto& [first, second] : pairs)
    for (int a : matching(first))
      for (int b : matching(second)) resolved.emplace_back(std::min(a, b), std::max(a, b));
  return resolved;
}

void CollisionModel::buildPairs(const std::vector<std::pair<int, int>>& extra_allowed) {
  const Model& m = model();
  const auto& objs = objects();
  const int n = static_cast<int>(objs.size());
  auto allowedByArm = [&](const GeometryObject& A, const GeometryObject& B) {
    const Arm& arm = m.arms[A.arm];
    const std::string& name_a = m.bodies[A.body].name;
    const std::string& name_b = m.bodies[B.body].name;
    for (const auto& [first, second] : arm.allowed_collisions) {
      const std::string full_first = arm.name + "/" + first, full_second = arm.name + "/" + second;
      if ((full_first == name_a && full_second == name_b) || (full_first == name_b && full_second == name_a))
        return true;
    }
    return false;
  };

  struct Candidate {
    CollisionPair pair;
    int group_a, group_b;
  };
  std::vector<Candidate> candidates;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const GeometryObject& A = objs[i];
      const GeometryObject& B = objs[j];
      if (A.body < 0 && B.body < 0) continue;  // world objects do not move
      if (A.body == B.body) continue;           // shapes of one body
      if (std::find(extra_allowed.begin(), extra_allowed.end(), std::make_pair(i, j)) != extra_allowed.end()) continue;
      PairCategory category;
      if (A.body >= 0 && B.body >= 0) {
        if (m.bodies[A.body].parent == B.body || m.bodies[B.body].parent == A.body) continue;  // share a joint
        if (A.arm < 0 || B.arm < 0) {
          category = PairCategory::ArmBase;
        } else if (A.arm == B.arm) {
          if (allowedByArm(A, B)) continue;
          category = PairCategory::ArmSelf;
        } else {
          category = PairCategory::ArmArm;
        }
      } else {
        const GeometryObject& robot = A.body >= 0 ? A : B;
        category = robot.arm < 0 ? PairCategory::BaseWorld : PairCategory::ArmWorld;
      }
      candidates.push_back({{i, j, category}, std::min(A.group, B.group), std::max(A.group, B.group)});
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return std::make_tuple(static_cast<int>(x.pair.category), x.group_a, x.group_b) <
           std::make_tuple(static_cast<int>(y.pair.category), y.group_a, y.group_b);
  });
  pairs_.clear();
  blocks_.clear();
  for (const Candidate& c : candidates) {
    if (blocks_.empty() || blocks_.back().group_a != c.group_a || blocks_.back().group_b != c.group_b ||
        blocks_.back().category != c.pair.category) {
      const int index = static_cast<int>(pairs_.size());
      blocks_.push_back({c.group_a, c.group_b, c.pair.category, index, index});
    }
    pairs_.push_back(c.pair);
    blocks_.back().end = static_cast<int>(pairs_.size());
  }
  pair_lookup_.assign(static_cast<std::size_t>(n) * n, -1);
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    pair_lookup_[pairs_[p].first * n + pairs_[p].second] = static_cast<int>(p);
    pair_lookup_[pairs_[p].second * n + pairs_[p].first] = static_cast<int>(p);
  }

  // Motion bounds. A point p of the object on body k moves, per unit change
  // of the angle of joint r (on body j, an ancestor of k or k itself), at
  // |a_r x (p - o_r)|, bounded without reference to the configuration by:
  //   j == k: the shape's largest distance from its own joint axis;
  //   j != k: |a_r x r_{j,c}| + sum of the joint offsets further down to k
  //           + the shape's largest distance from k's origin,
  // with c the child of j towards k (its offset r_{j,c} is fixed in j).
  // Two robot objects move relative to each other only through the joints
  // below their deepest common ancestor; a robot object moves relative to the
  // world also through every joint of its path and the base's motion.
  auto jointWeight = [&](int joint_body, const GeometryObject& object) {
    const int k = object.body;
    const Body& j = m.bodies[joint_body];
    if (joint_body == k) return extentFromAxis(object.shape, j.axis_L);
    double sum = extentFromOrigin(object.shape);
    int child = k;
    for (int b = k; b != joint_body; b = m.bodies[b].parent) {
      if (m.bodies[b].parent == joint_body) {
        child = b;
      } else {
        sum += m.bodies[b].p_PJ.norm();
      }
    }
    return sum + j.axis_L.cross(m.bodies[child].p_PJ).norm();
  };
  auto baseWeight = [&](const GeometryObject& object) {
    double sum = extentFromOrigin(object.shape);
    for (int b = object.body; b > 0; b = m.bodies[b].parent) sum += m.bodies[b].p_PJ.norm();
    return sum;
  };
  motion_terms_.clear();
  motion_bounds_.clear();
  for (const CollisionPair& pair : pairs_) {
    const GeometryObject& A = objs[pair.first];
    const GeometryObject& B = objs[pair.second];
    PairMotionBound bound;
    bound.begin = static_cast<int>(motion_terms_.size());
    auto addPath = [&](const GeometryObject& object, int stop_at) {
      for (int b = object.body; b > 0 && b != stop_at; b = m.bodies[b].parent)
        motion_terms_.push_back({m.bodies[b].joint, jointWeight(b, object)});
    };
    if (A.body >= 0 && B.body >= 0) {
      const std::vector<int> path_a = pathToBase(m, A.body), path_b = pathToBase(m, B.body);
      int common = 0;
      for (int b : path_a)
        if (std::find(path_b.begin(), path_b.end(), b) != path_b.end()) {
          common = b;
          break;
        }
      addPath(A, common);
      addPath(B, common);
    } else {
      const GeometryObject& robot = A.body >= 0 ? A : B;
      addPath(robot, 0);
      bound.base_rotation_weight = baseWeight(robot);
      bound.base_translation = 1.0;
    }
    bound.end = static_cast<int>(motion_terms_.size());
    motion_bounds_.push_back(bound);
  }
}

const Model& CollisionModel::model() const { return shared_->model; }
const std::vector<GeometryObject>& CollisionModel::objects() const { return shared_->objects; }
int CollisionModel::groupCount() const { return shared_->group_count; }

int CollisionModel::objectIndex(const std::string& name) const {
  for (std::size_t i = 0; i < objects().size(); ++i)
    if (objects()[i].name == name) return static_cast<int>(i);
  return -1;
}

int CollisionModel::pairIndex(int object_a, int object_b) const {
  const int n = static_cast<int>(objects().size());
  if (object_a < 0 || object_b < 0 || object_a >= n || object_b >= n) return -1;
  return pair_lookup_[object_a * n + object_b];
}

std::string CollisionModel::pairName(int pair) const {
  if (pair < 0 || pair >= static_cast<int>(pairs_.size())) return "(none)";
  return objects()[pairs_[pair].first].name + " - " + objects()[pairs_[pair].second].name;
}

namespace {

Aabb aabbOf(const PlacedShape& p) {
  Aabb box;
  switch (p.type) {
    case Type::Capsule:
    case Type::Sphere: {
      const Vec3 r = Vec3::Constant(p.capsule.radius);
      box.min = p.capsule.a.cwiseMin(p.capsule.b) - r;
      box.max = p.capsule.a.cwiseMax(p.capsule.b) + r;
      break;
    }
    case Type::Box: {
      const Vec3 extent = p.box.R.cwiseAbs() * p.box.half_size;
      box.min = p.box.center - extent;
      box.max = p.box.center + extent;
      break;
    }
    case Type::Cylinder: {
      const Vec3& a = p.cylinder.axis;
      Vec3 extent;
      for (int i = 0; i < 3; ++i)
        extent[i] = p.cylinder.half_length * std::abs(a[i]) +
                    p.cylinder.radius * std::sqrt(std::max(0.0, 1.0 - a[i] * a[i]));
      box.min = p.cylinder.center - extent;
      box.max = p.cylinder.center + extent;
      break;
    }
  }
  return box;
}

void place(const CollisionShape& s, const Mat3& R, const Vec3& p, PlacedShape& out) {
  out.type = s.type;
  switch (s.type) {
    case Type::Capsule:
      out.capsule.a = p + R * s.from;
      out.capsule.b = p + R * s.to;
      out.capsule.radius = s.radius;
      break;
    case Type::Sphere:
      out.capsule.a = p + R * s.center;
      out.capsule.b = out.capsule.a;
      out.capsule.radius = s.radius;
      break;
    case Type::Box:
      out.box.center = p + R * s.center;
      out.box.R = R * s.R_BodyShape;
      out.box.half_size = 0.5 * s.size;
      break;
    case Type::Cylinder:
      out.cylinder.center = p + R * s.center;
      out.cylinder.axis = R * s.axis;
      out.cylinder.half_length = 0.5 * s.length;
      out.cylinder.radius = s.radius;
      break;
  }
}

}  // namespace

CollisionData::CollisionData(const CollisionModel& cm)
    : kinematics(cm.model()), q(neutralConfiguration(cm.model())), object_set_id(cm.objectSetId()) {
  const auto& objs = cm.objects();
  placed.resize(objs.size());
  aabb.resize(objs.size());
  group_aabb.resize(cm.groupCount());
  fcl_transform_current.assign(objs.size(), false);
  {
    std::lock_guard<std::mutex> lock(cm.shared_->fcl_construction);
    for (const GeometryObject& o : objs) fcl_objects.push_back(std::make_unique<fcl::CollisionObjectd>(o.geometry));
  }
  for (std::size_t i = 0; i < objs.size(); ++i) fcl_objects[i]->setUserData(reinterpret_cast<void*>(i));
  // World objects never move: place them once.
  const int world_group = cm.groupCount() - 1;
  for (std::size_t i = 0; i < objs.size(); ++i) {
    if (objs[i].body >= 0) continue;
    place(objs[i].shape, Mat3::Identity(), Vec3::Zero(), placed[i]);
    aabb[i] = aabbOf(placed[i]);
    group_aabb[world_group].min = group_aabb[world_group].min.cwiseMin(aabb[i].min);
    group_aabb[world_group].max = group_aabb[world_group].max.cwiseMax(aabb[i].max);
    fcl_objects[i]->setTransform(objs[i].X_BodyGeometry);
    fcl_objects[i]->computeAABB();
    fcl_transform_current[i] = true;
  }
  base_pair_cache.resize(cm.pairs().size());
  scratch_certified.resize(cm.pairs().size());
  scratch_rate.resize(cm.pairs().size());
}

CollisionData::~CollisionData() = default;
CollisionData::CollisionData(CollisionData&&) noexcept = default;
CollisionData& CollisionData::operator=(CollisionData&&) noexcept = default;

void updatePlacements(const CollisionModel& cm, CollisionData& cd, const ConstVectorRef& q) {
  if (cd.object_set_id != cm.objectSetId())
    throw std::invalid_argument("CollisionData was made for another CollisionModel");
  const Model& model = cm.model();
  if (q.size() != model.nq)
    throw std::invalid_argument("collision query: configuration has size " + std::to_string(q.size()) +
                                ", expected nq = " + std::to_string(model.nq));
  cd.q = q;
  forwardKinematics(model, cd.kinematics, q);
  const auto& objs = cm.objects();
  const int world_group = cm.groupCount() - 1;
  for (int g = 0; g < world_group; ++g) cd.group_aabb[g] = Aabb();
  for (std::size_t i = 0; i < objs.size(); ++i) {
    const GeometryObject& o = objs[i];
    if (o.body < 0) continue;
    place(o.shape, cd.kinematics.R_IL[o.body], cd.kinematics.p_IL[o.body], cd.placed[i]);
    cd.aabb[i] = aabbOf(cd.placed[i]);
    Aabb& group = cd.group_aabb[o.group];
    group.min = group.min.cwiseMin(cd.aabb[i].min);
    group.max = group.max.cwiseMax(cd.aabb[i].max);
    cd.fcl_transform_current[i] = false;
  }
}

void placeBody(const CollisionModel& cm, CollisionData& cd, int body, const Eigen::Isometry3d& X_IL) {
  if (cd.object_set_id != cm.objectSetId())
    throw std::invalid_argument("CollisionData was made for another CollisionModel");
  if (body < 0 || body >= static_cast<int>(cm.model().bodies.size()))
    throw std::invalid_argument("placeBody: no body " + std::to_string(body));
  cd.kinematics.R_IL[body] = X_IL.linear();
  cd.kinematics.p_IL[body] = X_IL.translation();
  if (body == 0)  // the base-world cache is keyed on the configuration's base pose
    for (auto& cache : cd.base_pair_cache) cache.valid = false;
  const auto& objs = cm.objects();
  for (std::size_t i = 0; i < objs.size(); ++i) {
    if (objs[i].body != body) continue;
    place(objs[i].shape, X_IL.linear(), X_IL.translation(), cd.placed[i]);
    cd.aabb[i] = aabbOf(cd.placed[i]);
    cd.fcl_transform_current[i] = false;
  }
}

void updateFclObject(const CollisionModel& cm, CollisionData& cd, int object) {
  if (cd.fcl_transform_current[object]) return;
  const GeometryObject& o = cm.objects()[object];
  Eigen::Isometry3d X_IL = Eigen::Isometry3d::Identity();  // world objects: the body is I
  if (o.body >= 0) {
    X_IL.linear() = cd.kinematics.R_IL[o.body];
    X_IL.translation() = cd.kinematics.p_IL[o.body];
  }
  cd.fcl_objects[object]->setTransform(X_IL * o.X_BodyGeometry);
  cd.fcl_objects[object]->computeAABB();
  cd.fcl_transform_current[object] = true;
}

}  // namespace srw
