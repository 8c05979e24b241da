// The reference robot's collision model: which pairs are checked, the
// paper's stowed posture and the all-zero posture (collision-free; their
// per-category clearances are printed for the note), postures built to
// collide, the broad phase against exhaustive evaluation and against FCL's
// own broad phase, allowed pairs, and use from two threads.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <thread>

#include <fcl/narrowphase/distance.h>

#include "collision/clearance.hpp"
#include "collision/target_file.hpp"
#include "core/kinematics.hpp"
#include "core/robot_file.hpp"
#include "core/state_file.hpp"
#include "tests/support/random_state.hpp"

namespace srw {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

Model referenceRobot() { return loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml"); }

CollisionModel referenceWithTarget(const Model& model) {
  return CollisionModel(model, {targetWorldObject(loadTargetFile(SRW_DATA_DIR "/targets/reference.yaml"))});
}

VecX stowed(const Model& model) { return loadStateFile(model, SRW_DATA_DIR "/states/paper_initial.yaml").q; }

// Every checked pair evaluated, no broad phase: the reference answer.
ClearanceResult exhaustive(const CollisionModel& cm, CollisionData& cd, const VecX& q) {
  updatePlacements(cm, cd, q);
  ClearanceResult result;
  for (std::size_t p = 0; p < cm.pairs().size(); ++p) {
    const PairDistance d = pairDistance(cm, cd, static_cast<int>(p));
    PairDistance& best = result.by_category[static_cast<int>(cm.pairs()[p].category)];
    if (d.distance < best.distance) best = d;
    if (d.distance < result.minimum.distance) result.minimum = d;
  }
  return result;
}

// FCL's own distance for a pair at the current placements (independent narrow phase).
double fclDistance(const CollisionModel& cm, CollisionData& cd, int pair) {
  const CollisionPair& p = cm.pairs()[pair];
  updateFclObject(cm, cd, p.first);
  updateFclObject(cm, cd, p.second);
  fcl::DistanceRequestd request(true, true);
  fcl::DistanceResultd result;
  result.clear();
  fcl::distance(cd.fcl_objects[p.first].get(), cd.fcl_objects[p.second].get(), request, result);
  return result.min_distance;
}

void printTable(const char* title, const CollisionModel& cm, const ClearanceResult& r) {
  std::printf("%s: minimum %.4f m (%s)\n", title, r.minimum.distance, cm.pairName(r.minimum.pair).c_str());
  for (int c = 0; c < kPairCategoryCount; ++c)
    std::printf("  %-10s %8.4f m  %s\n", pairCategoryName(static_cast<PairCategory>(c)), r.by_category[c].distance,
                cm.pairName(r.by_category[c].pair).c_str());
}

TEST(ReferenceCollisionModel, ChecksThePairsTheSpecSays) {
  const Model model = referenceRobot();
  const CollisionModel cm = referenceWithTarget(model);
  // 1 base cylinder + 3 x 7 link capsules + the target.
  ASSERT_EQ(cm.objects().size(), 23u);
  int count[kPairCategoryCount] = {};
  for (const CollisionPair& p : cm.pairs()) ++count[static_cast<int>(p.category)];
  // Counted by hand: arm-arm 3 arm pairs x 7 x 7 links; arm-self per arm
  // C(7,2) = 21 minus 6 adjacent minus 3 allowed wrist pairs; arm-base 3 x 6
  // (link 1 shares its joint with the base); arm-world 21; base-world 1.
  EXPECT_EQ(count[static_cast<int>(PairCategory::ArmArm)], 147);
  EXPECT_EQ(count[static_cast<int>(PairCategory::ArmSelf)], 36);
  EXPECT_EQ(count[static_cast<int>(PairCategory::ArmBase)], 18);
  EXPECT_EQ(count[static_cast<int>(PairCategory::ArmWorld)], 21);
  EXPECT_EQ(count[static_cast<int>(PairCategory::BaseWorld)], 1);
  auto pair = [&](const char* a, const char* b) { return cm.pairIndex(cm.objectIndex(a), cm.objectIndex(b)); };
  // Never checked: sharing a joint, and the file's allowed pairs.
  EXPECT_EQ(pair("base", "arm2/link1"), -1);
  EXPECT_EQ(pair("arm2/link3", "arm2/link4"), -1);
  EXPECT_EQ(pair("arm3/link4", "arm3/link6"), -1);
  EXPECT_EQ(pair("arm1/link3", "arm1/link5"), -1);
  EXPECT_EQ(pair("arm1/link5", "arm1/link7"), -1);
  // Checked.
  EXPECT_GE(pair("base", "arm2/link2"), 0);
  EXPECT_GE(pair("arm1/link3", "arm1/link6"), 0);
  EXPECT_GE(pair("arm1/link1", "arm3/link1"), 0);
  EXPECT_GE(pair("base", "target"), 0);
  EXPECT_EQ(cm.pairName(pair("arm1/link7", "target")), "arm1/link7 - target");
}

TEST(ReferenceCollisionModel, StowedAndZeroPosturesAreFree) {
  const Model model = referenceRobot();
  const CollisionModel cm = referenceWithTarget(model);
  CollisionData cd(cm);
  for (const auto& [name, q] : {std::make_pair("stowed (paper's initial state)", stowed(model)),
                                std::make_pair("all-zero posture", neutralConfiguration(model))}) {
    SCOPED_TRACE(name);
    EXPECT_FALSE(inCollision(cm, cd, q));
    const ClearanceResult r = clearance(cm, cd, q);
    printTable(name, cm, r);
    EXPECT_GT(r.minimum.distance, 0.0);
    for (int c = 0; c < kPairCategoryCount; ++c) EXPECT_GE(r.by_category[c].pair, 0);
    // The broad phase changes nothing: the same minima as every pair evaluated.
    const ClearanceResult all = exhaustive(cm, cd, q);
    for (int c = 0; c < kPairCategoryCount; ++c) {
      EXPECT_EQ(r.by_category[c].pair, all.by_category[c].pair);
      EXPECT_EQ(r.by_category[c].distance, all.by_category[c].distance);
    }
    std::printf("  (broad phase: %d of %zu pairs evaluated)\n", r.pairs_evaluated, cm.pairs().size());
    EXPECT_LT(r.pairs_evaluated, static_cast<int>(cm.pairs().size()) / 4);
    EXPECT_TRUE(isClearAbove(cm, cd, q, 0.5 * r.minimum.distance));
    EXPECT_FALSE(isClearAbove(cm, cd, q, 1.01 * r.minimum.distance));
  }
}

TEST(ReferenceCollisionModel, PosturesBuiltToCollideNameTheRightPair) {
  const Model model = referenceRobot();
  const CollisionModel cm = referenceWithTarget(model);
  CollisionData cd(cm);
  const VecX zero = neutralConfiguration(model);
  auto checkNamed = [&](const VecX& q, PairCategory category, const std::vector<std::string>& allowed_names) {
    EXPECT_TRUE(inCollision(cm, cd, q));
    EXPECT_FALSE(isClearAbove(cm, cd, q, 0.0));
    const ClearanceResult r = clearance(cm, cd, q);
    const PairDistance& worst = r.category(category);
    ASSERT_GE(worst.pair, 0);
    EXPECT_LT(worst.distance, -0.02);
    EXPECT_NE(std::find(allowed_names.begin(), allowed_names.end(), cm.pairName(worst.pair)), allowed_names.end())
        << "named " << cm.pairName(worst.pair);
    // FCL, independently, sees that pair overlapping too.
    EXPECT_LT(fclDistance(cm, cd, worst.pair), 0.0);
  };
  {
    SCOPED_TRACE("arm 1 folded into arm 2");
    VecX q = zero;
    q.segment<3>(7) = Vec3(40, -40, -45) * kDegree;  // arm 1 joints 1-3: swung towards arm 2, pitched in
    checkNamed(q, PairCategory::ArmArm, {"arm1/link3 - arm2/link2"});
    const ClearanceResult r = clearance(cm, cd, q);
    EXPECT_GT(r.category(PairCategory::ArmBase).distance, 0.0);  // only the arms touch
  }
  {
    SCOPED_TRACE("a boom into the base");
    VecX q = zero;
    q[8] = -120 * kDegree;  // arm 1 joint 2: the boom pitched back into the base
    checkNamed(q, PairCategory::ArmBase, {"base - arm1/link2", "base - arm1/link3"});
  }
  {
    SCOPED_TRACE("the tool into the target");
    // All-zero posture, the target moved so that arm 1's tool capsule (its
    // end at x = 3.27, z = 0.7328) dips 0.117 m into the cube's top face.
    WorldObject target = targetWorldObject(loadTargetFile(SRW_DATA_DIR "/targets/reference.yaml"));
    target.shape.center = Vec3(3.27, 0.0, 0.35);
    const CollisionModel moved(model, {target});
    CollisionData cd_moved(moved);
    const ClearanceResult r = clearance(moved, cd_moved, zero);
    EXPECT_EQ(moved.pairName(r.minimum.pair), "arm1/link7 - target");
    EXPECT_EQ(r.minimum.pair, r.category(PairCategory::ArmWorld).pair);
    // Axis 0.1172 m below the top face (z = 0.85) plus the 0.05 m radius.
    EXPECT_NEAR(r.minimum.distance, -(0.85 - 0.7328) - 0.05, 1e-9);
    EXPECT_NEAR(r.minimum.p_IB.z(), 0.85, 1e-9);
    // A grasp allows the tool on its handle: then nothing else touches.
    const CollisionModel grasping = moved.withAllowedPairs({{"arm1/link7", "target"}});
    EXPECT_EQ(grasping.pairs().size(), moved.pairs().size() - 1);
    EXPECT_TRUE(inCollision(moved, cd_moved, zero));
    EXPECT_FALSE(inCollision(grasping, cd_moved, zero));  // the same workspace serves both
    EXPECT_THROW(moved.withAllowedPairs({{"arm1/link9", "target"}}), std::invalid_argument);
  }
}

TEST(ReferenceCollisionModel, AdjacentAndAllowedPairsOverlapButAreNotReported) {
  // At zero, consecutive links overlap at their shared joint and the
  // allowed wrist pairs overlap by design (the spec's reason to allow them):
  // FCL sees them overlap, the checker does not report them.
  const Model model = referenceRobot();
  const CollisionModel cm(model);
  CollisionData cd(cm);
  const VecX zero = neutralConfiguration(model);
  EXPECT_FALSE(inCollision(cm, cd, zero));
  // A model with every object pair checked but world ones: build it from a
  // robot without allowed pairs and compare.
  Model unrestricted = model;
  for (Arm& arm : unrestricted.arms) arm.allowed_collisions.clear();
  const CollisionModel all(unrestricted);
  CollisionData cd_all(all);
  EXPECT_EQ(all.pairs().size(), cm.pairs().size() + 9);
  const ClearanceResult r = clearance(all, cd_all, zero);
  // Straight wrist: links 4 and 6 are collinear, 0.1 m apart end to end,
  // radii 0.06 each (links 5-7: -0.01; links 3-5: +0.02).
  EXPECT_NEAR(r.minimum.distance, 0.1 - 0.06 - 0.06, 1e-9);
  const std::string worst = all.pairName(r.minimum.pair);
  EXPECT_TRUE(worst == "arm1/link4 - arm1/link6" || worst == "arm2/link4 - arm2/link6" ||
              worst == "arm3/link4 - arm3/link6")
      << worst;
  EXPECT_EQ(r.minimum.pair, r.category(PairCategory::ArmSelf).pair);
  // Adjacent pairs overlap (FCL) but exist in neither model.
  updatePlacements(cm, cd, zero);
  const int l2 = cm.objectIndex("arm2/link2"), l3 = cm.objectIndex("arm2/link3");
  EXPECT_EQ(cm.pairIndex(l2, l3), -1);
  EXPECT_EQ(all.pairIndex(l2, l3), -1);
  const Capsule c2 = cd.placed[l2].capsule, c3 = cd.placed[l3].capsule;
  EXPECT_LT(capsuleCapsuleDistance(c2, c3).distance, 0.0);
}

TEST(ReferenceCollisionModel, BroadPhaseMatchesExhaustiveAndFclOnRandomPostures) {
  const Model model = referenceRobot();
  const CollisionModel cm = referenceWithTarget(model);
  CollisionData cd(cm);
  std::mt19937 rng(41);
  std::normal_distribution<double> noise(0.0, 0.7);
  const VecX start = stowed(model);
  int collisions = 0, compared_with_fcl = 0;
  for (int trial = 0; trial < 300; ++trial) {
    VecX q = trial % 2 ? start : neutralConfiguration(model);
    for (int j = 0; j < model.nj; ++j) q[7 + j] += noise(rng);
    const ClearanceResult r = clearance(cm, cd, q);
    const ClearanceResult all = exhaustive(cm, cd, q);
    for (int c = 0; c < kPairCategoryCount; ++c) ASSERT_EQ(r.by_category[c].distance, all.by_category[c].distance);
    ClearanceOptions overall_only;
    overall_only.per_category = false;
    EXPECT_EQ(clearance(cm, cd, q, overall_only).minimum.distance, all.minimum.distance);
    const bool colliding = inCollision(cm, cd, q);
    EXPECT_EQ(colliding, all.minimum.distance < 0.0);
    for (double margin : {0.0, 0.05, 0.2}) EXPECT_EQ(isClearAbove(cm, cd, q, margin), all.minimum.distance >= margin);
    collisions += colliding;
    // FCL's tree and narrow phase agree away from contact (its GJK is off by
    // up to a few mm on capsule-cylinder and capsule-box pairs).
    if (std::abs(all.minimum.distance) > 5e-3) {
      EXPECT_EQ(inCollisionFclBroadphase(cm, cd, q), colliding) << "minimum " << all.minimum.distance;
      ++compared_with_fcl;
    }
  }
  EXPECT_GT(collisions, 30);
  EXPECT_LT(collisions, 270);
  EXPECT_GT(compared_with_fcl, 250);
}

TEST(ReferenceCollisionModel, TwoThreadsWithTheirOwnWorkspacesAgreeWithOne) {
  const Model model = referenceRobot();
  const CollisionModel cm = referenceWithTarget(model);
  std::mt19937 rng(42);
  std::vector<VecX> postures;
  for (int k = 0; k < 400; ++k) postures.push_back(testing::randomConfiguration(model, rng));
  std::vector<double> serial(postures.size());
  {
    CollisionData cd(cm);
    for (std::size_t k = 0; k < postures.size(); ++k) serial[k] = clearance(cm, cd, postures[k]).minimum.distance;
  }
  std::vector<double> parallel(postures.size());
  auto work = [&](std::size_t first) {
    CollisionData cd(cm);  // made inside the thread, concurrently with the other
    for (int repeat = 0; repeat < 3; ++repeat)
      for (std::size_t k = first; k < postures.size(); k += 2) parallel[k] = clearance(cm, cd, postures[k]).minimum.distance;
  };
  std::thread a(work, 0), b(work, 1);
  a.join();
  b.join();
  for (std::size_t k = 0; k < postures.size(); ++k) EXPECT_EQ(parallel[k], serial[k]);
}

TEST(ReferenceCollisionModel, MisuseThrows) {
  const Model model = referenceRobot();
  const CollisionModel cm(model);
  const CollisionModel other(model);
  CollisionData cd(cm);
  EXPECT_THROW(inCollision(cm, cd, VecX::Zero(5)), std::invalid_argument);
  EXPECT_THROW(inCollision(other, cd, neutralConfiguration(model)), std::invalid_argument);
  EXPECT_THROW(isClearAbove(cm, cd, neutralConfiguration(model), -0.1), std::invalid_argument);
  WorldObject bad;
  bad.name = "base";  // clashes with the base's object
  bad.shape.type = CollisionShape::Type::Sphere;
  bad.shape.radius = 0.1;
  EXPECT_THROW(CollisionModel(model, {bad}), std::invalid_argument);
  bad.name = "ball";
  bad.shape.radius = -0.1;
  EXPECT_THROW(CollisionModel(model, {bad}), std::invalid_argument);
}

}  // namespace
}  // namespace srw
