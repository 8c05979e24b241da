// The capture planner's failure statuses not provoked elsewhere:
// start_in_collision, handle_penetrates (a tool link inside the base) and
// no_path_within_budget, each on
// the reference robot with a case built so that the status follows from the
// geometry alone. The geometry is checked independently of the planner (core
// kinematics and simple point-segment distances, and the collision library
// on a model of its own), so each test fails if the planner answered anything
// else.
//
// The elbow fold. Joints 2 and 3 of an arm turn about parallel axes (link
// frame -y), and link 1's capsule ends on joint 2's axis (the shoulder). With
// joint 3 near +-180 deg link 3 folds back along link 2 and passes within a
// couple of centimetres of the shoulder, so link 1 and link 3 (a checked
// arm-self pair: not adjacent, not in the robot file's allowed pairs)
// overlap. Their distance depends on joint 3 alone: joint 2 turns link 3
// about an axis through the shoulder point, and joint 1 moves both. So a
// band of joint 3 around 180 deg is in collision whatever the other joints.
// The first test starts in that band; the third starts beyond it (the
// stowed elbow written as -142 + 360 deg, with planning bounds wide enough
// to admit it) while every grasp of the reference target lies before it,
// so no path exists.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "collision/clearance.hpp"
#include "collision/target_file.hpp"
#include "core/kinematics.hpp"
#include "core/robot_file.hpp"
#include "core/state_file.hpp"
#include "planning/capture_planner.hpp"
#include "tests/support/temporary_directory.hpp"
#include "tests/support/reference_capture.hpp"
#include "tests/support/reference_robot.hpp"
#include "tests/support/wall_time.hpp"

namespace srw {
namespace {

constexpr double kPi = 3.14159265358979323846;

const Model& robot() { return testing::referenceRobot(); }
const RobotState& stowed() { return testing::stowedState(); }
const CaptureTarget& referenceTarget() { return testing::referenceCaptureTarget(); }

int bodyIndex(const Model& model, const std::string& name) {
  for (std::size_t b = 0; b < model.bodies.size(); ++b)
    if (model.bodies[b].name == name) return static_cast<int>(b);
  ADD_FAILURE() << "no body " << name;
  return 0;
}

// Joint index (into the joint vector; configuration index 7 + it) of link
// `link` (1-based) of arm `arm`.
int jointOf(const Model& model, int arm, int link) { return model.arms[arm].first_joint + link - 1; }

Vec3 pointInWorld(const Data& data, int body, const Vec3& p_L) { return data.R_IL[body] * p_L + data.p_IL[body]; }

double pointSegmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + s * ab)).norm();
}

// An upper bound on the signed distance between link 1's and link 3's
// capsules of arm 1 (core kinematics and the model's shapes, no collision
// library): the end of link 1's segment is a point of link 1's capsule core.
double elbowFoldBound(const VecX& q) {
  const Model& model = robot();
  Data data(model);
  forwardKinematics(model, data, q);
  const int link1 = bodyIndex(model, "arm1/link1"), link3 = bodyIndex(model, "arm1/link3");
  const CollisionShape& c1 = model.bodies[link1].collision.at(0);
  const CollisionShape& c3 = model.bodies[link3].collision.at(0);
  EXPECT_EQ(c1.type, CollisionShape::Type::Capsule);
  EXPECT_EQ(c3.type, CollisionShape::Type::Capsule);
  const Vec3 shoulder = pointInWorld(data, link1, c1.to);
  return pointSegmentDistance(shoulder, pointInWorld(data, link3, c3.from), pointInWorld(data, link3, c3.to)) -
         c1.radius - c3.radius;
}

// The signed distance of one named pair, by the collision library.
double pairDistanceOf(const CollisionModel& cm, CollisionData& cd, const VecX& q, const std::string& a,
                      const std::string& b) {
  const int pair = cm.pairIndex(cm.objectIndex(a), cm.objectIndex(b));
  EXPECT_GE(pair, 0) << a << " - " << b << " is not a checked pair";
  if (pair < 0) return 0.0;
  updatePlacements(cm, cd, q);
  return pairDistance(cm, cd, pair).distance;
}

RobotState withJoint(const RobotState& state, int joint, double value) {
  RobotState s = state;
  s.q[7 + joint] = value;
  return s;
}

// ------------------------------------------------------------ start_in_collision

// Arm 1 of the stowed posture with its elbow folded to 177.6 deg (inside
// the default planning bounds of +-180 deg): link 3 lies back along link 2
// and through link 1 (the elbow fold above). The target (the reference
// cube, 2.9 m out) is far from every link, so the planner's first check
// (target overlap) passes and the second must report the self-collision.
TEST(CapturePlannerStatuses, StartWithTheElbowFoldedIntoTheShoulderIsStartInCollision) {
  const Model& model = robot();
  const RobotState start = withJoint(stowed(), jointOf(model, 0, 3), 3.10);

  // Independently: link 1 and link 3 overlap (by more than a centimetre).
  EXPECT_LT(elbowFoldBound(start.q), -0.01);
  // The collision library, on a model of its own: in collision, at a pair of
  // two robot bodies, and the target clear of the robot.
  const CollisionModel cm(model, {targetWorldObject(referenceTarget().geometry)});
  CollisionData cd(cm);
  EXPECT_TRUE(inCollision(cm, cd, start.q));
  EXPECT_LT(pairDistanceOf(cm, cd, start.q, "arm1/link1", "arm1/link3"), 0.0);
  const ClearanceResult r = clearance(cm, cd, start.q);
  ASSERT_GE(r.minimum.pair, 0);
  ASSERT_LT(r.minimum.distance, 0.0);
  const CollisionPair& deepest = cm.pairs()[r.minimum.pair];
  EXPECT_GE(cm.objects()[deepest.first].body, 0);
  EXPECT_GE(cm.objects()[deepest.second].body, 0);
  EXPECT_GT(r.category(PairCategory::ArmWorld).distance, 0.0);
  EXPECT_GT(r.category(PairCategory::BaseWorld).distance, 0.0);

  CapturePlannerOptions options;
  options.seed = 1;
  const CapturePlan plan = planCapture(model, referenceTarget(), start, options);
  EXPECT_EQ(plan.status, PlanStatus::StartInCollision) << planStatusName(plan.status) << ": " << plan.message;
  EXPECT_FALSE(plan.trajectory);
  EXPECT_FALSE(plan.fallback);
  // It names the deepest pair (the planner's minimum over the same pairs).
  EXPECT_NE(plan.message.find("collision"), std::string::npos) << plan.message;
  EXPECT_NE(plan.message.find(cm.pairName(r.minimum.pair)), std::string::npos)
      << plan.message << " (deepest pair: " << cm.pairName(r.minimum.pair) << ")";
  // Nothing after the start check ran.
  EXPECT_EQ(plan.grasp_joints.size(), 0);
  EXPECT_EQ(plan.pregrasp_joints.size(), 0);
  EXPECT_TRUE(plan.sampled_path.empty());
  EXPECT_EQ(plan.unreachable_arm, -1);
}

// Arm 1's shoulder turned down to -170 deg: link 2 runs back into the base's
// top (the shoulder is 0.79 m up, the cylinder's radius 0.70 m, link 2
// descends 0.17 m per metre). The pair reported is then one with the base.
TEST(CapturePlannerStatuses, StartWithAnArmInTheBaseIsStartInCollision) {
  const Model& model = robot();
  const RobotState start = withJoint(stowed(), jointOf(model, 0, 2), -170.0 * kPi / 180.0);

  const CollisionModel cm(model, {targetWorldObject(referenceTarget().geometry)});
  CollisionData cd(cm);
  EXPECT_LT(pairDistanceOf(cm, cd, start.q, "base", "arm1/link2"), 0.0);
  const ClearanceResult r = clearance(cm, cd, start.q);
  ASSERT_LT(r.minimum.distance, 0.0);
  EXPECT_GT(r.category(PairCategory::ArmWorld).distance, 0.0);
  EXPECT_GT(r.category(PairCategory::BaseWorld).distance, 0.0);

  CapturePlannerOptions options;
  options.seed = 1;
  const CapturePlan plan = planCapture(model, referenceTarget(), start, options);
  EXPECT_EQ(plan.status, PlanStatus::StartInCollision) << planStatusName(plan.status) << ": " << plan.message;
  EXPECT_FALSE(plan.trajectory);
  EXPECT_NE(plan.message.find(cm.pairName(r.minimum.pair)), std::string::npos)
      << plan.message << " (deepest pair: " << cm.pairName(r.minimum.pair) << ")";
  EXPECT_NE(plan.message.find("base"), std::string::npos) << plan.message;
}

// ------------------------------------------------------------ grasp_in_collision

// A small box in front of the base's +x face with arm 1's handle 0.1 m off
// that face and an approach pointing away from the base (+x). The tool
// frame is link 7's frame moved to the tool point, so at the grasp link 7's
// whole capsule (0.3 m from its hinge to the tool point, along the tool
// axis) is fixed by the handle alone, whatever the joints: it reaches 0.2 m
// back into the base. Every grasp posture therefore has link 7 inside the
// base (a checked pair; only link 7 - target is allowed at the grasp),
// while the pose itself is within arm 1's reach (the shoulder is ~1.1 m
// from link 7's hinge).
constexpr const char* kGraspThroughTheBase = R"(format: srw-target/1
name: target
pose: {position: [1.1, 0.0, -0.3], attitude_rpy_deg: [0, 0, 0]}
box: {size: [0.4, 0.4, 0.4]}
mass: 50.0
inertia: {about: com, diagonal: [1.3333333333, 1.3333333333, 1.3333333333]}
handles:
  - {arm: arm1, point: [-0.35, 0.0, 0.0], approach: [1, 0, 0], tool_x: [0, 0, 1], standoff: 0.15}
)";

TEST(CapturePlannerStatuses, HandleWhoseToolLinkMustBeInsideTheBaseIsRefused) {
  const Model& model = robot();
  const testing::TemporaryDirectory dir("srw_test_grasp_in_collision");
  const CaptureTarget target = loadCaptureTarget(model, dir.write("target.yaml", kGraspThroughTheBase));
  ASSERT_EQ(target.handles.size(), 1u);
  const Handle& handle = target.handles.front();
  ASSERT_EQ(handle.arm, 0);

  // Link 7's capsule at the grasp, from the grasp frame alone.
  const Eigen::Isometry3d G = target.graspPose(handle);
  const int link7 = model.arms[0].bodies.back();
  const CollisionShape& tool_capsule = model.bodies[link7].collision.at(0);
  const Vec3 p_ILink7 = G.translation() - G.linear() * model.arms[0].p_LTool;
  const Vec3 a_I = G.linear() * tool_capsule.from + p_ILink7, b_I = G.linear() * tool_capsule.to + p_ILink7;
  // The base is placed by the planner with the start attitude and the system
  // centre of mass fixed: only arm 1 moves, so the base moves by at most
  // (arm 1's mass / total mass) x (the most an arm 1 centre of mass can
  // move: twice its farthest distance from the mount, bounded by the joint
  // offsets beyond the mount plus the largest centre-of-mass offset).
  const std::vector<int>& arm1 = model.arms[0].bodies;
  double arm_mass = 0.0, reach = 0.0, com_offset = 0.0;
  for (std::size_t i = 0; i < arm1.size(); ++i) {
    const Body& body = model.bodies[arm1[i]];
    arm_mass += body.mass;
    if (i > 0) reach += body.p_PJ.norm();
    com_offset = std::max(com_offset, body.p_LCm.norm());
  }
  const double recoil = arm_mass * 2.0 * (reach + com_offset) / model.total_mass;
  // How deep the deeper end of link 7's segment is inside the base cylinder
  // at the start pose of the base.
  const Mat3 R_IB = baseRotation(stowed().q);
  const Vec3 p_IB = stowed().q.head<3>();
  const CollisionShape& base_shape = model.bodies[0].collision.at(0);
  ASSERT_EQ(base_shape.type, CollisionShape::Type::Cylinder);
  auto depthInBase = [&](const Vec3& p_I) {
    const Vec3 p_B = R_IB.transpose() * (p_I - p_IB) - base_shape.center;
    const double axial = p_B.dot(base_shape.axis);
    const double radial = (p_B - axial * base_shape.axis).norm();
    return std::min(0.5 * base_shape.length - std::abs(axial), base_shape.radius - radial);
  };
  const double depth = std::max(depthInBase(a_I), depthInBase(b_I));
  EXPECT_GT(depth, recoil + 0.02) << "link 7's hinge " << depth << " m inside the base, recoil bound " << recoil << " m";
  EXPECT_LT(depthInBase(G.translation()), -0.05);  // the tool point itself is outside

  // The start is clear (the planner cannot stop earlier).
  const CollisionModel cm(model, {targetWorldObject(target.geometry)});
  CollisionData cd(cm);
  EXPECT_GT(clearance(cm, cd, stowed().q).minimum.distance, 0.0);

  CapturePlannerOptions options;
  options.seed = 1;
  const CapturePlan plan = planCapture(model, target, stowed(), options);
  // Link 7's pose at the grasp is fixed by the grasp frame alone, so the
  // handle is refused before any posture is searched, naming it.
  EXPECT_EQ(plan.status, PlanStatus::HandlePenetrates) << planStatusName(plan.status) << ": " << plan.message;
  EXPECT_FALSE(plan.trajectory);
  EXPECT_EQ(plan.unreachable_arm, 0);
  EXPECT_EQ(plan.out_of_reach, 0.0);
  EXPECT_NE(plan.message.find("arm1"), std::string::npos) << plan.message;
  EXPECT_NE(plan.message.find("inside base"), std::string::npos) << plan.message;
  // No goal was searched, so no sampling ran.
  EXPECT_EQ(plan.grasp_joints.size(), 0);
  EXPECT_TRUE(plan.grasp_sets.empty());
  EXPECT_TRUE(plan.sampled_path.empty());
  EXPECT_EQ(plan.sampling.tree_states, 0);
}

// ------------------------------------------------------------ no_path_within_budget

// The reference capture from the stowed posture with arm 1's elbow written
// as -142 + 360 = 218 deg (the same posture; the planning bounds widened to
// +-223.6 deg to admit it). The sampling stage plans in the joint box, where
// 218 deg and -142 deg are different points: from 218 deg every path to a
// grasp posture (a nearly straight elbow, well below 180 deg) crosses the
// fold band around 180 deg, which collides whatever the other joints. No path
// exists, so the status cannot depend on the machine's speed; the time
// budget only bounds how long the search runs.
//
// Why not simply the reference capture with a tiny budget: the sampling
// stage gets max(0.05 s, half of what is left), and RRTConnect solves the
// reference capture in well under a millisecond (a handful of states), so
// no budget starves it; and the goal stage does not look at the budget.
TEST(CapturePlannerStatuses, StartBeyondTheElbowFoldFromEveryGraspIsNoPathWithinBudget) {
  const Model& model = robot();
  const int elbow = jointOf(model, 0, 3);
  const double stowed_elbow = stowed().q[7 + elbow];
  ASSERT_LT(stowed_elbow, 0.0);
  const RobotState start = withJoint(stowed(), elbow, stowed_elbow + 2.0 * kPi);
  const double band = 0.1;  // [rad] half-width of the fold band checked below

  // The same posture as the stowed one (to the kinematics and the collision
  // library), so the start itself is fine.
  {
    Data a(model), b(model);
    forwardKinematics(model, a, stowed().q);
    forwardKinematics(model, b, start.q);
    for (std::size_t body = 0; body < model.bodies.size(); ++body)
      EXPECT_LT((a.p_IL[body] - b.p_IL[body]).norm(), 1e-12);
  }
  const CollisionModel cm(model, {targetWorldObject(referenceTarget().geometry)});
  CollisionData cd(cm);
  EXPECT_FALSE(inCollision(cm, cd, start.q));
  EXPECT_GT(start.q[7 + elbow], kPi + band);

  // The fold band collides whatever the other joints: arm 1's elbow across
  // [180 - 5.7, 180 + 5.7] deg with every other joint random.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> any(-kPi, kPi);
  for (int k = 0; k <= 20; ++k) {
    const double elbow_angle = kPi - band + 2.0 * band * k / 20;
    for (int trial = 0; trial < 20; ++trial) {
      VecX q = start.q;
      for (int j = 0; j < model.nj; ++j) q[7 + j] = any(rng);
      q[7 + elbow] = elbow_angle;
      EXPECT_LT(elbowFoldBound(q), 0.0) << "elbow " << elbow_angle;
      EXPECT_LT(pairDistanceOf(cm, cd, q, "arm1/link1", "arm1/link3"), 0.0) << "elbow " << elbow_angle;
    }
  }

  CapturePlannerOptions options;
  options.seed = 1;
  options.default_position_limit = stowed_elbow + 2.0 * kPi + 0.1;  // 223.6 deg: admits the start
  // [s]: the search would find nothing in any time. The budget covers the
  // whole call, so it must leave the goal stage (~0.1 s alone) room on a
  // loaded machine: with 0.2 s the goal stage ran out under load 10.
  options.time_budget = testing::wallTimeBudget(2.0);
  const CapturePlan plan = planCapture(model, referenceTarget(), start, options);
  EXPECT_EQ(plan.status, PlanStatus::NoPathWithinBudget) << planStatusName(plan.status) << ": " << plan.message;
  EXPECT_FALSE(plan.trajectory);
  EXPECT_TRUE(plan.sampled_path.empty());
  EXPECT_FALSE(plan.sampling.solved);
  // OMPL's own word for it: RRTConnect's closest approach ("Approximate
  // solution"), or "Timeout" from a planner without one; never exact.
  EXPECT_TRUE(plan.sampling.status == "Approximate solution" || plan.sampling.status == "Timeout")
      << plan.sampling.status;
  EXPECT_NE(plan.message.find("no path"), std::string::npos) << plan.message;
  // The goal stage ran to the end: a pre-grasp was found, on the other side
  // of the band from the start (which is what makes the path impossible),
  // and the sampler searched.
  ASSERT_EQ(plan.pregrasp_joints.size(), model.nj);
  EXPECT_LT(plan.pregrasp_joints[elbow], kPi - band);
  EXPECT_LT(plan.grasp_joints[elbow], kPi - band);
  EXPECT_GT(plan.sampling.tree_states, 2);
  EXPECT_GT(plan.sampling.validity_checks, 0);

  // Control: the same options from the stowed posture as the file writes it
  // (elbow -142 deg, on the grasps' side of the band) find a path, so it is
  // the start's side of the band, not the options, that leaves none. (One
  // Ipopt iteration: the outcome after sampling does not matter here.)
  CapturePlannerOptions control = options;
  control.time_budget = testing::wallTimeBudget(20.0);
  control.optimizer.max_iterations = 1;
  const CapturePlan reachable = planCapture(model, referenceTarget(), stowed(), control);
  EXPECT_NE(reachable.status, PlanStatus::NoPathWithinBudget) << reachable.message;
  EXPECT_TRUE(reachable.sampling.solved) << planStatusName(reachable.status) << ": " << reachable.message;
  EXPECT_EQ(reachable.sampling.status, "Exact solution");
}

}  // namespace
}  // namespace srw

namespace srw {
namespace {

// --time-budget bounds the whole call, not the stages that used to count
// it: budgets far below what the reference capture needs (about 2 s of CPU)
// end in time_budget_exceeded (or, in the sampling stage,
// no_path_within_budget), naming the stage, within a slack of one stage
// step (an Ipopt iteration, a control instant) that a loaded machine may
// stretch. Without the shared deadline the goal stage, the verification
// and the execution check ran past any budget.
TEST(CapturePlannerStatuses, TimeBudgetBoundsTheWholeCall) {
  for (double budget : {0.02, 0.2, 0.6}) {
    CapturePlannerOptions options;
    options.time_budget = budget;
    const CapturePlan plan = planCapture(robot(), referenceTarget(), stowed(), options);
    SCOPED_TRACE("budget " + std::to_string(budget) + " s: " + planStatusName(plan.status) + ": " + plan.message);
    // A machine fast enough to plan within the budget keeps it too.
    const bool planned_within_budget = plan.status == PlanStatus::Success && plan.times.total <= budget;
    EXPECT_TRUE(plan.status == PlanStatus::TimeBudgetExceeded || plan.status == PlanStatus::NoPathWithinBudget ||
                planned_within_budget);
    if (plan.status == PlanStatus::TimeBudgetExceeded) {
      EXPECT_NE(plan.message.find("ran out in"), std::string::npos);
      EXPECT_EQ(plan.trajectory, nullptr);
    }
    EXPECT_LE(plan.times.total, budget + testing::kWallTimeScale * (0.5 + 0.5 * budget));
  }
}

}  // namespace
}  // namespace srw
