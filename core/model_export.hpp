#pragma once
/// @file
/// The model in other tools' formats, so users can check it elsewhere.
/// Every export keeps every mass property exactly (17 significant digits).
///
/// Names, the same in all three files: body "arm1/link1" is link (MJCF body)
/// "arm1_link1", its joint (and MJCF motor) "arm1_joint1" (the k-th joint of
/// the arm), the tool point "arm1_tool" (URDF link on fixed joint
/// "arm1_tool_joint", MJCF site). Links and joints share one name space;
/// a name the mapping would repeat gets a suffix "_2", "_3", ...
#include <string>

#include "core/model.hpp"

namespace srw {

/// The value written for an effort or velocity limit the robot file does not
/// give, where URDF needs one (urdfdom requires both in a `<limit>`, and
/// cannot read `inf`). The importer reads values at least this large as
/// "no limit" again.
inline constexpr double kUrdfUnknownLimit = 1e30;

/// MuJoCo MJCF: the base is a body with a free joint (qpos = [p, quat w x y z,
/// joints], qvel = [v_I, w_B, joint rates]: the same orderings as our q and u,
/// since the base frame origin is its centre of mass), links are hinge
/// bodies (with `range` when the file gives position limits), a site
/// `<arm>_tool` marks each tool point, and each joint has a motor (ctrl =
/// joint torque, N m; `ctrlrange` and `forcerange` are the torque limit).
/// The collision checker's never-checked pairs (bodies sharing a joint, the
/// allowed pairs) are contact `<exclude>`s. Gravity and contacts are off.
/// Rate limits are dropped (MJCF has no joint speed limit).
std::string exportMjcf(const Model& model);

/// URDF that urdfdom (ROS, MoveIt, DART, SDFormat) accepts: the base is the
/// root link (URDF has no floating root joint; the SRDF's virtual joint, or
/// the consuming tool, makes it free), revolute joints (continuous where the
/// file gives no position limits; a `<limit>` carries both effort and
/// velocity, an unknown one as kUrdfUnknownLimit), capsules as a cylinder
/// plus two spheres, `<visual>` = `<collision>`. A zero-mass `<arm>_tool`
/// link is fixed at each tool point.
std::string exportUrdf(const Model& model);

/// SRDF (MoveIt) for the URDF above: a floating virtual joint from "world"
/// to the base, one group per arm (chain from the base to its tool link),
/// and the never-checked pairs as disabled collisions ("Adjacent" for
/// bodies sharing a joint, "User" for the robot file's allowed pairs).
std::string exportSrdf(const Model& model);

}  // namespace srw
