// The clearance gradient against central finite differences of the pair
// distance (joint angles, and along generalised speeds including the
// base's). The point Jacobian it is built on is tested in
// tests/core/test_kinematics.cpp.
#include <gtest/gtest.h>

#include <random>

#include "collision/clearance.hpp"
#include "collision/target_file.hpp"
#include "core/kinematics.hpp"
#include "core/robot_file.hpp"
#include "core/state_file.hpp"
#include "tests/support/random_state.hpp"

namespace srw {
namespace {

Model referenceRobot() { return loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml"); }

// Central differences of pair `pair`'s distance along joint j (or along a
// speed direction u when j < 0), with a check that the function is smooth
// there (the one-sided differences agree).
struct Difference {
  double central = 0.0;
  bool smooth = true;
};

TEST(ClearanceGradient, MatchesFiniteDifferencesForEveryCategory) {
  const Model model = referenceRobot();
  const CollisionModel cm(model, {targetWorldObject(loadTargetFile(SRW_DATA_DIR "/targets/reference.yaml"))});
  CollisionData cd(cm);
  std::mt19937 rng(53);
  std::normal_distribution<double> noise(0.0, 0.6);
  const VecX stowed = loadStateFile(model, SRW_DATA_DIR "/states/paper_initial.yaml").q;
  const double h = 1e-6;
  int checked[kPairCategoryCount] = {}, skipped = 0;
  for (int trial = 0; trial < 60; ++trial) {
    VecX q = trial % 2 ? stowed : neutralConfiguration(model);
    for (int j = 0; j < model.nj; ++j) q[7 + j] += noise(rng);
    const ClearanceResult r = clearance(cm, cd, q);
    for (int c = 0; c < kPairCategoryCount; ++c) {
      const PairDistance pd = r.by_category[c];
      if (pd.pair < 0) continue;
      // Base-target is a cylinder-box pair, which FCL's GJK computes: its
      // value is not smooth to finite-difference resolution (geometry.hpp).
      if (static_cast<PairCategory>(c) == PairCategory::BaseWorld) continue;
      updatePlacements(cm, cd, q);
      const VecX gradient = distanceGradient(cm, cd, pd);
      auto distanceAt = [&](const VecX& x) {
        updatePlacements(cm, cd, x);
        return pairDistance(cm, cd, pd.pair).distance;
      };
      auto difference = [&](const VecX& direction) {
        const double d0 = distanceAt(q), plus = distanceAt(q + h * direction), minus = distanceAt(q - h * direction);
        Difference result;
        result.central = (plus - minus) / (2 * h);
        result.smooth = std::abs((plus - d0) / h - (d0 - minus) / h) < 1e-4;
        return result;
      };
      bool all_smooth = true;
      for (int j = 0; j < model.nj && all_smooth; ++j) {
        VecX e = VecX::Zero(model.nq);
        e[7 + j] = 1.0;
        const Difference fd = difference(e);
        if (!fd.smooth) {
          all_smooth = false;
          break;
        }
        EXPECT_NEAR(gradient[6 + j], fd.central, 1e-6) << cm.pairName(pd.pair) << ", joint " << j << ", d " << pd.distance;
      }
      // Along random speeds, base included: d/dt distance = g . u.
      const VecX u = testing::randomSpeeds(model, rng);
      VecX q_dot(model.nq);
      configurationRate(model, q, u, q_dot);
      const Difference fd = difference(q_dot);
      if (all_smooth && fd.smooth) {
        EXPECT_NEAR(gradient.dot(u), fd.central, 1e-6) << cm.pairName(pd.pair);
        ++checked[c];
      } else {
        ++skipped;
      }
      // Robot-robot distances do not change under a rigid motion of the robot.
      if (pd.pair >= 0 && cm.objects()[cm.pairs()[pd.pair].first].body >= 0 &&
          cm.objects()[cm.pairs()[pd.pair].second].body >= 0) {
        // (In capsule-cylinder penetration the normal comes from a 1-D
        // search, good to ~1e-8 in direction.)
        EXPECT_LT(gradient.head<6>().norm(), pd.distance > 0.0 ? 1e-9 : 1e-6) << cm.pairName(pd.pair);
      }
    }
  }
  for (int c = 0; c < kPairCategoryCount - 1; ++c) EXPECT_GE(checked[c], 40) << pairCategoryName(static_cast<PairCategory>(c));
  EXPECT_LT(skipped, 30);
}

TEST(ClearanceGradient, InsideCollisionTheSignedDistanceHasAGradientToo) {
  // Penetrating pairs of the three closed-form kinds: the tool dipped into a
  // tilted target (capsule-box), arm 1 folded into arm 2 (capsule-capsule),
  // a boom pitched into the base (capsule-cylinder). The signed distance's
  // gradient, from the penetration witnesses, matches finite differences.
  const Model model = referenceRobot();
  WorldObject target = targetWorldObject(loadTargetFile(SRW_DATA_DIR "/targets/reference.yaml"));
  target.shape.center = Vec3(3.27, 0.0, 0.35);
  target.shape.R_BodyShape = Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const CollisionModel cm(model, {target});
  CollisionData cd(cm);
  constexpr double kDegree = 3.14159265358979323846 / 180.0;
  struct Case {
    const char* a;
    const char* b;
    Eigen::Matrix<double, 7, 1> arm1_deg;
  };
  Eigen::Matrix<double, 7, 1> tool, fold, boom;
  tool << 0, 0, 0, 0, 0, 0, 0;
  fold << 40, -40, -45, 0, 0, 0, 0;
  boom << 0, -120, 0, 0, 0, 0, 0;
  const std::vector<Case> cases = {{"arm1/link7", "target", tool}, {"arm1/link3", "arm2/link2", fold},
                                   {"base", "arm1/link2", boom}, {"base", "arm1/link3", boom}};
  std::mt19937 rng(54);
  std::normal_distribution<double> noise(0.0, 0.02);
  const double h = 1e-6;
  int checked = 0;
  for (const Case& c : cases) {
    const int pair = cm.pairIndex(cm.objectIndex(c.a), cm.objectIndex(c.b));
    ASSERT_GE(pair, 0) << c.a << " - " << c.b;
    for (int trial = 0; trial < 8; ++trial) {
      VecX q = neutralConfiguration(model);
      for (int j = 0; j < 7; ++j) q[7 + j] = c.arm1_deg[j] * kDegree + noise(rng);
      updatePlacements(cm, cd, q);
      const PairDistance pd = pairDistance(cm, cd, pair);
      ASSERT_LT(pd.distance, 0.0) << cm.pairName(pair);
      const VecX gradient = distanceGradient(cm, cd, pd);
      for (int j = 0; j < 7; ++j) {
        VecX e = VecX::Zero(model.nq);
        e[7 + j] = h;
        updatePlacements(cm, cd, q + e);
        const double plus = pairDistance(cm, cd, pair).distance;
        updatePlacements(cm, cd, q - e);
        const double minus = pairDistance(cm, cd, pair).distance;
        EXPECT_NEAR(gradient[6 + j], (plus - minus) / (2 * h), 1e-6) << cm.pairName(pair) << ", joint " << j;
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 32);
}

}  // namespace
}  // namespace srw
