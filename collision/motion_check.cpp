#include "collision/motion_check.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace srw {
namespace {

Eigen::Quaterniond baseQuaternion(const ConstVectorRef& q) {
  Eigen::Quaterniond quat(q[3], q[4], q[5], q[6]);
  if (!(quat.norm() > 0.0)) throw std::invalid_argument("motion check: zero or NaN base quaternion");
  return quat.normalized();
}

void checkSizes(const Model& model, const ConstVectorRef& q_from, const ConstVectorRef& q_to) {
  if (q_from.size() != model.nq || q_to.size() != model.nq)
    throw std::invalid_argument("motion check: configurations must have size nq = " + std::to_string(model.nq));
}

}  // namespace

VecX interpolateConfiguration(const Model& model, const ConstVectorRef& q_from, const ConstVectorRef& q_to,
                              double s) {
  checkSizes(model, q_from, q_to);
  VecX q = q_from + s * (q_to - q_from);
  const Eigen::Quaterniond attitude = baseQuaternion(q_from).slerp(s, baseQuaternion(q_to));
  q[3] = attitude.w();
  q[4] = attitude.x();
  q[5] = attitude.y();
  q[6] = attitude.z();
  return q;
}

std::vector<double> pairRateBounds(const CollisionModel& cm, const ConstVectorRef& q_from, const ConstVectorRef& q_to) {
  const Model& model = cm.model();
  checkSizes(model, q_from, q_to);
  const double translation = (q_to.head<3>() - q_from.head<3>()).norm();
  const double rotation = baseQuaternion(q_from).angularDistance(baseQuaternion(q_to));
  const VecX joint_change = (q_to.tail(model.nj) - q_from.tail(model.nj)).cwiseAbs();
  std::vector<double> rates(cm.pairs().size());
  const auto& terms = cm.motionTerms();
  for (std::size_t p = 0; p < rates.size(); ++p) {
    const CollisionModel::PairMotionBound& bound = cm.motionBounds()[p];
    double rate = bound.base_translation * translation + bound.base_rotation_weight * rotation;
    for (int t = bound.begin; t < bound.end; ++t) rate += joint_change[terms[t].joint] * terms[t].weight;
    rates[p] = rate;
  }
  return rates;
}

MotionCheckResult checkMotion(const CollisionModel& cm, CollisionData& cd, const ConstVectorRef& q_from,
                              const ConstVectorRef& q_to, const MotionCheckOptions& options) {
  if (!(options.margin >= 0.0) || !std::isfinite(options.margin))
    throw std::invalid_argument("checkMotion: margin must be finite and >= 0");
  if (!(options.resolution > 0.0) || !std::isfinite(options.resolution))
    throw std::invalid_argument("checkMotion: resolution must be finite and > 0");
  if (options.max_steps < 1) throw std::invalid_argument("checkMotion: max_steps must be >= 1");
  const std::vector<double> rates = pairRateBounds(cm, q_from, q_to);
  const auto& pairs = cm.pairs();
  std::vector<double>& certified = cd.scratch_certified;  // each pair is certified clear up to this s
  certified.assign(pairs.size(), 0.0);
  const double margin = options.margin;
  constexpr double kDone = 2.0;  // beyond the path's end

  MotionCheckResult result;
  double s = 0.0, previous_step = 0.0;
  for (;;) {
    const VecX q = interpolateConfiguration(cm.model(), q_from, q_to, s);
    updatePlacements(cm, cd, q);
    ++result.steps;
    // Pairs whose certificate would run out within one more step like the
    // last are re-evaluated now too: an early evaluation never shortens a
    // certificate (d(s) >= margin + L (expiry - s)), and evaluating the pairs
    // together lets them share the forward kinematics of one step instead of
    // each forcing its own (from the all-zero to the stowed posture: some 50
    // steps instead of 1300).
    const double horizon = s + previous_step;
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      if (certified[p] > horizon) continue;
      const double rate = rates[p];
      // The bounding boxes' gap is a cheap lower bound of the distance: when
      // it already certifies the rest of the path, skip the exact distance.
      const double gap = std::sqrt(aabbGapSquared(cd.aabb[pairs[p].first], cd.aabb[pairs[p].second]));
      if (gap >= margin && (rate == 0.0 || s + (gap - margin) / rate >= 1.0)) {
        certified[p] = kDone;
        continue;
      }
      const PairDistance d = pairDistance(cm, cd, static_cast<int>(p));
      ++result.pair_evaluations;
      if (d.distance < margin) {
        result.status = MotionStatus::Collision;
        result.s = s;
        result.violation = d;
        return result;
      }
      certified[p] = rate == 0.0 ? kDone : s + std::max(d.distance - margin, options.resolution) / rate;
    }
    const double next = pairs.empty() ? kDone : *std::min_element(certified.begin(), certified.end());
    if (next >= 1.0) {
      result.status = MotionStatus::Free;
      result.s = 1.0;
      return result;
    }
    if (result.steps >= options.max_steps) {
      result.status = MotionStatus::StepLimit;
      result.s = s;
      return result;
    }
    previous_step = next - s;
    s = next;
  }
}

}  // namespace srw
