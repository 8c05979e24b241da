#pragma once
/// @file
/// The map between the tuner's parameter vector and the law's gains.
///
/// Each parameter is the natural logarithm of one diagonal gain value shared
/// by a group of control coordinates (tuning_settings.hpp: uniform, grouped,
/// independent): x_p = ln g_p, and K_ii = g_p for every coordinate i of the
/// group p. A log scale makes a factor of two the same step anywhere in
/// [0.5, 20] and keeps every gain positive, so each point of the search box
/// gives diagonal, positive definite K and Lambda (and K Lambda), which the
/// law's Lyapunov argument needs (tracking_law.hpp). A fixed matrix is taken
/// from the scenario as it is (possibly full).
#include <string>
#include <vector>

#include "control/command_shaping.hpp"
#include "control/tracking_law.hpp"
#include "control/tuning/tuning_settings.hpp"
#include "core/model.hpp"

namespace srw {

struct GainParameter {
  /// What the value sets: diagonal entries of K or Lambda, or the command
  /// shaping's torque fraction (control/command_shaping.hpp).
  enum class Target { K, Lambda, TorqueFraction };
  std::string name;              ///< e.g. "K.base_pitch", "Lambda.joint2", "K.arm2/link3", "K", "shaping.torque_fraction"
  Target target = Target::K;
  std::vector<int> coordinates;  ///< control coordinates (Theta order) sharing the value (none for the fraction)
  double lower = 0.0, upper = 0.0;  ///< bounds on the value itself ([1/s] for gains)
};

class GainParameterization {
 public:
  /// `base`, `base_shaping`: the scenario's gains and command shaping (what
  /// stays fixed, and the start point). With the shaping tuned, a scenario
  /// without shaping starts from CommandShaping's default fraction.
  GainParameterization(const Model& model, const TuningSettings& settings, const TrackingGains& base,
                       const CommandShaping& base_shaping = {});

  int size() const { return static_cast<int>(parameters_.size()); }
  const std::vector<GainParameter>& parameters() const { return parameters_; }

  /// Gains at x (log values). Entries outside the bounds are used as they are.
  TrackingGains gains(const std::vector<double>& x) const;
  /// The command shaping at x (the base's unless its fraction is tuned).
  CommandShaping shaping(const std::vector<double>& x) const;
  /// x of the base gains: each group's mean log diagonal, clamped into the bounds.
  std::vector<double> initialPoint() const;
  /// x of given gains (their diagonals, as initialPoint, clamped) and the
  /// base shaping.
  std::vector<double> pointOf(const TrackingGains& gains) const;
  std::vector<double> lowerBounds() const;  ///< ln(lower)
  std::vector<double> upperBounds() const;  ///< ln(upper)

 private:
  TrackingGains base_;
  CommandShaping base_shaping_;
  std::vector<GainParameter> parameters_;
};

/// The groups of a freedom for a robot: `uniform` one group, `grouped` the
/// base axes and one per joint index over the arms, `independent` one per
/// coordinate (`Fixed`: none). Names are prefixed by `prefix` ("K", "Lambda").
std::vector<GainParameter> gainGroups(const Model& model, GainFreedom freedom, const std::string& prefix);

}  // namespace srw
