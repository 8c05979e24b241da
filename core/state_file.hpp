#pragma once
/// @file
/// Robot states in files (format `srw-state/1`, YAML; README "State file").
#include <string>

#include "core/model.hpp"
#include "core/yaml_field.hpp"

namespace srw {

/// A configuration and its generalised speeds (orderings: model.hpp).
struct RobotState {
  VecX q;
  VecX u;
};

/// Reads a state from a map with the keys `base` and `joints` (both
/// optional: absent means at rest at the origin, joints at zero). Angles
/// are in the unit the map says (`joints.unit: deg | rad`; attitude as
/// `attitude_quaternion` [w, x, y, z], `attitude_rpy` (rad) or
/// `attitude_rpy_deg`). Throws InputError naming the field.
RobotState readRobotState(const Model& model, const YamlField& map);

/// Loads a state file; throws InputError.
RobotState loadStateFile(const Model& model, const std::string& file_name);

}  // namespace srw
