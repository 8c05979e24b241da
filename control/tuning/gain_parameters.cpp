#include "control/tuning/gain_parameters.hpp"

#include <algorithm>
#include <cmath>

#include "core/joint_trajectory.hpp"

namespace srw {

std::vector<GainParameter> gainGroups(const Model& model, GainFreedom freedom, const std::string& prefix) {
  const int n = 3 + model.nj;
  std::vector<GainParameter> groups;
  const std::vector<std::string> names = controlCoordinateNames(model);
  switch (freedom) {
    case GainFreedom::Fixed: break;
    case GainFreedom::Uniform: {
      GainParameter p;
      p.name = prefix;
      for (int i = 0; i < n; ++i) p.coordinates.push_back(i);
      groups.push_back(p);
      break;
    }
    case GainFreedom::Grouped: {
      for (int i = 0; i < 3; ++i) groups.push_back(GainParameter{prefix + "." + names[i], GainParameter::Target::K, {i}, 0.0, 0.0});
      std::size_t longest = 0;
      for (const Arm& arm : model.arms) longest = std::max(longest, arm.bodies.size());
      for (std::size_t j = 0; j < longest; ++j) {
        GainParameter p;
        p.name = prefix + ".joint" + std::to_string(j + 1);
        for (const Arm& arm : model.arms)
          if (j < arm.bodies.size()) p.coordinates.push_back(3 + arm.first_joint + static_cast<int>(j));
        groups.push_back(p);
      }
      break;
    }
    case GainFreedom::Independent:
      for (int i = 0; i < n; ++i) groups.push_back(GainParameter{prefix + "." + names[i], GainParameter::Target::K, {i}, 0.0, 0.0});
      break;
  }
  return groups;
}

GainParameterization::GainParameterization(const Model& model, const TuningSettings& settings,
                                           const TrackingGains& base, const CommandShaping& base_shaping)
    : base_(base), base_shaping_(base_shaping) {
  for (GainParameter p : gainGroups(model, settings.K, "K")) {
    p.lower = settings.K_lower;
    p.upper = settings.K_upper;
    parameters_.push_back(p);
  }
  for (GainParameter p : gainGroups(model, settings.Lambda, "Lambda")) {
    p.target = GainParameter::Target::Lambda;
    p.lower = settings.Lambda_lower;
    p.upper = settings.Lambda_upper;
    parameters_.push_back(p);
  }
  if (settings.tune_shaping) {
    parameters_.push_back(GainParameter{"shaping.torque_fraction", GainParameter::Target::TorqueFraction, {},
                                        settings.torque_fraction_lower, settings.torque_fraction_upper});
    base_shaping_.enabled = true;
  }
  // A free matrix becomes diagonal: start from the base's diagonal.
  const bool k_free = settings.K != GainFreedom::Fixed, lambda_free = settings.Lambda != GainFreedom::Fixed;
  if (k_free) base_.K = MatX(base_.K.diagonal().asDiagonal());
  if (lambda_free) base_.Lambda = MatX(base_.Lambda.diagonal().asDiagonal());
}

TrackingGains GainParameterization::gains(const std::vector<double>& x) const {
  TrackingGains g = base_;
  for (std::size_t p = 0; p < parameters_.size(); ++p) {
    const double value = std::exp(x[p]);
    if (parameters_[p].target == GainParameter::Target::TorqueFraction) continue;
    MatX& A = parameters_[p].target == GainParameter::Target::Lambda ? g.Lambda : g.K;
    for (int i : parameters_[p].coordinates) A(i, i) = value;
  }
  return g;
}

CommandShaping GainParameterization::shaping(const std::vector<double>& x) const {
  CommandShaping shaping = base_shaping_;
  for (std::size_t p = 0; p < parameters_.size(); ++p)
    if (parameters_[p].target == GainParameter::Target::TorqueFraction)
      shaping.torque_fraction = std::min(1.0, std::exp(x[p]));  // a point probed past the upper bound
  return shaping;
}

std::vector<double> GainParameterization::pointOf(const TrackingGains& gains) const {
  std::vector<double> x(parameters_.size());
  for (std::size_t p = 0; p < parameters_.size(); ++p) {
    const GainParameter& parameter = parameters_[p];
    if (parameter.target == GainParameter::Target::TorqueFraction) {
      x[p] = std::clamp(std::log(base_shaping_.torque_fraction), std::log(parameter.lower), std::log(parameter.upper));
      continue;
    }
    const MatX& A = parameter.target == GainParameter::Target::Lambda ? gains.Lambda : gains.K;
    double sum = 0.0;
    for (int i : parameter.coordinates) sum += std::log(std::max(A(i, i), 1e-300));
    const double mean = sum / static_cast<double>(parameter.coordinates.size());
    x[p] = std::clamp(mean, std::log(parameter.lower), std::log(parameter.upper));
  }
  return x;
}

std::vector<double> GainParameterization::initialPoint() const { return pointOf(base_); }

std::vector<double> GainParameterization::lowerBounds() const {
  std::vector<double> b;
  for (const GainParameter& p : parameters_) b.push_back(std::log(p.lower));
  return b;
}

std::vector<double> GainParameterization::upperBounds() const {
  std::vector<double> b;
  for (const GainParameter& p : parameters_) b.push_back(std::log(p.upper));
  return b;
}

}  // namespace srw
