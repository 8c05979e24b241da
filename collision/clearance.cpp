#include "collision/clearance.hpp"

#include <cmath>
#include <stdexcept>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

namespace srw {
namespace {

using Type = CollisionShape::Type;

bool isRound(Type type) { return type == Type::Capsule || type == Type::Sphere; }

ShapeDistance roundTo(const Capsule& round, const PlacedShape& other) {
  switch (other.type) {
    case Type::Capsule:
    case Type::Sphere: return capsuleCapsuleDistance(round, other.capsule);
    case Type::Box: return capsuleBoxDistance(round, other.box);
    case Type::Cylinder: return capsuleCylinderDistance(round, other.cylinder);
  }
  return {};
}

// Pruning rule of the distance queries: a pair whose bounding boxes are
// `gap_squared` apart cannot have a distance below `best`. Overlapping boxes
// prove nothing (the pair may even penetrate).
bool cannotImprove(double gap_squared, double best) {
  if (!(gap_squared > 0.0)) return false;
  if (best <= 0.0) return true;
  return gap_squared >= best * best;
}

}  // namespace

double aabbGapSquared(const Aabb& x, const Aabb& y) {
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double gap = std::max({x.min[i] - y.max[i], y.min[i] - x.max[i], 0.0});
    sum += gap * gap;
  }
  return sum;
}

PairDistance pairDistance(const CollisionModel& cm, CollisionData& cd, int pair_index) {
  const CollisionPair& pair = cm.pairs().at(pair_index);
  const PlacedShape& A = cd.placed[pair.first];
  const PlacedShape& B = cd.placed[pair.second];
  PairDistance out;
  out.pair = pair_index;
  if (isRound(A.type) || isRound(B.type)) {
    const bool swapped = !isRound(A.type);
    const ShapeDistance d = swapped ? roundTo(B.capsule, A) : roundTo(A.capsule, B);
    out.distance = d.distance;
    out.p_IA = swapped ? d.p_B : d.p_A;
    out.p_IB = swapped ? d.p_A : d.p_B;
    out.normal_I = swapped ? Vec3(-d.normal) : d.normal;
    return out;
  }
  // No capsule or sphere (box-box, box-cylinder, cylinder-cylinder): FCL's
  // GJK/EPA (libccd), accurate to about 1e-3 m (geometry.hpp). A base-world
  // pair does not change while the base stays where it was.
  CollisionData::BasePairCache* cache = nullptr;
  if (pair.category == PairCategory::BaseWorld && pair_index < static_cast<int>(cd.base_pair_cache.size())) {
    cache = &cd.base_pair_cache[pair_index];
    if (cache->valid && cache->base_pose == cd.q.head<7>()) {
      out.distance = cache->distance;
      out.p_IA = cache->p_IA;
      out.p_IB = cache->p_IB;
      out.normal_I = cache->normal_I;
      return out;
    }
  }
  updateFclObject(cm, cd, pair.first);
  updateFclObject(cm, cd, pair.second);
  fcl::DistanceRequestd request(/*enable_nearest_points=*/true, /*enable_signed_distance=*/true);
  fcl::DistanceResultd result;
  result.clear();
  fcl::distance(cd.fcl_objects[pair.first].get(), cd.fcl_objects[pair.second].get(), request, result);
  out.distance = result.min_distance;
  out.p_IA = result.nearest_points[0];
  out.p_IB = result.nearest_points[1];
  const Vec3 gap = out.p_IB - out.p_IA;
  if (gap.norm() > 1e-12) {
    out.normal_I = (out.distance >= 0.0 ? 1.0 : -1.0) * gap.normalized();
  } else {
    const Vec3 centres = cd.fcl_objects[pair.second]->getTranslation() - cd.fcl_objects[pair.first]->getTranslation();
    out.normal_I = centres.norm() > 0.0 ? Vec3(centres.normalized()) : Vec3::UnitX();
  }
  if (cache) *cache = {true, cd.q.head<7>(), out.distance, out.p_IA, out.p_IB, out.normal_I};
  return out;
}

bool inCollision(const CollisionModel& cm, CollisionData& cd, const ConstVectorRef& q) {
  updatePlacements(cm, cd, q);
  const auto& pairs = cm.pairs();
  for (const CollisionModel::Block& block : cm.blocks()) {
    if (block.group_a != block.group_b &&
        aabbGapSquared(cd.group_aabb[block.group_a], cd.group_aabb[block.group_b]) > 0.0)
      continue;
    for (int p = block.begin; p < block.end; ++p) {
      if (aabbGapSquared(cd.aabb[pairs[p].first], cd.aabb[pairs[p].second]) > 0.0) continue;
      if (pairDistance(cm, cd, p).distance < 0.0) return true;
    }
  }
  return false;
}

bool isClearAbove(const CollisionModel& cm, CollisionData& cd, const ConstVectorRef& q, double margin) {
  if (!(margin >= 0.0) || !std::isfinite(margin))
    throw std::invalid_argument("isClearAbove: the margin must be finite and >= 0");
  updatePlacements(cm, cd, q);
  const double margin_squared = margin * margin;
  auto farEnough = [&](double gap_squared) { return gap_squared > 0.0 && gap_squared >= margin_squared; };
  const auto& pairs = cm.pairs();
  for (const CollisionModel::Block& block : cm.blocks()) {
    if (block.group_a != block.group_b &&
        farEnough(aabbGapSquared(cd.group_aabb[block.group_a], cd.group_aabb[block.group_b])))
      continue;
    for (int p = block.begin; p < block.end; ++p) {
      if (farEnough(aabbGapSquared(cd.aabb[pairs[p].first], cd.aabb[pairs[p].second]))) continue;
      if (pairDistance(cm, cd, p).distance < margin) return false;
    }
  }
  return true;
}

ClearanceResult clearance(const CollisionModel& cm, CollisionData& cd, const ConstVectorRef& q,
                          const ClearanceOptions& options) {
  updatePlacements(cm, cd, q);
  ClearanceResult result;
  const auto& pairs = cm.pairs();
  std::vector<double>& gaps = cd.scratch_lower_bound;
  for (const CollisionModel::Block& block : cm.blocks()) {
    const int c = static_cast<int>(block.category);
    PairDistance& best = options.per_category ? result.by_category[c] : result.minimum;
    if (block.group_a != block.group_b &&
        cannotImprove(aabbGapSquared(cd.group_aabb[block.group_a], cd.group_aabb[block.group_b]), best.distance))
      continue;
    // Evaluate the pair whose boxes are closest first: its distance then
    // prunes most of the block.
    gaps.resize(block.end - block.begin);
    int closest = block.begin;
    for (int p = block.begin; p < block.end; ++p) {
      gaps[p - block.begin] = aabbGapSquared(cd.aabb[pairs[p].first], cd.aabb[pairs[p].second]);
      if (gaps[p - block.begin] < gaps[closest - block.begin]) closest = p;
    }
    auto evaluate = [&](int p) {
      if (cannotImprove(gaps[p - block.begin], best.distance)) return;
      const PairDistance d = pairDistance(cm, cd, p);
      ++result.pairs_evaluated;
      if (d.distance < best.distance) best = d;
      if (d.distance < result.minimum.distance) result.minimum = d;
    };
    evaluate(closest);
    for (int p = block.begin; p < block.end; ++p)
      if (p != closest) evaluate(p);
  }
  return result;
}

VecX distanceGradient(const CollisionModel& cm, const CollisionData& cd, const PairDistance& pd) {
  const Model& model = cm.model();
  VecX g = VecX::Zero(model.nv);
  if (pd.pair < 0) return g;
  const CollisionPair& pair = cm.pairs().at(pd.pair);
  const Data& data = cd.kinematics;
  // n . (S_lin + S_ang x r) = n . S_lin + S_ang . (r x n), column by column.
  auto accumulate = [&](int body, const Vec3& p_I, double sign) {
    if (body < 0) return;
    const Vec3 n = sign * pd.normal_I;
    const Vec3 r_cross_n = (p_I - data.p_IL[0]).cross(n);
    auto add = [&](int c) { g[c] += n.dot(data.S.col(c).head<3>()) + data.S.col(c).tail<3>().dot(r_cross_n); };
    for (int c = 0; c < 6; ++c) add(c);
    for (int b = body; b > 0; b = model.bodies[b].parent) add(6 + model.bodies[b].joint);
  };
  accumulate(cm.objects()[pair.second].body, pd.p_IB, 1.0);
  accumulate(cm.objects()[pair.first].body, pd.p_IA, -1.0);
  return g;
}

namespace {

struct FclContext {
  const CollisionModel* cm = nullptr;
  bool collision = false;
};

bool fclCollisionCallback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
  auto* context = static_cast<FclContext*>(data);
  const int a = static_cast<int>(reinterpret_cast<std::size_t>(o1->getUserData()));
  const int b = static_cast<int>(reinterpret_cast<std::size_t>(o2->getUserData()));
  if (context->cm->pairIndex(a, b) < 0) return false;
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(o1, o2, request, result);
  if (result.isCollision()) context->collision = true;
  return context->collision;  // true stops the traversal
}

}  // namespace

bool inCollisionFclBroadphase(const CollisionModel& cm, CollisionData& cd, const ConstVectorRef& q) {
  updatePlacements(cm, cd, q);
  for (std::size_t i = 0; i < cm.objects().size(); ++i) updateFclObject(cm, cd, static_cast<int>(i));
  if (!cd.fcl_manager) {
    cd.fcl_manager = std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>();
    std::vector<fcl::CollisionObjectd*> objects;
    for (auto& o : cd.fcl_objects) objects.push_back(o.get());
    cd.fcl_manager->registerObjects(objects);
    cd.fcl_manager->setup();
  } else {
    cd.fcl_manager->update();
  }
  FclContext context;
  context.cm = &cm;
  cd.fcl_manager->collide(&context, fclCollisionCallback);
  return context.collision;
}

}  // namespace srw
