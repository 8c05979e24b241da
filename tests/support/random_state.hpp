#pragma once
// Random robot states for tests. The generator is always passed in (seeded
// by the test), never global, so every failure repeats.
#include <random>

#include "core/model.hpp"

namespace srw::testing {

/// Base position in a 2 m cube, a uniformly random attitude, joint angles
/// uniform in [-pi, pi].
inline VecX randomConfiguration(const Model& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  VecX q(model.nq);
  for (int i = 0; i < 3; ++i) q[i] = unit(rng);
  Eigen::Vector4d quat(gauss(rng), gauss(rng), gauss(rng), gauss(rng));
  q.segment<4>(3) = quat.normalized();
  for (int j = 0; j < model.nj; ++j) q[7 + j] = 3.14159265358979323846 * unit(rng);
  return q;
}

/// Generalised speeds: base linear velocity up to `linear` m/s per axis,
/// base angular velocity and joint rates up to `angular` rad/s.
inline VecX randomSpeeds(const Model& model, std::mt19937& rng, double linear = 0.2, double angular = 0.5) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  VecX u(model.nv);
  for (int i = 0; i < 3; ++i) u[i] = linear * unit(rng);
  for (int i = 3; i < model.nv; ++i) u[i] = angular * unit(rng);
  return u;
}

}  // namespace srw::testing
