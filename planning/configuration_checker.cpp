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

double CollisionChecker::clearance(const VecX& joints, int arm, bool other_arms) {
  const VecX q = configuration(joints);
  if (arm < 0) {
    ClearanceOptions options;
    options.per_category = false;
    return srw::clearance(cm_, cd_, q, options).minimum.distance;
  }
  updatePlacements(cm_, cd_, q);
  double best = std::numeric_limits<double>::infinity();
  const auto& objects = cm_.objects();
  const auto& pairs = cm_.pairs();
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const int arm_a = objects[pairs[p].first].arm, arm_b = objects[pairs[p].second].arm;
    if (arm_a != arm && arm_b != arm) continue;
    if (!other_arms && arm_a >= 0 && arm_b >= 0 && arm_a != arm_b) continue;
    const double gap_squared = aabbGapSquared(cd_.aabb[pairs[p].first], cd_.aabb[pairs[p].second]);
    if (gap_squared > 0.0 && best > 0.0 && gap_squared >= best * best) continue;
    best = std::min(best, pairDistance(cm_, cd_, static_cast<int>(p)).distance);
  }
  return best;
}

std::unique_ptr<ConfigurationChecker> CollisionChecker::clone() const {
  return std::make_unique<CollisionChecker>(cm_, R_IB_, c_I_, options_.margin, options_.resolution);
}

}  // namespace srw
