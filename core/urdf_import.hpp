#pragma once
/// @file
/// Robots described in URDF, read through urdfdom (the parser of ROS,
/// MoveIt and DART), as arms of a robot file (`arms[i].urdf`) or as a whole
/// robot (`srmodel --import-urdf`).
///
/// What is kept: revolute and continuous joints (origin xyz/rpy, axis,
/// lower/upper, velocity, effort), link mass properties (the inertia is
/// rotated from the URDF inertial frame to the link frame and taken about
/// the centre of mass), box, cylinder and sphere collisions (a cylinder with
/// a sphere of its radius on each end face centre, the way the exporter
/// writes a capsule, becomes a capsule again), and `<capsule radius length>`
/// collisions (which urdfdom 3 would silently drop; read from the XML). Each moving body's frame is
/// the URDF frame of its joint's child link, so link poses match the URDF's.
///
/// Fixed joints are merged: a link fixed to a moving link adds its mass
/// properties and collisions to it, and a fixed joint before a moving joint
/// becomes part of that joint's origin.
///
/// What is dropped, with a warning: mesh collisions (named), visuals,
/// `mimic` (the joint is imported as independent), joint dynamics (damping,
/// friction), transmissions, gazebo and other extension tags, and an
/// effort/velocity of 0 (read as "not given"). Values of at least
/// kUrdfUnknownLimit (the exporter's "unknown") are read as no limit.
///
/// Refused with an InputError naming the URDF file, the link or joint and the
/// problem: files urdfdom rejects (its message is included), prismatic,
/// planar and floating joints, branches with moving joints, non-physical mass
/// properties (negative mass, a moving body without mass, inertia not
/// positive definite or violating the triangle inequality), non-positive
/// shape sizes, revolute joints with lower >= upper, zero axes.
///
/// Not thread-safe: urdfdom reports through console_bridge's process-wide
/// output handler, which the importer replaces while it parses.
#include <string>
#include <vector>

#include "core/model.hpp"

namespace srw {

/// The moving links of the serial chain of a URDF from `base_link` (the
/// mount, excluded) to `tip_link`.
struct UrdfChain {
  /// From the mount outwards. `name` is the URDF link name; `parent` is the
  /// index of the previous link in `links` (-1 for the first); `links[0]`'s
  /// p_PJ, R_PJ are relative to the `base_link` frame. `arm`, `joint` unset.
  std::vector<Body> links;
  Vec3 p_LastTip = Vec3::Zero();       ///< tip_link origin in the last link's frame [m]
  Mat3 R_LastTip = Mat3::Identity();   ///< tip_link axes in the last link's frame
  std::vector<std::string> warnings;   ///< what was dropped, one line each
};

/// Reads the chain `base_link` -> `tip_link` of a URDF file. The mass of
/// `base_link` and of the links fixed to it is not part of the arm (it
/// belongs to whatever carries the mount; a warning says how much). Throws
/// InputError.
UrdfChain readUrdfChain(const std::string& urdf_file, const std::string& base_link, const std::string& tip_link);

/// A whole robot from a URDF: the root link and every link fixed to it form
/// the base (its frame is moved to their centre of mass, keeping the root's
/// axes, as the project's convention requires); each moving joint reached
/// from the base through fixed joints starts an arm (in document order),
/// which must be a serial chain. Its tool point is the one leaf link fixed
/// to the arm's last moving link (e.g. the exporter's `<arm>_tool`), or that
/// link's origin. A massless root with a single floating joint (a "world"
/// link) is dropped and the joint's child is the base. Arm names: the common prefix ending in '_' or '/' of the
/// arm's link names ("arm1_link1", "arm1_link2" -> arm "arm1", links
/// "link1", "link2"), else "arm<k>" with the URDF link names.
struct UrdfRobot {
  Model model;
  std::vector<std::string> warnings;
};
UrdfRobot importUrdfRobot(const std::string& urdf_file);

}  // namespace srw
