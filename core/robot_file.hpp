#pragma once
/// @file
/// Loading and validating a robot file (format `srw-robot/1`, YAML; see the
/// README and data/robots/he2013.yaml). Non-physical parameters are rejected
/// here, with an InputError naming the file and the field path, never
/// discovered later as NaN.
#include <string>

#include "core/model.hpp"

namespace srw {

/// Loads a robot file into a finalised Model. Checks: required fields
/// present, numbers finite, masses positive, inertias symmetric, positive
/// definite and obeying the triangle inequality about the centre of mass,
/// joint axes non-zero (normalised), collision shapes with positive sizes,
/// allowed-collision pairs naming links of their arm, limits ordered and
/// positive. Throws srw::InputError.
Model loadRobotFile(const std::string& file_name);

/// Validates a body's mass properties (shared with programmatic builders).
/// `I_origin_or_com` is about the body frame origin when `about_origin`.
/// Returns the inertia about the centre of mass; throws InputError (with
/// `file` and `field`) when non-physical.
Mat3 centralInertia(double mass, const Vec3& p_LCm, const Mat3& I, bool about_origin,
                    const std::string& file, const std::string& field);

}  // namespace srw
