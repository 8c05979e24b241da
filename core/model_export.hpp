#pragma once
/// @file
/// The model in other tools' formats, so users can check it elsewhere.
/// Both exports keep every mass property exactly (17 significant digits).
#include <string>

#include "core/model.hpp"

namespace srw {

/// MuJoCo MJCF: the base is a body with a free joint (qpos = [p, quat w x y z,
/// joints], qvel = [v_I, w_B, joint rates]: the same orderings as our q and u,
/// since the base frame origin is its centre of mass), links are hinge
/// bodies, a site `<arm>_tool` marks each tool point, and each joint has a
/// motor (ctrl = joint torque, N m). Gravity and contacts are off.
std::string exportMjcf(const Model& model);

/// URDF: the base is the root link (URDF has no floating root joint; add a
/// free-flyer in the consuming tool), revolute joints (continuous where the
/// file gives no position limits), capsules as a cylinder plus two spheres.
/// A `<arm>_tool` link is fixed at each tool point.
std::string exportUrdf(const Model& model);

}  // namespace srw
