#pragma once
/// @file
/// Target files (format `srw-target/1`, YAML, read through srw::YamlField):
/// the object to capture, as a world object of the collision model.
///
///   format: srw-target/1
///   name: reference                   # optional; default "target"
///   pose:                             # the target frame T in the inertial frame I
///     position: [3.4, 0.0, 0.0]       # m
///     attitude_rpy_deg: [0, 0, 0]     # or attitude_rpy (rad) or
///                                     # attitude_quaternion [w, x, y, z]; default identity
///   box:
///     size: [1.0, 1.0, 1.0]           # m, edge lengths along T's axes
///     center: [0, 0, 0]               # m, in T; optional
///
/// Unknown keys are rejected (InputError naming the file and the field).
/// The planner (issue #5, planning/capture_target.hpp) extends the format
/// with the top-level keys `mass`, `com`, `inertia`, `handles` and `twist`
/// (mass properties, one grasp handle per arm, the initial motion);
/// loadTargetFile accepts them without reading them, so that `srclear` takes
/// a capture target file as it is, and planning's loader validates them. Any
/// other key must be added here too.
#include <string>

#include "collision/collision_model.hpp"
#include "core/yaml_field.hpp"

namespace srw {

struct Target {
  std::string name = "target";
  std::string source;  ///< file it was loaded from, for messages
  Eigen::Isometry3d X_IT = Eigen::Isometry3d::Identity();  ///< target frame in I
  Vec3 box_size = Vec3::Ones();  ///< [m]
  Vec3 p_TBox = Vec3::Zero();    ///< box centre in T [m]
};

/// Reads the pose (`pose`) and geometry (`box`) of a target map; leaves the
/// check of unknown top-level keys to the caller. Throws InputError.
Target readTargetGeometry(const YamlField& root);

/// Loads and validates a target file. Throws InputError.
Target loadTargetFile(const std::string& file_name);

/// The target's box as a world object of a CollisionModel (named after it).
WorldObject targetWorldObject(const Target& target);

}  // namespace srw
