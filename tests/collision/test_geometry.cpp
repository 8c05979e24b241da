// The closed-form distance routines (collision/geometry.hpp) on cases whose
// answers are derived by hand, on random cases against independent
// computations (golden-section search over the segment with a test-local
// point distance; the penetration depth's defining property), and FCL's
// answers checked against them.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/distance.h>

#include "collision/geometry.hpp"

namespace srw {
namespace {

constexpr double kExact = 1e-9;  // the bar for closed-form cases [m]

#define EXPECT_VEC_NEAR(a, b, tol) EXPECT_LT(((a) - (b)).norm(), tol) << "got " << (a).transpose() << ", expected " << (b).transpose()

// Properties every result must have: the normal is a unit vector and the
// distance is the normal's projection of p_B - p_A.
void expectConsistent(const ShapeDistance& d) {
  EXPECT_NEAR(d.normal.norm(), 1.0, 1e-12);
  EXPECT_NEAR(d.distance, d.normal.dot(d.p_B - d.p_A), 1e-12);
}

Capsule capsule(const Vec3& a, const Vec3& b, double r) { return Capsule{a, b, r}; }

// ---------------------------------------------------------------- capsules

TEST(CapsuleCapsule, ParallelSideBySide) {
  // Axes 0.5 apart along y, overlapping in x: 0.5 - 0.1 - 0.2.
  const ShapeDistance d = capsuleCapsuleDistance(capsule({0, 0, 0}, {1, 0, 0}, 0.1),
                                                 capsule({0.25, 0.5, 0}, {1.25, 0.5, 0}, 0.2));
  EXPECT_NEAR(d.distance, 0.2, kExact);
  EXPECT_VEC_NEAR(d.normal, Vec3(0, 1, 0), kExact);
  // Not unique: any x in [0.25, 1]; the points must face each other there.
  EXPECT_NEAR(d.p_A.y(), 0.1, kExact);
  EXPECT_NEAR(d.p_B.y(), 0.3, kExact);
  EXPECT_NEAR(d.p_A.x(), d.p_B.x(), kExact);
  EXPECT_GE(d.p_A.x(), 0.25 - kExact);
  EXPECT_LE(d.p_A.x(), 1.0 + kExact);
  expectConsistent(d);
}

TEST(CapsuleCapsule, Crossing) {
  // Perpendicular skew axes: along x at z = 0 and along y at x = 0.3, z = 0.7.
  const ShapeDistance d = capsuleCapsuleDistance(capsule({-1, 0, 0}, {1, 0, 0}, 0.1),
                                                 capsule({0.3, -1, 0.7}, {0.3, 1, 0.7}, 0.2));
  EXPECT_NEAR(d.distance, 0.4, kExact);
  EXPECT_VEC_NEAR(d.p_A, Vec3(0.3, 0, 0.1), kExact);
  EXPECT_VEC_NEAR(d.p_B, Vec3(0.3, 0, 0.5), kExact);
  EXPECT_VEC_NEAR(d.normal, Vec3(0, 0, 1), kExact);
  expectConsistent(d);
}

TEST(CapsuleCapsule, EndToEndCollinear) {
  const ShapeDistance d = capsuleCapsuleDistance(capsule({0, 0, 0}, {1, 0, 0}, 0.1),
                                                 capsule({1.5, 0, 0}, {2.5, 0, 0}, 0.2));
  EXPECT_NEAR(d.distance, 0.2, kExact);
  EXPECT_VEC_NEAR(d.p_A, Vec3(1.1, 0, 0), kExact);
  EXPECT_VEC_NEAR(d.p_B, Vec3(1.3, 0, 0), kExact);
  expectConsistent(d);
}

TEST(CapsuleCapsule, EndToEndAtAnAngle) {
  // Endpoints (1, 0, 0) and (1.3, 0.4, 0) are closest: 0.5 apart.
  const ShapeDistance d = capsuleCapsuleDistance(capsule({0, 0, 0}, {1, 0, 0}, 0.1),
                                                 capsule({1.3, 0.4, 0}, {1.3, 1.4, 0}, 0.2));
  EXPECT_NEAR(d.distance, 0.2, kExact);
  EXPECT_VEC_NEAR(d.p_A, Vec3(1.06, 0.08, 0), kExact);
  EXPECT_VEC_NEAR(d.p_B, Vec3(1.18, 0.24, 0), kExact);
  EXPECT_VEC_NEAR(d.normal, Vec3(0.6, 0.8, 0), kExact);
  expectConsistent(d);
}

TEST(CapsuleCapsule, TouchingAndPenetrating) {
  const Capsule a = capsule({-1, 0, 0}, {1, 0, 0}, 0.1);
  const ShapeDistance touching = capsuleCapsuleDistance(a, capsule({0.3, -1, 0.3}, {0.3, 1, 0.3}, 0.2));
  EXPECT_NEAR(touching.distance, 0.0, kExact);
  EXPECT_VEC_NEAR(touching.p_A, Vec3(0.3, 0, 0.1), kExact);
  EXPECT_VEC_NEAR(touching.p_B, Vec3(0.3, 0, 0.1), kExact);
  // Axes 0.1 apart: the depth is the radii's sum minus that, exactly.
  const ShapeDistance deep = capsuleCapsuleDistance(a, capsule({0.3, -1, 0.1}, {0.3, 1, 0.1}, 0.2));
  EXPECT_NEAR(deep.distance, -0.2, kExact);
  EXPECT_VEC_NEAR(deep.p_A, Vec3(0.3, 0, 0.1), kExact);
  EXPECT_VEC_NEAR(deep.p_B, Vec3(0.3, 0, -0.1), kExact);
  EXPECT_VEC_NEAR(deep.normal, Vec3(0, 0, 1), kExact);
  expectConsistent(deep);
  // Axes crossing: depth = sum of radii, normal perpendicular to both axes.
  const ShapeDistance crossing = capsuleCapsuleDistance(a, capsule({0.3, -1, 0}, {0.3, 1, 0}, 0.2));
  EXPECT_NEAR(crossing.distance, -0.3, kExact);
  EXPECT_NEAR(std::abs(crossing.normal.z()), 1.0, kExact);
  expectConsistent(crossing);
}

TEST(CapsuleCapsule, SpheresAreZeroLengthCapsules) {
  const ShapeDistance d = capsuleCapsuleDistance(capsule({0, 0, 0}, {1, 0, 0}, 0.1),
                                                 capsule({0.5, 0.6, 0}, {0.5, 0.6, 0}, 0.2));
  EXPECT_NEAR(d.distance, 0.3, kExact);
  EXPECT_VEC_NEAR(d.p_A, Vec3(0.5, 0.1, 0), kExact);
  EXPECT_VEC_NEAR(d.p_B, Vec3(0.5, 0.4, 0), kExact);
  const ShapeDistance spheres =
      capsuleCapsuleDistance(capsule({0, 0, 0}, {0, 0, 0}, 0.1), capsule({0, 0, 2}, {0, 0, 2}, 0.5));
  EXPECT_NEAR(spheres.distance, 1.4, kExact);
}

// --------------------------------------------------------------- box

Box centredBox() { return Box{Vec3::Zero(), Mat3::Identity(), Vec3(0.5, 0.4, 0.3)}; }

TEST(CapsuleBox, FaceEdgeCorner) {
  const Box box = centredBox();
  // Facing the +x face.
  const ShapeDistance face = capsuleBoxDistance(capsule({0.8, -0.2, 0.1}, {0.8, 0.2, 0.1}, 0.1), box);
  EXPECT_NEAR(face.distance, 0.2, kExact);
  EXPECT_NEAR(face.p_B.x(), 0.5, kExact);
  EXPECT_NEAR(face.p_A.x(), 0.7, kExact);
  EXPECT_VEC_NEAR(face.normal, Vec3(-1, 0, 0), kExact);
  expectConsistent(face);
  // Parallel to the edge x = 0.5, y = 0.4.
  const ShapeDistance edge = capsuleBoxDistance(capsule({0.8, 0.7, -0.1}, {0.8, 0.7, 0.1}, 0.1), box);
  EXPECT_NEAR(edge.distance, std::sqrt(0.18) - 0.1, kExact);
  EXPECT_NEAR(edge.p_B.x(), 0.5, kExact);
  EXPECT_NEAR(edge.p_B.y(), 0.4, kExact);
  expectConsistent(edge);
  // Pointing away from the corner (0.5, 0.4, 0.3).
  const ShapeDistance corner = capsuleBoxDistance(capsule({0.7, 0.6, 0.5}, {1.7, 1.6, 1.5}, 0.1), box);
  EXPECT_NEAR(corner.distance, std::sqrt(0.12) - 0.1, kExact);
  EXPECT_VEC_NEAR(corner.p_B, Vec3(0.5, 0.4, 0.3), kExact);
  expectConsistent(corner);
}

TEST(CapsuleBox, ObliqueOverTheTopNearestAnEdge) {
  // The axis z = 0.6 + 0.1 x (y = 0) passes over the top face z = 0.3; its
  // nearest approach is to the edge x = -0.5, z = 0.3, at the distance of
  // that edge from the line: 0.25 / sqrt(1.01).
  const ShapeDistance d = capsuleBoxDistance(capsule({-1, 0, 0.5}, {1, 0, 0.7}, 0.05), centredBox());
  EXPECT_NEAR(d.distance, 0.25 / std::sqrt(1.01) - 0.05, kExact);
  EXPECT_NEAR(d.p_B.x(), -0.5, kExact);
  EXPECT_NEAR(d.p_B.z(), 0.3, kExact);
  expectConsistent(d);
}

TEST(CapsuleBox, PenetrationThroughAFace) {
  // Axis along y at x = 0.4 sticks out on both sides: the way out is +x by
  // 0.1 for the axis, plus the radius.
  const ShapeDistance d = capsuleBoxDistance(capsule({0.4, -1, 0}, {0.4, 1, 0}, 0.1), centredBox());
  EXPECT_NEAR(d.distance, -0.2, kExact);
  EXPECT_VEC_NEAR(d.normal, Vec3(-1, 0, 0), kExact);  // the box leaves along -x
  EXPECT_NEAR(d.p_B.x(), 0.5, kExact);
  EXPECT_NEAR(d.p_A.x(), 0.3, kExact);
  EXPECT_LE(std::abs(d.p_B.y()), 0.4 + kExact);
  expectConsistent(d);
}

TEST(CapsuleBox, PenetrationAcrossAnEdge) {
  // Axis x + y = 0.9 in the plane z = 0 cuts the corner of the box of half
  // size 0.5: the shortest way out is across the edge x = y = 0.5, a depth
  // of 0.1 / sqrt(2) (along x or y alone it is 0.1).
  const Box box{Vec3::Zero(), Mat3::Identity(), Vec3(0.5, 0.5, 0.5)};
  const ShapeDistance d = capsuleBoxDistance(capsule({0.0, 0.9, 0}, {0.9, 0.0, 0}, 0.05), box);
  EXPECT_NEAR(d.distance, -0.1 / std::sqrt(2.0) - 0.05, kExact);
  EXPECT_VEC_NEAR(d.normal, Vec3(-1, -1, 0).normalized(), kExact);
  EXPECT_VEC_NEAR(d.p_B, Vec3(0.5, 0.5, 0), kExact);
  EXPECT_VEC_NEAR(d.p_A, Vec3(0.45, 0.45, 0) - 0.05 * Vec3(1, 1, 0).normalized(), kExact);
  expectConsistent(d);
}

// ---------------------------------------------------------- cylinder

Cylinder centredCylinder() { return Cylinder{Vec3::Zero(), Vec3::UnitZ(), 0.5, 0.4}; }

TEST(CapsuleCylinder, SideCapRimInside) {
  const Cylinder cyl = centredCylinder();
  const ShapeDistance parallel = capsuleCylinderDistance(capsule({1, 0, -0.3}, {1, 0, 0.3}, 0.1), cyl);
  EXPECT_NEAR(parallel.distance, 0.5, kExact);
  EXPECT_NEAR(parallel.p_B.x(), 0.4, kExact);
  EXPECT_NEAR(parallel.p_A.x(), 0.9, kExact);
  expectConsistent(parallel);
  // Beside it, longer than it: closest to the side, not unique along z.
  const ShapeDistance long_parallel = capsuleCylinderDistance(capsule({0, 1, -2}, {0, 1, 2}, 0.1), cyl);
  EXPECT_NEAR(long_parallel.distance, 0.5, kExact);
  EXPECT_LE(std::abs(long_parallel.p_B.z()), 0.5 + kExact);
  expectConsistent(long_parallel);
  const ShapeDistance across = capsuleCylinderDistance(capsule({1, -1, 0.2}, {1, 1, 0.2}, 0.1), cyl);
  EXPECT_NEAR(across.distance, 0.5, kExact);
  EXPECT_VEC_NEAR(across.p_B, Vec3(0.4, 0, 0.2), kExact);
  EXPECT_VEC_NEAR(across.p_A, Vec3(0.9, 0, 0.2), kExact);
  // Over the cap, through the axis: 0.9 - 0.5 above it.
  const ShapeDistance cap = capsuleCylinderDistance(capsule({-0.2, -0.5, 0.9}, {0.2, 0.5, 0.9}, 0.1), cyl);
  EXPECT_NEAR(cap.distance, 0.3, kExact);
  EXPECT_NEAR(cap.p_B.z(), 0.5, kExact);
  EXPECT_VEC_NEAR(cap.normal, Vec3(0, 0, -1), kExact);
  expectConsistent(cap);
  // Off the rim: the point (0.7, 0, 0.9) is 0.5 from the rim point (0.4, 0, 0.5).
  const ShapeDistance rim = capsuleCylinderDistance(capsule({0.7, -0.2, 0.9}, {0.7, 0.2, 0.9}, 0.1), cyl);
  EXPECT_NEAR(rim.distance, 0.4, kExact);
  EXPECT_VEC_NEAR(rim.p_B, Vec3(0.4, 0, 0.5), kExact);
  EXPECT_VEC_NEAR(rim.p_A, Vec3(0.7, 0, 0.9) - 0.1 * Vec3(0.6, 0, 0.8), kExact);
  expectConsistent(rim);
  // Inside, 0.1 from the side: depth 0.1 + the radius (also the true
  // penetration depth: moving the capsule 0.2 along +x frees it).
  const ShapeDistance inside = capsuleCylinderDistance(capsule({0.3, -0.1, 0}, {0.3, 0.1, 0}, 0.1), cyl);
  EXPECT_NEAR(inside.distance, -0.2, kExact);
  EXPECT_VEC_NEAR(inside.p_B, Vec3(0.4, 0, 0), kExact);
  EXPECT_VEC_NEAR(inside.normal, Vec3(-1, 0, 0), kExact);
  expectConsistent(inside);
}

TEST(PointCylinder, Regions) {
  const Cylinder cyl = centredCylinder();
  EXPECT_NEAR(pointCylinderDistance({1, 0, 0}, cyl).distance, 0.6, kExact);
  EXPECT_NEAR(pointCylinderDistance({0, 0, 1}, cyl).distance, 0.5, kExact);
  EXPECT_NEAR(pointCylinderDistance({0.7, 0, 0.9}, cyl).distance, 0.5, kExact);
  EXPECT_NEAR(pointCylinderDistance({0.1, 0, 0.45}, cyl).distance, -0.05, kExact);
  EXPECT_NEAR(pointCylinderDistance({0.35, 0, 0}, cyl).distance, -0.05, kExact);
  EXPECT_NEAR(pointCylinderDistance({0, 0, 0}, cyl).distance, -0.4, kExact);
}

// ----------------------------------------------- random, independent checks

// Golden-section search of a convex function on [0, 1] (independent of the
// library's knot and bisection methods).
template <class F>
double goldenMinimum(F f) {
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = 0.0, b = 1.0, c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  for (int i = 0; i < 200 && b - a > 1e-14; ++i) {
    if (fc < fd) {
      b = d; d = c; fd = fc; c = b - g * (b - a); fc = f(c);
    } else {
      a = c; c = d; fc = fd; d = a + g * (b - a); fd = f(d);
    }
  }
  return std::min({f(0.0), f(1.0), f(0.5 * (a + b))});
}

double pointBoxDistanceLocal(const Vec3& p, const Box& box) {
  const Vec3 local = box.R.transpose() * (p - box.center);
  return (local - local.cwiseMax(-box.half_size).cwiseMin(box.half_size)).norm();
}

double pointCylinderDistanceLocal(const Vec3& p, const Cylinder& c) {
  // In the (rho, z) half plane the solid cylinder is the rectangle
  // [0, R] x [-h, h]; outside it the distance is that to the rectangle.
  const Vec3 v = p - c.center;
  const double z = v.dot(c.axis), rho = (v - z * c.axis).norm();
  const double dr = std::max(rho - c.radius, 0.0), dz = std::max(std::abs(z) - c.half_length, 0.0);
  return std::hypot(dr, dz);
}

Mat3 randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

Vec3 randomVector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return scale * Vec3(u(rng), u(rng), u(rng));
}

TEST(CapsuleBox, RandomSeparatedAgreeWithGoldenSection) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> size(0.1, 0.8);
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Box box{randomVector(rng, 0.3), randomRotation(rng), Vec3(size(rng), size(rng), size(rng))};
    const Capsule cap{randomVector(rng, 1.5), randomVector(rng, 1.5), 0.05};
    const double reference = goldenMinimum([&](double t) { return pointBoxDistanceLocal(cap.a + t * (cap.b - cap.a), box); });
    if (reference < 1e-6) continue;  // penetrating: checked below
    const ShapeDistance d = capsuleBoxDistance(cap, box);
    EXPECT_NEAR(d.distance, reference - cap.radius, kExact);
    // The witness on the box is on it and the one on the capsule's axis at the reported distance.
    EXPECT_LT(pointBoxDistanceLocal(d.p_B, box), 1e-12);
    expectConsistent(d);
    ++checked;
  }
  EXPECT_GT(checked, 150);
}

TEST(CapsuleBox, RandomPenetrationIsTheShortestSeparatingTranslation) {
  // Depth property: moving the box by the depth along the normal makes the
  // shapes touch; moving it slightly less far along any direction leaves
  // them overlapping.
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> size(0.2, 0.8);
  int checked = 0;
  for (int trial = 0; trial < 300 && checked < 120; ++trial) {
    const Box box{Vec3::Zero(), randomRotation(rng), Vec3(size(rng), size(rng), size(rng))};
    const Capsule cap{randomVector(rng, 0.9), randomVector(rng, 0.9), 0.03};
    const ShapeDistance d = capsuleBoxDistance(cap, box);
    if (d.distance >= -cap.radius - 1e-6) continue;  // want the axis inside
    const double depth = -d.distance;
    Box moved = box;
    moved.center = box.center + depth * d.normal;
    EXPECT_NEAR(capsuleBoxDistance(cap, moved).distance, 0.0, kExact);
    for (int k = 0; k < 40; ++k) {
      const Vec3 u = randomVector(rng, 1.0).normalized();
      moved.center = box.center + 0.999 * depth * u;
      EXPECT_LT(capsuleBoxDistance(cap, moved).distance, 1e-12);
    }
    expectConsistent(d);
    ++checked;
  }
  EXPECT_GE(checked, 100);
}

TEST(CapsuleCylinder, RandomAgreeWithGoldenSection) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> size(0.1, 0.8);
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Cylinder cyl{randomVector(rng, 0.3), randomRotation(rng).col(2), size(rng), size(rng)};
    const Capsule cap{randomVector(rng, 1.5), randomVector(rng, 1.5), 0.05};
    const double reference =
        goldenMinimum([&](double t) { return pointCylinderDistanceLocal(cap.a + t * (cap.b - cap.a), cyl); });
    if (reference < 1e-6) continue;
    const ShapeDistance d = capsuleCylinderDistance(cap, cyl);
    EXPECT_NEAR(d.distance, reference - cap.radius, kExact);
    EXPECT_LT(pointCylinderDistanceLocal(d.p_B, cyl), 1e-12);
    expectConsistent(d);
    ++checked;
  }
  EXPECT_GT(checked, 150);
}

TEST(CapsuleCylinder, RandomPenetrationIsTheShortestSeparatingTranslation) {
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> size(0.2, 0.7);
  int checked = 0;
  for (int trial = 0; trial < 400 && checked < 120; ++trial) {
    const Cylinder cyl{Vec3::Zero(), randomRotation(rng).col(2), size(rng), size(rng)};
    const Capsule cap{randomVector(rng, 0.9), randomVector(rng, 0.9), 0.03};
    const ShapeDistance d = capsuleCylinderDistance(cap, cyl);
    if (d.distance >= -cap.radius - 1e-6) continue;  // want the axis inside
    const double depth = -d.distance;
    Cylinder moved = cyl;
    moved.center = cyl.center + depth * d.normal;
    EXPECT_NEAR(capsuleCylinderDistance(cap, moved).distance, 0.0, kExact);
    for (int k = 0; k < 40; ++k) {
      moved.center = cyl.center + 0.999 * depth * randomVector(rng, 1.0).normalized();
      EXPECT_LT(capsuleCylinderDistance(cap, moved).distance, 1e-12);
    }
    expectConsistent(d);
    ++checked;
  }
  EXPECT_GE(checked, 100);
}

TEST(Segments, RandomAgreeWithGoldenSectionAndAreSymmetric) {
  std::mt19937 rng(14);
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3 p0 = randomVector(rng, 1), p1 = randomVector(rng, 1), q0 = randomVector(rng, 1);
    // Every fifth case parallel, every seventh of zero length.
    Vec3 q1 = trial % 5 == 0 ? Vec3(q0 + 0.7 * (p1 - p0)) : randomVector(rng, 1);
    if (trial % 7 == 0) q1 = q0;
    const SegmentClosestPoints cp = closestPointsOfSegments(p0, p1, q0, q1);
    auto pointToQ = [&](const Vec3& x) {
      const Vec3 d = q1 - q0;
      const double t = d.squaredNorm() > 0 ? std::clamp((x - q0).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
      return (x - q0 - t * d).norm();
    };
    const double reference = goldenMinimum([&](double s) { return pointToQ(p0 + s * (p1 - p0)); });
    EXPECT_NEAR(cp.distance, reference, kExact);
    EXPECT_NEAR(closestPointsOfSegments(q0, q1, p0, p1).distance, cp.distance, 1e-14);
    EXPECT_NEAR((cp.q - cp.p).norm(), cp.distance, 1e-14);
  }
}

TEST(Geometry, RigidMotionOfBothShapesChangesNothing) {
  std::mt19937 rng(15);
  for (int trial = 0; trial < 50; ++trial) {
    const Mat3 R = randomRotation(rng);
    const Vec3 t = randomVector(rng, 3.0);
    const Capsule cap{randomVector(rng, 1), randomVector(rng, 1), 0.1};
    const Box box = centredBox();
    const Cylinder cyl = centredCylinder();
    const Capsule cap_moved{R * cap.a + t, R * cap.b + t, cap.radius};
    const Box box_moved{R * box.center + t, R * box.R, box.half_size};
    const Cylinder cyl_moved{R * cyl.center + t, R * cyl.axis, cyl.half_length, cyl.radius};
    const ShapeDistance b0 = capsuleBoxDistance(cap, box), b1 = capsuleBoxDistance(cap_moved, box_moved);
    EXPECT_NEAR(b0.distance, b1.distance, 1e-12);
    EXPECT_VEC_NEAR(Vec3(R * b0.p_B + t), b1.p_B, 1e-9);
    const ShapeDistance c0 = capsuleCylinderDistance(cap, cyl), c1 = capsuleCylinderDistance(cap_moved, cyl_moved);
    EXPECT_NEAR(c0.distance, c1.distance, 1e-12);
  }
}

// --------------------------------------------------------------- FCL

// FCL's capsules lie along their z axis, centred at their frame's origin.
fcl::Transform3d capsuleFrame(const Capsule& c) {
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.translation() = 0.5 * (c.a + c.b);
  X.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), c.b - c.a).toRotationMatrix();
  return X;
}

fcl::DistanceResultd fclDistance(const fcl::CollisionGeometryd& a, const fcl::Transform3d& Xa,
                                 const fcl::CollisionGeometryd& b, const fcl::Transform3d& Xb, bool signed_distance) {
  fcl::DistanceRequestd request(true, signed_distance);
  fcl::DistanceResultd result;
  result.clear();
  fcl::distance(&a, Xa, &b, Xb, request, result);
  return result;
}

TEST(Fcl, CapsuleCapsuleMatchesClosedFormWhenApartAndUnsigned) {
  // FCL 0.7 has an exact capsule-capsule routine, but uses it only for an
  // unsigned request: asking for a signed distance routes the same pair
  // through libccd's GJK, which is off by up to ~3e-4 m in distance and
  // ~4e-3 m in the nearest points (measured and printed here). Another reason
  // the library computes capsules itself.
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> radius(0.02, 0.2);
  double exact_distance = 0.0, exact_point = 0.0, signed_distance = 0.0, signed_point = 0.0;
  int checked = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const Capsule a{randomVector(rng, 1), randomVector(rng, 1), radius(rng)};
    const Capsule b{randomVector(rng, 1) + Vec3(1.0, 0, 0), randomVector(rng, 1) + Vec3(1.0, 0, 0), radius(rng)};
    const ShapeDistance mine = capsuleCapsuleDistance(a, b);
    if (mine.distance < 1e-3) continue;
    const fcl::Capsuled fa(a.radius, (a.b - a.a).norm()), fb(b.radius, (b.b - b.a).norm());
    for (bool signed_request : {false, true}) {
      const fcl::DistanceResultd r = fclDistance(fa, capsuleFrame(a), fb, capsuleFrame(b), signed_request);
      double& worst_distance = signed_request ? signed_distance : exact_distance;
      double& worst_point = signed_request ? signed_point : exact_point;
      worst_distance = std::max(worst_distance, std::abs(r.min_distance - mine.distance));
      worst_point = std::max({worst_point, (r.nearest_points[0] - mine.p_A).norm(), (r.nearest_points[1] - mine.p_B).norm()});
    }
    ++checked;
  }
  std::cout << "FCL 0.7 capsule-capsule (apart, " << checked << " cases) vs closed form: unsigned request: distance "
            << exact_distance << " m, nearest points " << exact_point << " m; signed request (GJK): distance "
            << signed_distance << " m, nearest points " << signed_point << " m\n";
  EXPECT_GT(checked, 300);
  EXPECT_LT(exact_distance, kExact);
  EXPECT_LT(exact_point, kExact);
  EXPECT_LT(signed_distance, 5e-3);
}

TEST(Fcl, GjkShapesAreWithinTheirKnownInaccuracy) {
  // Why capsule-box and capsule-cylinder are computed in closed form: FCL
  // 0.7 answers them with GJK (libccd). Measure how far it is from exact,
  // apart and overlapping (signed), and check it stays within the few
  // millimetres the dependency notes report (so that a better FCL would be
  // noticed: the figures are printed).
  std::mt19937 rng(22);
  double box_apart = 0.0, box_overlap = 0.0, cyl_apart = 0.0, capsule_overlap = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const Capsule cap{randomVector(rng, 1.2), randomVector(rng, 1.2), 0.06};
    const fcl::Capsuled fcap(cap.radius, (cap.b - cap.a).norm());
    const Box box = centredBox();
    const fcl::Boxd fbox(2.0 * box.half_size);
    const ShapeDistance mine_box = capsuleBoxDistance(cap, box);
    const fcl::DistanceResultd rb =
        fclDistance(fcap, capsuleFrame(cap), fbox, fcl::Transform3d::Identity(), true);
    (mine_box.distance > 0 ? box_apart : box_overlap) =
        std::max(mine_box.distance > 0 ? box_apart : box_overlap, std::abs(rb.min_distance - mine_box.distance));
    const Cylinder cyl = centredCylinder();
    const ShapeDistance mine_cyl = capsuleCylinderDistance(cap, cyl);
    if (mine_cyl.distance > 0) {
      const fcl::Cylinderd fcyl(cyl.radius, 2.0 * cyl.half_length);
      const fcl::DistanceResultd rc =
          fclDistance(fcap, capsuleFrame(cap), fcyl, fcl::Transform3d::Identity(), true);
      cyl_apart = std::max(cyl_apart, std::abs(rc.min_distance - mine_cyl.distance));
    }
    const Capsule other{randomVector(rng, 0.5), randomVector(rng, 0.5), 0.1};
    const ShapeDistance mine_cc = capsuleCapsuleDistance(cap, other);
    if (mine_cc.distance < -0.01) {
      const fcl::Capsuled fother(other.radius, (other.b - other.a).norm());
      const fcl::DistanceResultd ro = fclDistance(fcap, capsuleFrame(cap), fother, capsuleFrame(other), true);
      capsule_overlap = std::max(capsule_overlap, std::abs(ro.min_distance - mine_cc.distance));
    }
  }
  std::cout << "FCL 0.7 (GJK/EPA, libccd) vs closed form, largest distance error: capsule-box apart "
            << box_apart << " m, overlapping " << box_overlap << " m; capsule-cylinder apart " << cyl_apart
            << " m; capsule-capsule overlapping " << capsule_overlap << " m\n";
  EXPECT_LT(box_apart, 5e-3);
  EXPECT_LT(cyl_apart, 5e-3);
}

}  // namespace
}  // namespace srw
