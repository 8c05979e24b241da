#pragma once
/// @file
/// A Model written back as a robot file (`srw-robot/1`), e.g. after a URDF
/// import: a person can read and edit it, and loadRobotFile reads it back to
/// the same model (numbers in shortest round-trip form, inertias about the
/// centre of mass as full matrices, orientations as quaternions).
#include <string>
#include <vector>

#include "core/model.hpp"

namespace srw {

/// The robot file text. `notes` become comment lines at the top (e.g. what an
/// import dropped).
std::string exportRobotFile(const Model& model, const std::vector<std::string>& notes = {});

}  // namespace srw
