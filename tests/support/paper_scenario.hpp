#pragma once
// The paper's scenario (data/scenarios/paper.yaml), loaded once per test
// process, and the two ends of its manoeuvre in the control coordinates.
#include "control/control_coordinates.hpp"
#include "control/scenario.hpp"

namespace srw::testing {

inline const LoadedScenario& paperScenario() {
  static const LoadedScenario loaded = loadScenarioFile(SRW_DATA_DIR "/scenarios/paper.yaml");
  return loaded;
}

/// Theta of the scenario's initial state.
inline VecX initialControlCoordinates(const Model& model, const Scenario& scenario) {
  VecX theta(3 + model.nj);
  controlCoordinates(model, scenario.initial_state.q, theta);
  return theta;
}

/// The scenario's reference at t = 0 (its set-point).
inline VecX setpointOf(const Scenario& scenario) {
  TrackingReference target, scratch;
  scenario.reference.evaluate(0.0, target, scratch);
  return target.position;
}

}  // namespace srw::testing
