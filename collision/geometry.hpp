#pragma once
/// @file
/// Exact distance routines for the collision primitives, all quantities in
/// one frame (the library uses the inertial frame I) and in metres.
///
/// Why these exist instead of calling FCL: Debian's FCL 0.7 computes
/// capsule-box and capsule-cylinder distances with GJK (libccd), which is off
/// by up to 1e-3 m in distance and ~5e-3 m in the witness points; its more
/// accurate solver (GST_INDEP) aborts the process on overlapping shapes when
/// a signed distance is requested (an assert left on in Debian's build), and
/// an unsigned request on overlapping shapes returns -1 without points. A
/// planner needs better than a millimetre near a grasp, and an optimiser needs
/// a signed value inside collision, so every pair that involves a capsule or a
/// sphere (all pairs of a robot made of link capsules) is computed here in
/// closed form, exact to rounding. FCL keeps the pairs that involve neither
/// (box-box, box-cylinder, cylinder-cylinder, e.g. base-target). FCL's own
/// capsule-capsule routine is exact when the capsules are apart; the tests
/// check it, and FCL's GJK answers, against these.
///
/// Signed distance: the separation distance when apart; when the shapes
/// overlap, minus the penetration depth (the shortest translation that
/// separates them): in closed form for capsule-capsule, capsule-sphere and
/// capsule-box; for capsule-cylinder by a one-dimensional search over a
/// circle of candidate directions (depth to ~1e-12 m, normal to ~1e-8 rad).
/// Every result satisfies `distance == normal.dot(p_B - p_A)`, with `normal`
/// the unit direction in which moving B away from A increases the distance
/// (from A to B when apart); so the gradient of the distance under a motion is
/// `normal . (v_B - v_A)` with v the velocities of the material points at
/// p_A and p_B.
#include "core/model.hpp"

namespace srw {

/// A capsule: the points within `radius` of the segment [a, b]. A sphere is a
/// capsule with a == b.
struct Capsule {
  Vec3 a = Vec3::Zero();
  Vec3 b = Vec3::Zero();
  double radius = 0.0;
};

/// A box: centre, axes (columns of R: box axes in the frame) and half edge
/// lengths along them.
struct Box {
  Vec3 center = Vec3::Zero();
  Mat3 R = Mat3::Identity();
  Vec3 half_size = Vec3::Zero();
};

/// A solid cylinder: centre, unit axis, half length along the axis, radius.
struct Cylinder {
  Vec3 center = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();
  double half_length = 0.0;
  double radius = 0.0;
};

/// Signed distance between shapes A and B with the witness points p_A on A
/// and p_B on B and the unit normal (see the file comment).
struct ShapeDistance {
  double distance = 0.0;
  Vec3 p_A = Vec3::Zero();
  Vec3 p_B = Vec3::Zero();
  Vec3 normal = Vec3::UnitX();
};

/// Closest points p = p0 + s (p1 - p0), q = q0 + t (q1 - q0) of two segments
/// (s, t in [0, 1]) and their distance |q - p|. Zero-length segments are
/// allowed. When the closest pair is not unique (parallel overlapping
/// segments) one of them is returned.
struct SegmentClosestPoints {
  double s = 0.0, t = 0.0;
  Vec3 p = Vec3::Zero(), q = Vec3::Zero();
  double distance = 0.0;
};
SegmentClosestPoints closestPointsOfSegments(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1);

/// Signed distance of a point to a solid cylinder, its closest point on the
/// cylinder's surface and the outward unit normal there (the gradient of the
/// signed distance at the point).
struct PointDistance {
  double distance = 0.0;
  Vec3 closest = Vec3::Zero();
  Vec3 normal = Vec3::UnitX();
};
PointDistance pointCylinderDistance(const Vec3& point, const Cylinder& cylinder);

/// Capsule-capsule (and so sphere-sphere, capsule-sphere): distance of the
/// segments minus the radii, exact also in penetration.
ShapeDistance capsuleCapsuleDistance(const Capsule& A, const Capsule& B);

/// Capsule-box: segment-box distance (exact minimisation of a convex
/// piecewise quadratic in the segment parameter) minus the radius; in
/// penetration, the segment's exact penetration depth into the box (the
/// smallest support value of the zonotope segment - box over its face
/// normals) plus the radius.
ShapeDistance capsuleBoxDistance(const Capsule& A, const Box& B);

/// Capsule-cylinder: in closed form (segment to axis segment, minus the
/// radii) when the closest point of the axis lies strictly inside it; else
/// by bisection on the derivative of the convex function t -> signed distance
/// of the segment point to the cylinder, to 1e-15 in t. In penetration, the
/// exact depth of the segment (min over the support function of
/// segment - cylinder, see geometry.cpp) plus the radius.
ShapeDistance capsuleCylinderDistance(const Capsule& A, const Cylinder& B);

/// A unit vector perpendicular to v (any one when v is zero).
Vec3 anyPerpendicular(const Vec3& v);

}  // namespace srw
