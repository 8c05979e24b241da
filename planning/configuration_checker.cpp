#include "planning/configuration_checker.hpp"

#include <limits>

namespace srw {

CollisionChecker::CollisionChecker(const CollisionModel& collision_model, const Mat3& R_IB, const Vec3& c_I,
                                   double margin, double resolution)
    : cm_(collision_model), cd_(collision_model), base_(collision_model.model()), R_IB_(R_IB), c_I_(c_I) {
  options_.margin = margin;
  options_.resolution = resolution;
}

VecX CollisionChecker::configuration(const VecX& joints) {
  return configurationWithCenterOfMass(cm_.model(), base_, R_IB_, c_I_, joints);
}

bool CollisionChecker::isValid(const VecX& joints) {
  ++validity_checks;
  return isClearAbove(cm_, cd_, configuration(joints), options_.margin);
}

bool CollisionChecker::isMotionValid(const VecX& from, const VecX& to) {
  ++motion_checks;
  // The motion check interpolates the base position linearly between the
  // two ends; the centre-of-mass relation bends it by a second-order amount
  // (the base moves ~2 % of the arms' motion), well inside the resolution.
  const MotionCheckResult result = checkMotion(cm_, cd_, configuration(from), configuration(to), options_);
  return result.status == MotionStatus::Free;
}

namespace {

// Whether a checked pair is one that clearance(joints, arm, other_arms) looks at.
bool selected(const CollisionModel& cm, const CollisionPair& pair, int arm, bool other_arms) {
  const int arm_a = cm.objects()[pair.first].arm, arm_b = cm.objects()[pair.second].arm;
  if (arm >= 0 && arm_a != arm && arm_b != arm) return false;
  return other_arms || arm_a < 0 || arm_b < 0 || arm_a == arm_b;
}

}  // namespace

PairDistance CollisionChecker::closest(const VecX& joints, int arm, bool other_arms) {
  const VecX q = configuration(joints);
  updatePlacements(cm_, cd_, q);
  PairDistance best;
  const auto& pairs = cm_.pairs();
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    if (!selected(cm_, pairs[p], arm, other_arms)) continue;
    const double gap_squared = aabbGapSquared(cd_.aabb[pairs[p].first], cd_.aabb[pairs[p].second]);
    if (gap_squared > 0.0 && best.distance > 0.0 && gap_squared >= best.distance * best.distance) continue;
    const PairDistance d = pairDistance(cm_, cd_, static_cast<int>(p));
    if (d.distance < best.distance) best = d;
  }
  return best;
}

double CollisionChecker::clearance(const VecX& joints, int arm, bool other_arms) {
  if (arm < 0 && other_arms) {
    ClearanceOptions options;
    options.per_category = false;
    return srw::clearance(cm_, cd_, configuration(joints), options).minimum.distance;
  }
  return closest(joints, arm, other_arms).distance;
}

std::string CollisionChecker::closestPair(const VecX& joints, int arm, bool other_arms) {
  const PairDistance d = closest(joints, arm, other_arms);
  if (d.pair < 0) return "(no pair)";
  return cm_.pairName(d.pair) + " at " + std::to_string(d.distance) + " m";
}

bool CollisionChecker::armsClear(const VecX& joints, int arm_a, int arm_b) {
  updatePlacements(cm_, cd_, configuration(joints));
  const double margin_squared = options_.margin * options_.margin;
  for (const CollisionModel::Block& block : cm_.blocks()) {
    const bool between = (block.group_a == 1 + arm_a && block.group_b == 1 + arm_b) ||
                         (block.group_a == 1 + arm_b && block.group_b == 1 + arm_a);
    if (!between) continue;
    if (aabbGapSquared(cd_.group_aabb[block.group_a], cd_.group_aabb[block.group_b]) > margin_squared) return true;
    for (int p = block.begin; p < block.end; ++p) {
      const CollisionPair& pair = cm_.pairs()[p];
      if (aabbGapSquared(cd_.aabb[pair.first], cd_.aabb[pair.second]) > margin_squared) continue;
      if (pairDistance(cm_, cd_, p).distance < options_.margin) return false;
    }
  }
  return true;
}

std::unique_ptr<ConfigurationChecker> CollisionChecker::clone() const {
  return std::make_unique<CollisionChecker>(cm_, R_IB_, c_I_, options_.margin, options_.resolution);
}

}  // namespace srw
