// The planner's trajectories: the B-spline's basis and derivatives, its end
// conditions, that the control format's quintic Hermite interpolation
// (core/joint_trajectory.hpp) reproduces a planned trajectory sampled at its
// knots, and the rest-to-rest polyline.
#include <gtest/gtest.h>

#include <random>

#include "core/joint_trajectory.hpp"
#include "planning/joint_path.hpp"

namespace srw {
namespace {

MatX randomPoints(int n, int nj, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  MatX P(n, nj);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < nj; ++j) P(i, j) = u(rng);
  return P;
}

TEST(CubicBSpline, BasisIsAPartitionOfUnityWithConsistentDerivatives) {
  const double T = 7.0;
  const int n = 11;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> time(0.0, T);
  for (int trial = 0; trial < 50; ++trial) {
    const double t = time(rng);
    const BSplineWeights w = CubicBSplinePath::weightsOf(T, n, t);
    double sum = 0, rate = 0, acc = 0;
    for (int k = 0; k < 4; ++k) {
      sum += w.value[k];
      rate += w.rate[k];
      acc += w.acceleration[k];
      EXPECT_GE(w.value[k], -1e-15);
    }
    EXPECT_NEAR(sum, 1.0, 1e-14);
    EXPECT_NEAR(rate, 0.0, 1e-12);
    EXPECT_NEAR(acc, 0.0, 1e-11);
  }
  // Derivatives against central differences of the positions.
  const CubicBSplinePath path(T, randomPoints(n, 3, rng));
  VecX q, qd, qdd, qp, qm, unused;
  for (int trial = 0; trial < 20; ++trial) {
    const double t = 0.01 + (T - 0.02) * trial / 19.0 + 1e-3;  // away from knots' kinks of q_ddot
    path.evaluate(t, q, qd, qdd);
    const double h = 1e-5;
    path.evaluate(t + h, qp, unused, unused);
    path.evaluate(t - h, qm, unused, unused);
    EXPECT_LT((qd - (qp - qm) / (2 * h)).norm(), 1e-8);
    VecX rp, rm;
    path.evaluate(t + h, unused, rp, unused);
    path.evaluate(t - h, unused, rm, unused);
    EXPECT_LT((qdd - (rp - rm) / (2 * h)).norm(), 1e-6);
  }
}

TEST(CubicBSpline, TiedEndPointsStartAndEndAtRest) {
  std::mt19937 rng(4);
  MatX P = randomPoints(12, 2, rng);
  P.row(1) = P.row(0);
  P.row(2) = P.row(0);
  P.row(10) = P.row(11);
  P.row(9) = P.row(11);
  const CubicBSplinePath path(5.0, P);
  VecX q, qd, qdd;
  for (double t : {0.0, 5.0}) {
    path.evaluate(t, q, qd, qdd);
    EXPECT_LT(qd.norm(), 1e-12);
    EXPECT_LT(qdd.norm(), 1e-12);
    EXPECT_LT((q - P.row(t == 0.0 ? 0 : 11).transpose()).norm(), 1e-14);
  }
  // Convex hull: every position within the control points' bounds.
  for (int k = 0; k <= 100; ++k) {
    path.evaluate(5.0 * k / 100, q, qd, qdd);
    for (int j = 0; j < 2; ++j) {
      EXPECT_LE(q[j], P.col(j).maxCoeff() + 1e-12);
      EXPECT_GE(q[j], P.col(j).minCoeff() - 1e-12);
    }
  }
}

JointTrajectory asControlTrajectory(const JointPath& path, int per_interval) {
  const std::vector<double> knots = path.knotTimes();
  JointTrajectory trajectory;
  std::vector<double> times;
  for (std::size_t i = 0; i + 1 < knots.size(); ++i)
    for (int k = 0; k < per_interval; ++k) times.push_back(knots[i] + (knots[i + 1] - knots[i]) * k / per_interval);
  times.push_back(knots.back());
  VecX q, qd, qdd;
  path.evaluate(0.0, q, qd, qdd);
  const int nj = static_cast<int>(q.size());
  for (int j = 0; j < nj; ++j) trajectory.names.push_back("j" + std::to_string(j));
  trajectory.time = times;
  trajectory.position.resize(times.size(), nj);
  trajectory.rate.resize(times.size(), nj);
  trajectory.acceleration.resize(times.size(), nj);
  for (std::size_t k = 0; k < times.size(); ++k) {
    path.evaluate(times[k], q, qd, qdd);
    trajectory.position.row(k) = q.transpose();
    trajectory.rate.row(k) = qd.transpose();
    trajectory.acceleration.row(k) = qdd.transpose();
  }
  return trajectory;
}

TEST(JointPaths, ControlFormatReproducesThemFromTheirKnots) {
  std::mt19937 rng(5);
  const CubicBSplinePath spline(9.0, randomPoints(14, 3, rng));
  const WaypointPath polyline({VecX::Zero(3), VecX::Ones(3), VecX::Constant(3, -0.5)}, {2.0, 3.5});
  for (const JointPath* path : {static_cast<const JointPath*>(&spline), static_cast<const JointPath*>(&polyline)}) {
    // Through the file text too: what the executor will read.
    const JointTrajectory file =
        parseJointTrajectoryCsv(formatJointTrajectoryCsv(asControlTrajectory(*path, 2)), "memory");
    VecX q, qd, qdd, fq, fqd, fqdd;
    for (int k = 0; k <= 300; ++k) {
      const double t = path->duration() * k / 300.0;
      path->evaluate(t, q, qd, qdd);
      file.evaluate(t, fq, fqd, fqdd);
      EXPECT_LT((q - fq).norm(), 1e-11) << t;
      EXPECT_LT((qd - fqd).norm(), 1e-10) << t;
      EXPECT_LT((qdd - fqdd).norm(), 1e-8) << t;
    }
  }
}

TEST(WaypointPath, StopsAtEveryWaypointAndRespectsItsLimits) {
  const std::vector<VecX> points{VecX::Zero(2), (VecX(2) << 1.0, -2.0).finished(), (VecX(2) << 1.5, 0.0).finished()};
  const VecX rate = VecX::Constant(2, 0.5), acceleration = VecX::Constant(2, 0.25);
  const WaypointPath path = WaypointPath::withLimits(points, rate, acceleration);
  const std::vector<double> knots = path.knotTimes();
  ASSERT_EQ(knots.size(), 3u);
  VecX q, qd, qdd;
  for (std::size_t i = 0; i < knots.size(); ++i) {
    path.evaluate(knots[i], q, qd, qdd);
    EXPECT_LT((q - points[i]).norm(), 1e-12);
    EXPECT_LT(qd.norm(), 1e-12);
  }
  double peak_rate = 0, peak_acc = 0;
  for (int k = 0; k <= 4000; ++k) {
    path.evaluate(path.duration() * k / 4000, q, qd, qdd);
    peak_rate = std::max(peak_rate, qd.cwiseAbs().maxCoeff());
    peak_acc = std::max(peak_acc, qdd.cwiseAbs().maxCoeff());
  }
  EXPECT_LE(peak_rate, 0.5 + 1e-9);
  EXPECT_LE(peak_acc, 0.25 + 1e-9);
  EXPECT_GT(peak_rate, 0.45);  // one limit is reached: the segments are not slower than needed
  // Time scaling slows rates by the factor and accelerations by its square.
  const std::unique_ptr<JointPath> slow = path.timeScaled(2.0);
  VecX sq, sqd, sqdd;
  path.evaluate(1.3, q, qd, qdd);
  slow->evaluate(2.6, sq, sqd, sqdd);
  EXPECT_LT((sq - q).norm(), 1e-12);
  EXPECT_LT((2.0 * sqd - qd).norm(), 1e-12);
  EXPECT_LT((4.0 * sqdd - qdd).norm(), 1e-12);
}

}  // namespace
}  // namespace srw
