// The continuous motion check: a collision strictly between two free
// configurations is found (also one too thin for a fixed-step check), the
// rate bounds it rests on hold along random paths, and on random edges it
// never misses a dip below the margin deeper than its resolution.
#include <gtest/gtest.h>

#include <random>

#include "collision/motion_check.hpp"
#include "collision/target_file.hpp"
#include "core/kinematics.hpp"
#include "core/robot_file.hpp"
#include "core/state_file.hpp"
#include "tests/support/random_state.hpp"

namespace srw {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

Model referenceRobot() { return loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml"); }

WorldObject box(const std::string& name, const Vec3& center, const Vec3& size) {
  WorldObject w;
  w.name = name;
  w.shape.type = CollisionShape::Type::Box;
  w.shape.center = center;
  w.shape.size = size;
  return w;
}

// Arm 1 swings about its first joint (the mount's radial axis) from -60 deg
// to +50 deg, all else at zero; its boom sweeps through y = 0 at about
// x = 2, z = 0.95, where the obstacle stands.
struct Sweep {
  VecX from, to;
};
Sweep armOneSweep(const Model& model) {
  Sweep sweep{neutralConfiguration(model), neutralConfiguration(model)};
  sweep.from[7] = -60 * kDegree;
  sweep.to[7] = 50 * kDegree;
  return sweep;
}

TEST(MotionCheck, FindsACollisionStrictlyBetweenTwoFreeConfigurations) {
  const Model model = referenceRobot();
  const CollisionModel cm(model, {box("obstacle", Vec3(2.0, 0.0, 0.95), Vec3(0.3, 0.3, 0.3))});
  CollisionData cd(cm);
  const Sweep sweep = armOneSweep(model);
  ASSERT_FALSE(inCollision(cm, cd, sweep.from));
  ASSERT_FALSE(inCollision(cm, cd, sweep.to));
  const MotionCheckResult r = checkMotion(cm, cd, sweep.from, sweep.to);
  ASSERT_EQ(r.status, MotionStatus::Collision);
  EXPECT_GT(r.s, 0.0);
  EXPECT_LT(r.s, 1.0);
  const std::string pair = cm.pairName(r.violation.pair);
  EXPECT_TRUE(pair == "arm1/link2 - obstacle" || pair == "arm1/link3 - obstacle") << pair;
  // The reported configuration does collide, and nothing before it did by
  // more than the resolution (dense sampling).
  EXPECT_TRUE(inCollision(cm, cd, interpolateConfiguration(model, sweep.from, sweep.to, r.s)));
  const MotionCheckOptions defaults;
  for (int k = 0; k < 200; ++k) {
    const double s = r.s * k / 200.0;
    EXPECT_GT(clearance(cm, cd, interpolateConfiguration(model, sweep.from, sweep.to, s)).minimum.distance,
              -defaults.resolution);
  }
  // Backwards the same obstacle is found too.
  EXPECT_EQ(checkMotion(cm, cd, sweep.to, sweep.from).status, MotionStatus::Collision);
  // With the obstacle allowed for the arm the path is free.
  const CollisionModel allowed = cm.withAllowedPairs({{"arm1/link2", "obstacle"}, {"arm1/link3", "obstacle"}});
  EXPECT_EQ(checkMotion(allowed, cd, sweep.from, sweep.to).status, MotionStatus::Free);
}

TEST(MotionCheck, DoesNotTunnelThroughAThinPlate) {
  // A 4 mm plate in the boom's path: nine evenly spaced samples of the sweep
  // all miss it; the distance-bound step cannot.
  const Model model = referenceRobot();
  const CollisionModel cm(model, {box("plate", Vec3(2.0, 0.0, 0.95), Vec3(0.3, 0.004, 0.3))});
  CollisionData cd(cm);
  const Sweep sweep = armOneSweep(model);
  for (int k = 0; k <= 8; ++k)
    EXPECT_FALSE(inCollision(cm, cd, interpolateConfiguration(model, sweep.from, sweep.to, k / 8.0))) << k;
  const MotionCheckResult r = checkMotion(cm, cd, sweep.from, sweep.to);
  EXPECT_EQ(r.status, MotionStatus::Collision);
  EXPECT_GT(r.s, 0.0);
  EXPECT_LT(r.s, 1.0);
  std::printf("thin plate found at s = %.4f after %d steps\n", r.s, r.steps);
}

TEST(MotionCheck, RateBoundsHoldAlongRandomPaths) {
  // The certificate's premise: no pair's distance changes faster than its
  // bound L per unit s, here with the base translating and turning too.
  const Model model = referenceRobot();
  const CollisionModel cm(model, {targetWorldObject(loadTargetFile(SRW_DATA_DIR "/targets/reference.yaml"))});
  CollisionData cd(cm);
  std::mt19937 rng(61);
  std::normal_distribution<double> noise(0.0, 0.5);
  const int samples = 60;
  double tightest = 0.0;  // largest observed rate / bound
  for (int trial = 0; trial < 25; ++trial) {
    const VecX q0 = testing::randomConfiguration(model, rng);
    VecX q1 = q0;
    for (int j = 0; j < model.nj; ++j) q1[7 + j] += noise(rng);
    if (trial % 2) {
      q1.head<3>() += Vec3(noise(rng), noise(rng), noise(rng));
      q1.segment<4>(3) = testing::randomConfiguration(model, rng).segment<4>(3);
    }
    const std::vector<double> bounds = pairRateBounds(cm, q0, q1);
    std::vector<std::vector<double>> distance(samples + 1, std::vector<double>(cm.pairs().size()));
    for (int k = 0; k <= samples; ++k) {
      updatePlacements(cm, cd, interpolateConfiguration(model, q0, q1, static_cast<double>(k) / samples));
      for (std::size_t p = 0; p < cm.pairs().size(); ++p) distance[k][p] = pairDistance(cm, cd, static_cast<int>(p)).distance;
    }
    for (std::size_t p = 0; p < cm.pairs().size(); ++p) {
      for (int k = 0; k < samples; ++k) {
        const double rate = std::abs(distance[k + 1][p] - distance[k][p]) * samples;
        EXPECT_LE(rate, bounds[p] * (1.0 + 1e-9) + 1e-9) << cm.pairName(static_cast<int>(p));
        if (bounds[p] > 0) tightest = std::max(tightest, rate / bounds[p]);
      }
    }
  }
  std::printf("largest observed distance rate / bound: %.3f\n", tightest);
  EXPECT_GT(tightest, 0.3);  // the bounds are not absurdly loose either
}

TEST(MotionCheck, NeverMissesADipDeeperThanTheResolution) {
  const Model model = referenceRobot();
  const CollisionModel cm(model, {targetWorldObject(loadTargetFile(SRW_DATA_DIR "/targets/reference.yaml"))});
  CollisionData cd(cm);
  std::mt19937 rng(62);
  std::normal_distribution<double> noise(0.0, 1.0);
  const VecX stowed = loadStateFile(model, SRW_DATA_DIR "/states/paper_initial.yaml").q;
  MotionCheckOptions options;
  options.margin = 0.03;
  options.resolution = 2e-3;
  int free = 0, blocked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    VecX q0 = stowed;
    for (int j = 0; j < model.nj; ++j) q0[7 + j] += 0.5 * noise(rng);
    if (!isClearAbove(cm, cd, q0, options.margin)) continue;
    VecX q1 = q0;
    for (int j = 0; j < model.nj; ++j) q1[7 + j] += 0.3 * noise(rng);
    const MotionCheckResult r = checkMotion(cm, cd, q0, q1, options);
    double dense_minimum = 1e9;
    for (int k = 0; k <= 300; ++k)
      dense_minimum = std::min(
          dense_minimum, clearance(cm, cd, interpolateConfiguration(model, q0, q1, k / 300.0)).minimum.distance);
    if (r.status == MotionStatus::Free) {
      EXPECT_GE(dense_minimum, options.margin - options.resolution);
      ++free;
    } else {
      ASSERT_EQ(r.status, MotionStatus::Collision);
      const VecX q = interpolateConfiguration(model, q0, q1, r.s);
      EXPECT_LT(clearance(cm, cd, q).minimum.distance, options.margin);  // a real violation
      ++blocked;
    }
  }
  std::printf("random edges: %d free, %d blocked\n", free, blocked);
  EXPECT_GT(free, 5);
  EXPECT_GT(blocked, 5);
}

TEST(MotionCheck, TheBaseMovingPastTheTargetHitsIt) {
  // Joints fixed at the stowed posture, the base sliding sideways past the
  // target at x = 2.6: both ends are clear, the middle is not.
  const Model model = referenceRobot();
  const CollisionModel cm(model, {targetWorldObject(loadTargetFile(SRW_DATA_DIR "/targets/reference.yaml"))});
  CollisionData cd(cm);
  VecX q0 = loadStateFile(model, SRW_DATA_DIR "/states/paper_initial.yaml").q, q1 = q0;
  q0.head<3>() = Vec3(2.6, -3.0, 0.0);
  q1.head<3>() = Vec3(2.6, 3.0, 0.0);
  ASSERT_FALSE(inCollision(cm, cd, q0));
  ASSERT_FALSE(inCollision(cm, cd, q1));
  const MotionCheckResult r = checkMotion(cm, cd, q0, q1);
  ASSERT_EQ(r.status, MotionStatus::Collision);
  EXPECT_GT(r.s, 0.0);
  EXPECT_LT(r.s, 1.0);
  EXPECT_NE(cm.pairName(r.violation.pair).find("target"), std::string::npos);
  // Robot-robot pairs do not change under the base's motion.
  const std::vector<double> bounds = pairRateBounds(cm, q0, q1);
  for (std::size_t p = 0; p < bounds.size(); ++p) {
    const bool world = cm.objects()[cm.pairs()[p].second].body < 0;
    if (world) {
      EXPECT_GT(bounds[p], 0.0);
    } else {
      EXPECT_EQ(bounds[p], 0.0);
    }
  }
}

TEST(MotionCheck, IdenticalEndsAndMisuse) {
  const Model model = referenceRobot();
  const CollisionModel cm(model);
  CollisionData cd(cm);
  const VecX q = neutralConfiguration(model);
  const MotionCheckResult r = checkMotion(cm, cd, q, q);
  EXPECT_EQ(r.status, MotionStatus::Free);
  EXPECT_EQ(r.steps, 1);
  MotionCheckOptions bad;
  bad.margin = -1.0;
  EXPECT_THROW(checkMotion(cm, cd, q, q, bad), std::invalid_argument);
  bad.margin = 0.0;
  bad.resolution = 0.0;
  EXPECT_THROW(checkMotion(cm, cd, q, q, bad), std::invalid_argument);
  EXPECT_THROW(checkMotion(cm, cd, q, VecX::Zero(3)), std::invalid_argument);
}

}  // namespace
}  // namespace srw
