#include "collision/geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace srw {
namespace {

double clamp01(double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }

// Parameter of the point of segment [a, a + d] closest to p.
double closestParameterOnSegment(const Vec3& a, const Vec3& d, const Vec3& p) {
  const double dd = d.squaredNorm();
  return dd > 0.0 ? clamp01((p - a).dot(d) / dd) : 0.0;
}

// Sum over the box axes of the squared excess of x beyond the half sizes:
// the squared distance of the point x (box frame) to the box.
double squaredExcess(const Vec3& x, const Vec3& h) {
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double e = std::abs(x[i]) - h[i];
    if (e > 0.0) sum += e * e;
  }
  return sum;
}

}  // namespace

Vec3 anyPerpendicular(const Vec3& v) {
  const double n = v.norm();
  if (!(n > 0.0)) return Vec3::UnitX();
  const Vec3 u = v / n;
  int smallest = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(u[i]) < std::abs(u[smallest])) smallest = i;
  return u.cross(Vec3::Unit(smallest)).normalized();
}

SegmentClosestPoints closestPointsOfSegments(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  // The minimum of the convex |p(s) - q(t)|^2 over the unit square is either
  // the interior stationary point or lies on an edge of the square, i.e.
  // involves an endpoint of one segment. Evaluating every candidate honestly
  // and keeping the smallest is robust for parallel and zero-length segments,
  // where the stationary point is ill-conditioned or absent.
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), b = d1.dot(d2);
  const double c = d1.dot(r), f = d2.dot(r);
  SegmentClosestPoints best;
  double best_squared = std::numeric_limits<double>::infinity();
  auto consider = [&](double s, double t) {
    const Vec3 p = p0 + s * d1, q = q0 + t * d2;
    const double squared = (q - p).squaredNorm();
    if (squared < best_squared) {
      best_squared = squared;
      best.s = s;
      best.t = t;
      best.p = p;
      best.q = q;
    }
  };
  const double denominator = a * e - b * b;
  if (a > 0.0 && e > 0.0 && denominator > 0.0) {
    const double s = (b * f - c * e) / denominator;
    const double t = (a * f - b * c) / denominator;
    if (s >= 0.0 && s <= 1.0 && t >= 0.0 && t <= 1.0) consider(s, t);
  }
  consider(0.0, closestParameterOnSegment(q0, d2, p0));
  consider(1.0, closestParameterOnSegment(q0, d2, p1));
  consider(closestParameterOnSegment(p0, d1, q0), 0.0);
  consider(closestParameterOnSegment(p0, d1, q1), 1.0);
  best.distance = std::sqrt(best_squared);
  return best;
}

ShapeDistance capsuleCapsuleDistance(const Capsule& A, const Capsule& B) {
  const SegmentClosestPoints cp = closestPointsOfSegments(A.a, A.b, B.a, B.b);
  ShapeDistance result;
  // Below a picometre the closest points' difference is rounding, not a
  // direction: treat the axes as meeting.
  const double scale = 1.0 + (A.b - A.a).norm() + (B.b - B.a).norm();
  if (cp.distance > 1e-12 * scale) {
    result.normal = (cp.q - cp.p) / cp.distance;
  } else {
    // Axes touching: any direction normal to both is a separating direction
    // of least depth (the capsules are symmetric about their axes).
    const Vec3 n = (A.b - A.a).cross(B.b - B.a);
    result.normal = n.norm() > 0.0 ? Vec3(n.normalized()) : anyPerpendicular(A.b - A.a + (B.b - B.a));
  }
  result.distance = cp.distance - A.radius - B.radius;
  result.p_A = cp.p + A.radius * result.normal;
  result.p_B = cp.q - B.radius * result.normal;
  return result;
}

namespace {

// Closest point of the segment a + t d (t in [0, 1]) to the axis-aligned box
// [-h, h] (zero half sizes allowed: a face, an edge or a vertex). The squared
// distance f(t) is convex and quadratic between the parameters where a
// coordinate crosses a face plane: minimise it exactly on each piece.
struct SegmentBoxClosest {
  double t = 0.0;
  double squared = 0.0;
};
SegmentBoxClosest closestOfSegmentAndAlignedBox(const Vec3& a, const Vec3& d, const Vec3& h) {
  std::array<double, 8> knots;
  int count = 0;
  knots[count++] = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) continue;
    for (double face : {-h[i], h[i]}) {
      const double t = (face - a[i]) / d[i];
      if (t > 0.0 && t < 1.0) knots[count++] = t;
    }
  }
  knots[count++] = 1.0;
  for (int i = 1; i < count; ++i)  // insertion sort of at most 8 values
    for (int j = i; j > 0 && knots[j - 1] > knots[j]; --j) std::swap(knots[j - 1], knots[j]);
  SegmentBoxClosest best{0.0, squaredExcess(a, h)};
  for (int k = 0; k + 1 < count; ++k) {
    const double t0 = knots[k], t1 = knots[k + 1];
    const double middle = 0.5 * (t0 + t1);
    double quadratic = 0.0, linear = 0.0;  // f = quadratic t^2 + 2 linear t + const on [t0, t1]
    for (int i = 0; i < 3; ++i) {
      const double x = a[i] + middle * d[i];
      if (x > h[i]) {
        quadratic += d[i] * d[i];
        linear += (a[i] - h[i]) * d[i];
      } else if (x < -h[i]) {
        quadratic += d[i] * d[i];
        linear += (a[i] + h[i]) * d[i];
      }
    }
    // No coordinate outside at the middle: f = 0 on the whole piece, and the
    // middle is where rounding cannot make it positive.
    double t = middle;
    if (quadratic > 0.0) t = std::clamp(-linear / quadratic, t0, t1);
    const double f = squaredExcess(a + t * d, h);
    if (f < best.squared) best = {t, f};
  }
  return best;
}

}  // namespace

ShapeDistance capsuleBoxDistance(const Capsule& A, const Box& B) {
  // Everything in the box frame: box centred at the origin, axes e_i.
  const Vec3 a = B.R.transpose() * (A.a - B.center);
  const Vec3 d = B.R.transpose() * (A.b - A.a);
  const Vec3& h = B.half_size;
  const SegmentBoxClosest closest = closestOfSegmentAndAlignedBox(a, d, h);

  ShapeDistance result;
  if (closest.squared > 0.0) {
    const Vec3 s = a + closest.t * d;
    const Vec3 x = s.cwiseMax(-h).cwiseMin(h);
    const double distance = std::sqrt(closest.squared);
    const Vec3 n = (x - s) / distance;
    result.distance = distance - A.radius;
    result.normal = B.R * n;
    result.p_A = B.center + B.R * (s + A.radius * n);
    result.p_B = B.center + B.R * x;
    return result;
  }

  // Penetration. P = segment - box is a zonotope (generators h_i e_i and d/2,
  // centre a + d/2) containing the origin; translating the box by v
  // separates the shapes iff v leaves P, so the depth is the distance from
  // the origin to P's boundary: the smallest support value h_P(n) over P's
  // facet normals (the e_i and e_i x d). The box moves along +n to separate:
  // n points from the capsule to the box.
  const Vec3 middle = a + 0.5 * d;
  auto support = [&](const Vec3& n) {
    return n.dot(middle) + h[0] * std::abs(n[0]) + h[1] * std::abs(n[1]) + h[2] * std::abs(n[2]) +
           0.5 * std::abs(n.dot(d));
  };
  double depth = std::numeric_limits<double>::infinity();
  Vec3 n = Vec3::UnitX();
  auto consider = [&](const Vec3& candidate) {
    for (const Vec3& c : {candidate, Vec3(-candidate)}) {
      const double value = support(c);
      if (value < depth) {
        depth = value;
        n = c;
      }
    }
  };
  for (int i = 0; i < 3; ++i) consider(Vec3::Unit(i));
  const double d_norm = d.norm();
  for (int i = 0; i < 3; ++i) {
    const Vec3 c = Vec3::Unit(i).cross(d);
    if (c.norm() > 1e-12 * d_norm) consider(c.normalized());
  }
  // Witnesses: the decomposition foot = s - x of the foot point foot = depth n
  // of P's boundary, with s on the segment and x on the box's face (or edge,
  // vertex) of least n . x. Then p_B - p_A is parallel to n, which makes the
  // distance's gradient right for rotations too (a rigid motion of both
  // shapes leaves it unchanged). s is the point of the segment on that face
  // translated by foot (they meet, up to rounding).
  const Vec3 foot = depth * n;
  Vec3 face_center, face_half;
  for (int i = 0; i < 3; ++i) {
    face_center[i] = n[i] > 0.0 ? -h[i] : (n[i] < 0.0 ? h[i] : 0.0);
    face_half[i] = n[i] == 0.0 ? h[i] : 0.0;
  }
  const Vec3 shift = face_center + foot;
  const SegmentBoxClosest on_face = closestOfSegmentAndAlignedBox(a - shift, d, face_half);
  const Vec3 s = a + on_face.t * d;
  const Vec3 x = face_center + (s - shift).cwiseMax(-face_half).cwiseMin(face_half);
  result.distance = -depth - A.radius;
  result.normal = B.R * n;
  result.p_A = B.center + B.R * (s + A.radius * n);
  result.p_B = B.center + B.R * x;
  return result;
}

PointDistance pointCylinderDistance(const Vec3& point, const Cylinder& cylinder) {
  const Vec3 v = point - cylinder.center;
  const double z = cylinder.axis.dot(v);
  const Vec3 radial = v - z * cylinder.axis;
  const double rho = radial.norm();
  const Vec3 e_r = rho > 0.0 ? Vec3(radial / rho) : anyPerpendicular(cylinder.axis);
  const double side = z >= 0.0 ? 1.0 : -1.0;
  const double excess_axial = std::abs(z) - cylinder.half_length;
  const double excess_radial = rho - cylinder.radius;
  const Vec3 cap_center = cylinder.center + side * cylinder.half_length * cylinder.axis;
  PointDistance result;
  if (excess_axial > 0.0 && excess_radial > 0.0) {  // nearest the rim
    result.closest = cap_center + cylinder.radius * e_r;
    result.distance = std::hypot(excess_axial, excess_radial);
    result.normal = (point - result.closest) / result.distance;
  } else if (excess_axial > 0.0 || (excess_radial <= 0.0 && excess_axial > excess_radial)) {  // a cap
    result.closest = cap_center + radial;
    result.distance = excess_axial;
    result.normal = side * cylinder.axis;
  } else {  // the side
    result.closest = cylinder.center + z * cylinder.axis + cylinder.radius * e_r;
    result.distance = excess_radial;
    result.normal = e_r;
  }
  return result;
}

namespace {

// Penetration of the segment [s0, s1] into the cylinder of half length hl
// and radius R centred at the origin along z (cylinder coordinates), the
// segment meeting the cylinder. As for the box: P = segment - cylinder is
// convex and contains the origin; the depth is the distance from the origin
// to P's boundary, min over unit n of the support
//   h_P(n) = n . m + |n . d| / 2 + hl |n_z| + R |n_xy|   (m midpoint, d = s1 - s0).
// The nearest boundary point of a convex body to an interior point is never
// on a crease, so the minimising n is a normal of a smooth part of P's
// boundary: a cap or the side of the cylinder translated by an endpoint
// (n = +-z, or radial at an endpoint's position: finitely many candidates),
// or the part swept by the segment (normals perpendicular to d: a great
// circle, searched by sampling and golden-section refinement to ~1e-12).
// Every candidate's support is an upper bound of the depth, so the smallest
// is the depth.
struct CylinderPenetration {
  double depth = 0.0;
  Vec3 n = Vec3::UnitZ();  // the cylinder leaves along +n
  Vec3 s, x;               // witnesses on the segment and the cylinder, s - x = depth n
};

CylinderPenetration segmentCylinderPenetration(const Vec3& s0, const Vec3& s1, double hl, double R) {
  const Vec3 d = s1 - s0, m = 0.5 * (s0 + s1);
  auto support = [&](const Vec3& n) {
    return n.dot(m) + 0.5 * std::abs(n.dot(d)) + hl * std::abs(n.z()) + R * std::hypot(n.x(), n.y());
  };
  CylinderPenetration result;
  result.depth = std::numeric_limits<double>::infinity();
  auto consider = [&](const Vec3& direction) {
    const double norm = direction.norm();
    if (!(norm > 0.0)) return;
    for (const Vec3& n : {Vec3(direction / norm), Vec3(-direction / norm)}) {
      const double value = support(n);
      if (value < result.depth) {
        result.depth = value;
        result.n = n;
      }
    }
  };
  consider(Vec3::UnitZ());
  consider(Vec3(s0.x(), s0.y(), 0.0));
  consider(Vec3(s1.x(), s1.y(), 0.0));
  const double d_norm = d.norm();
  if (d_norm > 0.0) {
    consider(Vec3::UnitZ().cross(d));
    const Vec3 p = anyPerpendicular(d), q = (d / d_norm).cross(p);
    auto onCircle = [&](double psi) { return Vec3(std::cos(psi) * p + std::sin(psi) * q); };
    constexpr int kSamples = 64;
    constexpr double kStep = 2.0 * 3.14159265358979323846 / kSamples;
    std::array<double, kSamples> value;
    for (int k = 0; k < kSamples; ++k) value[k] = support(onCircle(k * kStep));
    for (int k = 0; k < kSamples; ++k) {
      if (value[k] > value[(k + kSamples - 1) % kSamples] || value[k] > value[(k + 1) % kSamples]) continue;
      // Golden-section search of the local minimum bracketed by the neighbours.
      const double g = 0.5 * (std::sqrt(5.0) - 1.0);
      double lo = (k - 1) * kStep, hi = (k + 1) * kStep;
      double c = hi - g * (hi - lo), e = lo + g * (hi - lo);
      double fc = support(onCircle(c)), fe = support(onCircle(e));
      for (int iteration = 0; iteration < 80 && hi - lo > 1e-13; ++iteration) {
        if (fc < fe) {
          hi = e, e = c, fe = fc, c = hi - g * (hi - lo), fc = support(onCircle(c));
        } else {
          lo = c, c = e, fc = fe, e = lo + g * (hi - lo), fe = support(onCircle(e));
        }
      }
      consider(onCircle(0.5 * (lo + hi)));
    }
  }

  // Witnesses: s on the segment's support set along n, x on the cylinder's
  // support set along -n (a point of the rim, a side line or a cap disc),
  // with s - x = depth n, the foot point on P's boundary (see the box).
  const Vec3& n = result.n;
  const Vec3 foot = result.depth * n;
  constexpr double kFlat = 1e-12;
  const double n_xy = std::hypot(n.x(), n.y());
  const bool cap = n_xy <= kFlat, side = std::abs(n.z()) <= kFlat;
  const Vec3 radial = n_xy > 0.0 ? Vec3(-n.x() / n_xy, -n.y() / n_xy, 0.0) : Vec3::Zero();
  const double z_face = n.z() > 0.0 ? -hl : hl;
  auto project = [&](const Vec3& point) {  // onto the cylinder's support set
    if (cap) {
      Vec3 xy(point.x(), point.y(), 0.0);
      if (xy.norm() > R) xy *= R / xy.norm();
      return Vec3(xy.x(), xy.y(), z_face);
    }
    if (side) return Vec3(R * radial.x(), R * radial.y(), std::clamp(point.z(), -hl, hl));
    return Vec3(R * radial.x(), R * radial.y(), z_face);
  };
  const double nd = n.dot(d);
  if (std::abs(nd) > kFlat * d_norm) {
    result.s = nd > 0.0 ? s1 : s0;
  } else if (side) {
    const Vec3 line = Vec3(R * radial.x(), R * radial.y(), 0.0) + foot;
    result.s = closestPointsOfSegments(s0, s1, line - Vec3(0, 0, hl), line + Vec3(0, 0, hl)).p;
  } else {
    const Vec3 target = (cap ? Vec3(0.0, 0.0, z_face) : project(Vec3::Zero())) + foot;
    result.s = s0 + closestParameterOnSegment(s0, d, target) * d;
  }
  result.x = project(result.s - foot);
  return result;
}

}  // namespace

ShapeDistance capsuleCylinderDistance(const Capsule& A, const Cylinder& B) {
  ShapeDistance result;
  // The cylinder lies inside the capsule of its axis segment and radius, so
  // the segment-to-axis distance minus the radii is a lower bound; it is
  // attained (on the side surface) when the axis point of the closest pair is
  // strictly inside the axis segment and the capsule axis is outside.
  const Vec3 end0 = B.center - B.half_length * B.axis, end1 = B.center + B.half_length * B.axis;
  const SegmentClosestPoints cp = closestPointsOfSegments(A.a, A.b, end0, end1);
  if (cp.t > 0.0 && cp.t < 1.0 && cp.distance > B.radius) {
    result.normal = (cp.q - cp.p) / cp.distance;
    result.distance = cp.distance - B.radius - A.radius;
    result.p_A = cp.p + A.radius * result.normal;
    result.p_B = cp.q - B.radius * result.normal;
    return result;
  }
  // g(t) = signed distance of a + t d to the cylinder is convex (the signed
  // distance of a convex set is convex), so its minimiser is where the
  // (monotone) derivative g'(t) = normal(t) . d changes sign. g' is cheap in
  // cylinder terms (axial z(t), radial w(t), both linear in t); its root is
  // bracketed and found by regula falsi with the Illinois modification and a
  // bisection step whenever the bracket fails to halve (g' jumps where the
  // nearest face changes inside the cylinder).
  const Vec3 d = A.b - A.a;
  const Vec3 v0 = A.a - B.center;
  const double z0 = B.axis.dot(v0), dz = B.axis.dot(d);
  const Vec3 w0 = v0 - z0 * B.axis, dw = d - dz * B.axis;
  auto slope = [&](double t) {
    const double z = z0 + t * dz;
    const Vec3 w = w0 + t * dw;
    const double rho = w.norm();
    const double excess_axial = std::abs(z) - B.half_length, excess_radial = rho - B.radius;
    const double axial_slope = z >= 0.0 ? dz : -dz;
    const double radial_slope = rho > 0.0 ? w.dot(dw) / rho : 0.0;  // 0: a subgradient on the axis
    if (excess_axial > 0.0 && excess_radial > 0.0)
      return (excess_radial * radial_slope + excess_axial * axial_slope) /
             std::sqrt(excess_axial * excess_axial + excess_radial * excess_radial);
    if (excess_axial > 0.0 || (excess_radial <= 0.0 && excess_axial > excess_radial)) return axial_slope;
    return radial_slope;
  };
  double t = 0.0;
  const double tolerance = 1e-15;
  double f_lo = d.squaredNorm() > 0.0 ? slope(0.0) : 0.0;
  if (f_lo < 0.0) {
    double f_hi = slope(1.0);
    if (f_hi <= 0.0) {
      t = 1.0;
    } else {
      double lo = 0.0, hi = 1.0;
      int last_side = 0;
      for (int iteration = 0; iteration < 200 && hi - lo > tolerance; ++iteration) {
        const double width = hi - lo;
        double x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
        if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
        const double f = slope(x);
        if (f < 0.0) {
          lo = x, f_lo = f;
          if (last_side == -1) f_hi *= 0.5;
          last_side = -1;
        } else if (f > 0.0) {
          hi = x, f_hi = f;
          if (last_side == 1) f_lo *= 0.5;
          last_side = 1;
        } else {
          lo = hi = x;
          break;
        }
        if (std::abs(f) <= 1e-14 * std::sqrt(d.squaredNorm())) {
          lo = hi = x;
          break;
        }
        if (hi - lo > 0.5 * width) {  // poor progress: bisect
          const double middle = 0.5 * (lo + hi);
          const double fm = slope(middle);
          (fm < 0.0 ? lo : hi) = middle;
          (fm < 0.0 ? f_lo : f_hi) = fm;
          last_side = 0;
        }
      }
      t = 0.5 * (lo + hi);
    }
  }
  const Vec3 s = A.a + t * d;
  const PointDistance pd = pointCylinderDistance(s, B);
  if (pd.distance > 0.0) {
    result.normal = -pd.normal;  // from the capsule towards the cylinder
    result.distance = pd.distance - A.radius;
    result.p_A = s + A.radius * result.normal;
    result.p_B = pd.closest;
    return result;
  }
  // The axis meets the cylinder: its exact penetration depth, in cylinder
  // coordinates (the deepest axis point's depth alone would be a min-max
  // whose gradient is not that of one face where two faces balance).
  const Vec3 u = anyPerpendicular(B.axis), w = B.axis.cross(u);
  Mat3 R_IC;
  R_IC << u, w, B.axis;
  const CylinderPenetration pen = segmentCylinderPenetration(R_IC.transpose() * (A.a - B.center),
                                                             R_IC.transpose() * (A.b - B.center),
                                                             B.half_length, B.radius);
  result.distance = -pen.depth - A.radius;
  result.normal = R_IC * pen.n;
  result.p_A = B.center + R_IC * (pen.s + A.radius * pen.n);
  result.p_B = B.center + R_IC * pen.x;
  return result;
}

}  // namespace srw
