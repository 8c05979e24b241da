#pragma once
// The reference robot (data/robots/he2013.yaml) and the paper's stowed
// initial state, loaded once per test process.
#include "core/robot_file.hpp"
#include "core/state_file.hpp"

namespace srw::testing {

inline const Model& referenceRobot() {
  static const Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  return model;
}

inline const RobotState& stowedState() {
  static const RobotState state = loadStateFile(referenceRobot(), SRW_DATA_DIR "/states/paper_initial.yaml");
  return state;
}

}  // namespace srw::testing
