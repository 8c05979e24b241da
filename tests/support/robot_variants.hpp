#pragma once
// Robots other than the reference, derived from it in code so that its
// parameters stay in data/ once: for batteries that must not pass only on
// the robot the planner was worked on.
#include <stdexcept>
#include <string>

#include "core/model.hpp"

namespace srw::testing {

/// The model without its last arm (its bodies are the last ones): two
/// arms instead of three, a lighter system with another centre of mass.
inline Model withoutLastArm(const Model& model) {
  if (model.arms.size() < 2) throw std::invalid_argument("withoutLastArm: the model needs two arms or more");
  Model out = model;
  const Arm removed = out.arms.back();
  out.arms.pop_back();
  if (removed.bodies.front() != static_cast<int>(out.bodies.size()) - static_cast<int>(removed.bodies.size()))
    throw std::invalid_argument("withoutLastArm: the last arm's bodies must be the last bodies");
  out.bodies.resize(removed.bodies.front());
  out.name = model.name + " without " + removed.name;
  out.finalize();
  return out;
}

/// The model with the base's mass and inertia scaled by `factor` (< 1: the
/// base recoils further for the same arm motion).
inline Model withScaledBase(const Model& model, double factor) {
  if (!(factor > 0.0)) throw std::invalid_argument("withScaledBase: the factor must be positive");
  Model out = model;
  out.bodies[0].mass *= factor;
  out.bodies[0].I_Cm_L *= factor;
  out.name = model.name + " with base x" + std::to_string(factor);
  out.finalize();
  return out;
}

}  // namespace srw::testing
