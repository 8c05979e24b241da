#include "planning/capture_stages.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "core/kinematics.hpp"
#include "core/parallel.hpp"
#include "core/rotation.hpp"
#include "planning/configuration_checker.hpp"

namespace srw {

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A reference for the optimiser's warm start: the sampled polyline over
// [0, t_switch] and the approach polyline over [t_switch, T], each traversed
// by arc length with a minimum-jerk profile (rest at both ends of a phase).
class PhasedPolyline : public JointPath {
 public:
  PhasedPolyline(std::vector<VecX> first, std::vector<VecX> second, double t_switch, double duration)
      : phases_{std::move(first), std::move(second)}, t_switch_(t_switch), duration_(duration) {}
  double duration() const override { return duration_; }
  void evaluate(double t, VecX& position, VecX& rate, VecX& acceleration) const override {
    const int phase = t <= t_switch_ ? 0 : 1;
    const double begin = phase == 0 ? 0.0 : t_switch_, end = phase == 0 ? t_switch_ : duration_;
    const double tau = std::clamp((t - begin) / std::max(end - begin, 1e-12), 0.0, 1.0);
    const double s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
    position = along(phases_[phase], s);
    rate.setZero(position.size());
    acceleration.setZero(position.size());
  }
  std::vector<double> knotTimes() const override { return {0.0, t_switch_, duration_}; }
  std::unique_ptr<JointPath> timeScaled(double factor) const override {
    return std::make_unique<PhasedPolyline>(phases_[0], phases_[1], t_switch_ * factor, duration_ * factor);
  }

 private:
  static VecX along(const std::vector<VecX>& points, double s) {
    if (points.size() == 1) return points.front();
    std::vector<double> cumulative{0.0};
    for (std::size_t i = 1; i < points.size(); ++i)
      cumulative.push_back(cumulative.back() + (points[i] - points[i - 1]).norm());
    const double target = s * cumulative.back();
    for (std::size_t i = 1; i < points.size(); ++i)
      if (target <= cumulative[i] || i + 1 == points.size()) {
        const double length = cumulative[i] - cumulative[i - 1];
        const double f = length > 0.0 ? std::clamp((target - cumulative[i - 1]) / length, 0.0, 1.0) : 1.0;
        return points[i - 1] + f * (points[i] - points[i - 1]);
      }
    return points.back();
  }
  std::vector<VecX> phases_[2];
  double t_switch_, duration_;
};

double maxJointTravel(const CaptureSetup& setup, const std::vector<VecX>& points) {
  VecX travel = VecX::Zero(setup.model->nj);
  for (std::size_t i = 1; i < points.size(); ++i) travel += (points[i] - points[i - 1]).cwiseAbs();
  return (travel.array() / setup.rate_limit.array()).maxCoeff();  // [s] at the rate limit
}

// The sampled path, then the approach.
std::vector<VecX> fallbackWaypoints(const GoalSet& goals, const SamplingResult& sampling) {
  std::vector<VecX> waypoints = sampling.path.waypoints;
  waypoints.insert(waypoints.end(), goals.approach_path.begin() + 1, goals.approach_path.end());
  return waypoints;
}

// Slows a path down until its torques (and rates) are within the limits
// times the safety factor. Torques scale as 1/s^2 (no gravity).
std::unique_ptr<JointPath> withinLimits(const CaptureSetup& setup, const JointPath& path, BaseMode mode,
                                        double& factor) {
  const Model& model = *setup.model;
  const CapturePlannerOptions& options = *setup.options;
  const TrajectorySamples s =
      sampleTrajectory(model, path, mode, setup.placement.R_IB, setup.placement.c_I, 4, 100, 1);
  const TrajectoryFigures f = trajectoryFigures(model, s, mode);
  factor = 1.0;
  for (std::size_t k = 0; k < s.time.size(); ++k) {
    factor = std::max(factor, (s.joint_rates[k].cwiseAbs().array() / setup.rate_limit.array()).maxCoeff());
    const VecX& tau = f.joint_torque[k];
    factor = std::max(
        factor, std::sqrt((tau.cwiseAbs().array() / (options.torque_safety * setup.torque_limit.array())).maxCoeff()));
    if (mode == BaseMode::Held)
      factor = std::max(factor, std::sqrt(f.base_torque_held[k].cwiseAbs().maxCoeff() /
                                          (options.torque_safety * options.base_torque_limit)));
  }
  factor *= 1.0 + 1e-9;
  return path.timeScaled(factor);
}

// Clearance instants (in the unscaled trajectory's time) that refine the
// grid where a checked motion came closer than `threshold` [m]: rows at a
// quarter, half and three quarters of every grid interval with such a sample
// and of its two neighbours, and at each such sample (none within a
// sixteenth of an interval of another). The grid points are a second or more
// apart, and a link can sweep through a corner of the target between two of
// them; a row at the deepest instant alone lets the next optimum pass
// through beside it.
//
// The caller passes the NLP margin, what the rows ask at the grid points: a
// sample closer than that sags between them, and the next optimum, pressed
// against the rows, sags there again. With the verification margin plus a
// resolution instead, refinement followed the sag one place per run (two-arm
// battery seed 777, case 4: five runs, each just inside the margin at
// another pair).
void refineCloseIntervals(const std::vector<double>& time, const std::vector<double>& per_sample, double threshold,
                          double factor, double duration, double grid_interval, std::vector<double>& instants) {
  const int intervals = static_cast<int>(std::lround(duration / grid_interval));
  std::vector<bool> refine(intervals, false);
  for (std::size_t k = 0; k < per_sample.size() && k < time.size(); ++k) {
    if (!(per_sample[k] < threshold)) continue;
    const int j = std::clamp(static_cast<int>(time[k] / factor / grid_interval), 0, intervals - 1);
    for (int i = std::max(0, j - 1); i <= std::min(intervals - 1, j + 1); ++i) refine[i] = true;
  }
  const auto add = [&](double t) {
    bool near = false;
    for (double existing : instants) near = near || std::abs(existing - t) < grid_interval / 16.0;
    if (!near && t > 0.0 && t < duration) instants.push_back(t);
  };
  for (int j = 0; j < intervals; ++j)
    if (refine[j])
      for (int quarter = 1; quarter <= 3; ++quarter) add((j + 0.25 * quarter) * grid_interval);
  for (std::size_t k = 0; k < per_sample.size() && k < time.size(); ++k)
    if (per_sample[k] < threshold) add(time[k] / factor);
}

// Another path to the pre-grasp: the sampling stage again with a seed
// derived from the plan's and from `attempt` (1, 2, ...: each call another
// path, and the plan still depends on its seed alone). OMPL's time is added
// to `time`.
std::optional<std::vector<VecX>> resample(const CaptureSetup& setup, const GoalSet& goals, unsigned attempt,
                                          double& time) {
  if (setup.deadline.remaining() <= 0.0) return std::nullopt;
  const CapturePlannerOptions& options = *setup.options;
  CollisionChecker checker(*setup.full, setup.placement.R_IB, setup.placement.c_I, setup.planning_margin,
                           options.resolution);
  SamplingPlannerOptions sampling;
  sampling.planner = options.planner;
  sampling.seed = options.seed * 2654435761u + attempt;
  sampling.time_budget = 0.25 * setup.deadline.remaining();
  const SamplingPlanResult other =
      planJointPath(checker, setup.bounds, setup.start_joints, goals.pregrasp_joints, sampling);
  time += other.planning_time + other.simplification_time;
  if (!other.solved) return std::nullopt;
  return other.waypoints;
}

constexpr double kDegreesPerRadian = 180.0 / 3.14159265358979323846;

std::string fixed(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

// Where an inverse-kinematics solve of several arms stopped: the arm whose
// tool stays farthest from its frame (position first) and its error
// (toolPoseError: [m; rad], in I), at the base pose the centre of mass
// gives; arm -1 when no arm has a frame.
struct ToolMiss {
  int arm = -1;
  Vec6 error = Vec6::Zero();
};
ToolMiss worstToolError(const CaptureSetup& setup, Data& data, BaseMotionData& base,
                        const std::vector<std::optional<Eigen::Isometry3d>>& frames, const VecX& joints) {
  const Model& model = *setup.model;
  const VecX q = configurationWithCenterOfMass(model, base, setup.placement.R_IB, setup.placement.c_I, joints);
  ToolMiss worst;
  for (std::size_t a = 0; a < frames.size(); ++a) {
    if (!frames[a]) continue;
    const Vec6 e = toolPoseError(model, data, static_cast<int>(a), *frames[a], q);
    if (worst.arm < 0 || e.head<3>().norm() > worst.error.head<3>().norm() ||
        (e.head<3>().norm() == worst.error.head<3>().norm() && e.tail<3>().norm() > worst.error.tail<3>().norm())) {
      worst.arm = static_cast<int>(a);
      worst.error = e;
    }
  }
  return worst;
}

// The same in words: "arm2's tool stays 0.0031 m and 1.2 deg from ...".
std::string worstToolMiss(const CaptureSetup& setup, Data& data, BaseMotionData& base,
                          const std::vector<std::optional<Eigen::Isometry3d>>& frames, const VecX& joints,
                          const std::string& frame_name) {
  const ToolMiss worst = worstToolError(setup, data, base, frames, joints);
  if (worst.arm < 0) return "no arm has a frame";
  return setup.model->arms[worst.arm].name + "'s tool stays " + fixed(worst.error.head<3>().norm(), 4) + " m and " +
         fixed(worst.error.tail<3>().norm() * kDegreesPerRadian, 2) + " deg from " + frame_name;
}

// The straight approach, computed from the grasp backwards: all tools move
// back along their approach directions together, 1 cm per step.
bool approachPath(const CaptureSetup& setup, Data& data, BaseMotionData& base, const VecX& grasp,
                  CollisionChecker& grasp_checker, CollisionChecker& full_checker, std::vector<VecX>& path,
                  std::string& problem) {
  const Model& model = *setup.model;
  const CaptureTarget& target = *setup.target;
  double longest = 0.0;
  for (const Handle& h : target.handles) longest = std::max(longest, h.standoff);
  const int steps = std::max(2, static_cast<int>(std::ceil(longest / 0.01)));
  std::vector<VecX> backwards{grasp};
  VecX joints = grasp;
  for (int k = 1; k <= steps; ++k) {
    std::vector<std::optional<Eigen::Isometry3d>> goals(model.arms.size());
    const double s = static_cast<double>(k) / steps;
    for (const Handle& h : target.handles) {
      Eigen::Isometry3d X = target.graspPose(h);
      X.translation() -= s * h.standoff * target.approachDirection(h);
      goals[h.arm] = X;
    }
    const IkResult r = solveRobotIk(model, data, base, setup.placement, goals, joints, setup.bounds);
    const std::string where = fixed(s * longest, 2) + " m back from the grasp";
    if (!r.converged) {
      problem = "the straight approach leaves the arms' reach " + where + ": " +
                worstToolMiss(setup, data, base, goals, r.joints, "its approach line");
      return false;
    }
    Eigen::Index jump_joint = 0;
    const double jump = (r.joints - joints).cwiseAbs().maxCoeff(&jump_joint);
    if ((r.joints - joints).norm() > 0.5) {
      problem = "the straight approach jumps between postures " + where + " (joint " +
                model.bodies[model.joint_body[jump_joint]].name + " by " + fixed(jump * kDegreesPerRadian, 1) +
                " deg in one 1 cm step: a singularity or a joint bound on the approach line)";
      return false;
    }
    joints = r.joints;
    backwards.push_back(joints);
  }
  path.assign(backwards.rbegin(), backwards.rend());
  if (!full_checker.isValid(path.front())) {
    problem = "the pre-grasp posture is closer than the margin";
    return false;
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    if (!grasp_checker.isValid(path[i + 1]) || !grasp_checker.isMotionValid(path[i], path[i + 1])) {
      problem = "the straight approach is not clear by the margin";
      return false;
    }
  return true;
}

// A tool that would sit inside the target (or the base) at its grasp is a
// fact about the handle, known before any posture is searched: the last
// link's pose there is fixed by the grasp frame alone. Fills `goals` with
// the refusal; false then.
bool handlesClear(const CaptureSetup& setup, GoalSet& goals) {
  const Model& model = *setup.model;
  const CaptureTarget& target = *setup.target;
  const CollisionModel& full = *setup.full;
  BaseMotionData base(model);
  CollisionData cd(full);
  updatePlacements(full, cd,
                   configurationWithCenterOfMass(model, base, setup.placement.R_IB, setup.placement.c_I,
                                                 setup.start_joints));
  const int target_object = full.objectIndex(target.geometry.name);
  for (const Handle& h : target.handles) {
    const Arm& arm = model.arms[h.arm];
    const int tool_body = arm.bodies.back();
    Eigen::Isometry3d X_IL = target.graspPose(h);
    X_IL.translation() -= X_IL.linear() * arm.p_LTool;
    placeBody(full, cd, tool_body, X_IL);
    for (int o = 0; o < static_cast<int>(full.objects().size()); ++o) {
      if (full.objects()[o].body != tool_body) continue;
      for (int other : {target_object, full.objectIndex(model.bodies[0].name)}) {
        const int pair = full.pairIndex(o, other);
        if (other < 0 || pair < 0) continue;
        const PairDistance d = pairDistance(full, cd, pair);
        if (d.distance < -setup.options->penetration_tolerance) {
          goals.status = PlanStatus::HandlePenetrates;
          goals.unreachable_arm = h.arm;
          goals.message = "the handle of " + arm.name + " puts its tool " + std::to_string(-d.distance) +
                          " m inside " + full.objects()[other].name + " at the grasp (" + full.pairName(pair) +
                          "): move the handle's point out along its approach";
          return false;
        }
      }
    }
  }
  return true;
}

}  // namespace

double CaptureSetup::verificationMargin() const { return std::max(0.0, planning_margin - options->resolution); }

std::string CaptureSetup::budgetMessage(const std::string& stage) const {
  return "the time budget (" + std::to_string(options->time_budget) + " s) ran out in " + stage;
}

void CaptureSetup::progress(const std::string& message) const {
  if (options->progress) options->progress(message);
}

CaptureSetup captureSetup(const Model& model, const CaptureTarget& target, const RobotState& start,
                          const CapturePlannerOptions& options) {
  CaptureSetup setup;
  setup.deadline = Deadline(options.time_budget);
  setup.model = &model;
  setup.target = &target;
  setup.options = &options;
  if (start.u.size() != model.nv || start.q.size() != model.nq)
    throw std::invalid_argument("planCapture: the start state does not fit the robot");
  if (start.u.norm() > 1e-12)
    throw std::invalid_argument("planCapture: the start state must be at rest (capture planning assumes zero momentum)");
  if (!(options.margin >= 0.0) || !(options.resolution > 0.0) || !(options.time_budget > 0.0))
    throw std::invalid_argument("planCapture: margin >= 0, resolution > 0 and a positive time budget are required");
  if (!(options.torque_safety > 0.0 && options.torque_safety <= 1.0))
    throw std::invalid_argument("planCapture: torque_safety must be in (0, 1]");
  const int nj = model.nj;
  setup.bounds.lower.resize(nj);
  setup.bounds.upper.resize(nj);
  setup.rate_limit.resize(nj);
  setup.acceleration_limit.setConstant(nj, options.default_acceleration_limit);
  setup.torque_limit.resize(nj);
  for (int j = 0; j < nj; ++j) {
    const JointLimits& limits = model.bodies[model.joint_body[j]].limits;
    setup.bounds.lower[j] = limits.position_min.value_or(-options.default_position_limit);
    setup.bounds.upper[j] = limits.position_max.value_or(options.default_position_limit);
    setup.rate_limit[j] = limits.rate.value_or(options.default_rate_limit);
    setup.torque_limit[j] = limits.torque.value_or(options.default_torque_limit);
  }
  setup.start_q = start.q;
  normalizeConfiguration(model, setup.start_q);
  setup.start_joints = setup.start_q.tail(nj);
  for (int j = 0; j < nj; ++j)
    if (setup.start_joints[j] < setup.bounds.lower[j] || setup.start_joints[j] > setup.bounds.upper[j])
      throw std::invalid_argument("planCapture: start joint " + model.bodies[model.joint_body[j]].name +
                                  " is outside the planning bounds");
  BaseMotionData base(model);
  setup.placement.R_IB = baseRotation(setup.start_q);
  setup.placement.c_I = systemCenterOfMass(model, base, setup.start_q);

  std::vector<WorldObject> world{targetWorldObject(target.geometry)};
  auto full = std::make_unique<CollisionModel>(model, world);
  std::vector<std::pair<std::string, std::string>> touching;
  for (const Handle& h : target.handles)
    touching.emplace_back(model.bodies[model.arms[h.arm].bodies.back()].name, target.geometry.name);
  setup.grasp = std::make_unique<CollisionModel>(full->withAllowedPairs(touching));
  setup.full = std::move(full);
  setup.planning_margin = options.margin + options.resolution;

  setup.grasp_goals.assign(model.arms.size(), std::nullopt);
  for (const Handle& h : target.handles) {
    setup.grasp_goals[h.arm] = target.graspPose(h);
    ArmGoal goal;
    goal.arm = h.arm;
    goal.X_IG = target.graspPose(h);
    goal.X_IPre = target.preGraspPose(h);
    setup.goals.push_back(goal);
  }
  return setup;
}

StartCheck checkStart(const CaptureSetup& setup) {
  StartCheck out;
  out.planning_margin = setup.planning_margin;
  const CollisionModel& full = *setup.full;
  CollisionData cd(full);
  const ClearanceResult r = clearance(full, cd, setup.start_q);
  for (PairCategory c : {PairCategory::ArmWorld, PairCategory::BaseWorld}) {
    const PairDistance& d = r.category(c);
    if (d.pair >= 0 && d.distance < 0.0) {
      out.status = PlanStatus::TargetOverlapsRobot;
      out.message = "the target overlaps the robot in the start state: " + full.pairName(d.pair) + " " +
                    std::to_string(-d.distance) + " m deep";
      return out;
    }
  }
  if (r.minimum.pair >= 0 && r.minimum.distance < 0.0) {
    out.status = PlanStatus::StartInCollision;
    out.message = "the start state is in collision: " + full.pairName(r.minimum.pair);
    return out;
  }
  if (r.minimum.pair >= 0 && r.minimum.distance < setup.planning_margin) {
    // A start closer than the margin (a stowed posture may be): the plan
    // may not make it worse, and must get clear of it.
    out.start_clearance = r.minimum.distance;
    out.planning_margin = std::max(0.0, r.minimum.distance - setup.options->resolution);
    out.message = "start clearance " + std::to_string(r.minimum.distance) + " m (" + full.pairName(r.minimum.pair) +
                  ") is below the margin: margin lowered to " + std::to_string(out.planning_margin) + " m";
  }
  return out;
}

GoalSet findGoals(const CaptureSetup& setup) {
  GoalSet out;
  if (!handlesClear(setup, out)) return out;
  const Model& model = *setup.model;
  const CapturePlannerOptions& options = *setup.options;
  const auto t0 = Clock::now();
  // Every return below records the search's time and, past the deadline,
  // says which step it ran out in.
  auto finish = [&](PlanStatus status, std::string message) {
    out.status = status;
    out.message = std::move(message);
    out.time = secondsSince(t0);
    return std::move(out);
  };
  auto outOfTime = [&](const std::string& step) {
    return finish(PlanStatus::TimeBudgetExceeded, setup.budgetMessage("the goal stage (" + step + ")"));
  };
  setup.progress("goal configurations (grasp sets)");
  CollisionChecker grasp_checker(*setup.grasp, setup.placement.R_IB, setup.placement.c_I, setup.planning_margin,
                                 options.resolution);
  CollisionChecker full_checker(*setup.full, setup.placement.R_IB, setup.placement.c_I, setup.planning_margin,
                                options.resolution);
  const int arms = static_cast<int>(model.arms.size());
  GraspProblem problem;
  problem.model = &model;
  problem.base = setup.placement;
  problem.bounds = setup.bounds;
  problem.start_joints = setup.start_joints;
  problem.grasp = setup.grasp_goals;
  problem.pregrasp.assign(arms, std::nullopt);
  for (const ArmGoal& goal : setup.goals) problem.pregrasp[goal.arm] = goal.X_IPre;
  problem.margin = setup.planning_margin;
  problem.deadline = setup.deadline;

  std::vector<int> with_handle;
  for (int a = 0; a < arms; ++a)
    if (setup.grasp_goals[a]) with_handle.push_back(a);
  // Every arm's set, with the other arms at `others_at` (its own at the
  // start). One arm's set does not depend on another's: in parallel, each
  // with its own checkers; the result is the same for any number of threads.
  auto enumerateSets = [&](const VecX& others_at) {
    std::vector<ArmGraspSet> found(arms);
    parallelFor(static_cast<int>(with_handle.size()), threadCount(options.threads), [&](int k) {
      const int a = with_handle[k];
      const Arm& arm = model.arms[a];
      GraspProblem arm_problem = problem;
      arm_problem.start_joints = others_at;
      arm_problem.start_joints.segment(arm.first_joint, arm.bodies.size()) =
          setup.start_joints.segment(arm.first_joint, arm.bodies.size());
      auto grasp_copy = grasp_checker.clone();
      auto full_copy = full_checker.clone();
      found[a] = enumerateGraspSet(arm_problem, a, *grasp_copy, *full_copy, options.grasp_set);
    });
    for (int a = 0; a < arms; ++a) found[a].arm = a;
    return found;
  };
  const std::vector<ArmGraspSet> sets = enumerateSets(setup.start_joints);
  out.grasp_sets = sets;
  if (setup.deadline.expired()) return outOfTime("grasp sets");

  for (int a : with_handle) {
    const ArmGraspSet& set = sets[a];
    if (set.reach == ReachKind::Reachable) continue;
    out.unreachable_arm = a;
    if (set.reach == ReachKind::PositionUnreachable) {
      out.out_of_reach = set.position_distance;
      return finish(PlanStatus::Unreachable, "the handle of " + model.arms[a].name + " is out of reach by " +
                                                 std::to_string(set.position_distance) +
                                                 " m: no posture brings the tool point to the handle's point");
    }
    out.out_of_reach_angle = set.angle_distance;
    return finish(PlanStatus::Unreachable,
                  "the handle of " + model.arms[a].name +
                      " is out of reach in orientation: the tool point reaches the handle's point, but with it "
                      "there the tool frame stays at least " +
                      std::to_string(set.angle_distance * 180.0 / 3.14159265358979323846) +
                      " deg from the grasp frame");
  }
  for (int a : with_handle) {
    if (!sets[a].postures.empty()) continue;
    out.unreachable_arm = a;
    return finish(PlanStatus::GraspInCollision,
                  "none of the " + std::to_string(sets[a].solutions) + " postures of " + model.arms[a].name +
                      " at its handle is clear by the margin on its own (the closest: " + sets[a].rejection + ")");
  }

  const std::vector<GraspCombination> combinations =
      bestCombinations(problem, sets, grasp_checker, full_checker, options.combinations);
  if (setup.deadline.expired()) return outOfTime("combinations");
  // The message reports the best-scored combination's problem (they are
  // tried best first): a fact about the target at the grasp sets'
  // resolution, not about the order of the last attempts.
  std::string best_problem;
  int failed_combinations = 0;
  if (combinations.empty()) {
    GraspCombination best;
    best.posture.assign(arms, 0);
    best_problem = "no combination of the arms' postures is clear of each other at the grasp and the pre-grasp "
                   "(the best-scored one: " +
                   grasp_checker.closestPair(combinationJoints(problem, sets, best), -1) + ")";
  }
  Data data(model);
  BaseMotionData base(model);
  // The first combined solve that leaves an arm short: that arm, the way its
  // tool must still move [m, in I], and the joints it stopped at.
  ToolMiss short_arm;
  VecX short_joints;
  // Where the best-scored combination's combined solve put every arm.
  VecX first_combined;
  // Tries the combinations in order; true once one gives the goal.
  auto tryCombinations = [&](const std::vector<ArmGraspSet>& use_sets,
                             const std::vector<GraspCombination>& candidates, const std::vector<std::vector<int>>& index) {
    for (const GraspCombination& combination : candidates) {
      if (setup.deadline.expired()) return false;
      // The sets placed the base with the other arms at their start; every
      // arm at once moves it by a few centimetres more.
      const IkResult combined = solveRobotIk(model, data, base, setup.placement, setup.grasp_goals,
                                             combinationJoints(problem, use_sets, combination), setup.bounds);
      if (first_combined.size() == 0) first_combined = combined.joints;
      std::vector<VecX> approach;
      std::string combination_problem;
      if (!combined.converged) {
        combination_problem = "re-solved with every arm at its handle at once (the base recoils further than "
                              "with one arm), " +
                              worstToolMiss(setup, data, base, setup.grasp_goals, combined.joints, "its grasp frame");
        if (short_arm.arm < 0) {
          short_arm = worstToolError(setup, data, base, setup.grasp_goals, combined.joints);
          short_joints = combined.joints;
        }
      } else if (!grasp_checker.isValid(combined.joints)) {
        combination_problem = "with every arm at once, closer than the margin: " +
                              grasp_checker.closestPair(combined.joints, -1);
      } else if (approachPath(setup, data, base, combined.joints, grasp_checker, full_checker, approach,
                              combination_problem)) {
        out.grasp_joints = combined.joints;
        out.pregrasp_joints = approach.front();
        out.approach_path = approach;
        out.combination = combination;
        for (int a = 0; a < arms; ++a)  // indices into the sets the goal set reports
          if (!index[a].empty()) out.combination.posture[a] = index[a][combination.posture[a]];
        return true;
      }
      if (failed_combinations++ == 0) best_problem = combination_problem;
    }
    return false;
  };
  if (tryCombinations(sets, combinations, std::vector<std::vector<int>>(arms)))
    return finish(PlanStatus::Success, "");
  if (setup.deadline.expired()) return outOfTime("approaches");
  // Every arm at once left one short (at the edge of its reach, the base
  // recoiling further than the grasp sets assumed): the other arms' postures
  // also place the base, through their centre of mass. Once more, with the
  // other arms' postures ranked by how far they move the base the way the
  // short arm's tool must still go,
  //   dp_IB . e,  dp_IB = -R_IB (S_B(posture) - S_B(tried)) / m,
  // the short arm's own set as it was.
  if (short_arm.arm >= 0 && short_arm.error.head<3>().norm() > 0.0) {
    const Vec3 direction = short_arm.error.head<3>().normalized();
    std::vector<ArmGraspSet> ranked = sets;
    std::vector<std::vector<int>> index(arms);
    ArmChainKinematics chain;
    for (int a : with_handle) {
      if (a == short_arm.arm) continue;
      const Arm& arm = model.arms[a];
      armChainKinematics(model, a, short_joints.segment(arm.first_joint, arm.bodies.size()), chain);
      const Vec3 S_tried = chain.S_B;
      std::vector<std::pair<double, int>> order;
      for (std::size_t k = 0; k < sets[a].postures.size(); ++k) {
        armChainKinematics(model, a, sets[a].postures[k].joints, chain);
        const Vec3 dp_IB = -setup.placement.R_IB * (chain.S_B - S_tried) / model.total_mass;
        order.emplace_back(-dp_IB.dot(direction), static_cast<int>(k));
      }
      std::stable_sort(order.begin(), order.end());
      ranked[a].postures.clear();
      for (const auto& [key, k] : order) {
        ranked[a].postures.push_back(sets[a].postures[k]);
        ranked[a].postures.back().score = -key;
        index[a].push_back(k);
      }
    }
    const std::vector<GraspCombination> recoil_combinations =
        bestCombinations(problem, ranked, grasp_checker, full_checker, options.combinations);
    if (tryCombinations(ranked, recoil_combinations, index)) return finish(PlanStatus::Success, "");
    if (setup.deadline.expired()) return outOfTime("approaches");
  }
  // The combined solve moved the arms so far from their sets' postures
  // (a light base, arms reaching the same face) that they clash or fall
  // short: every arm's set once more, with the other arms where the
  // best-scored combination's combined solve put them, so that the sets
  // place the base where the combination will. The goal set then reports
  // these sets.
  if (first_combined.size() == model.nj) {
    const std::vector<ArmGraspSet> placed = enumerateSets(first_combined);
    if (setup.deadline.expired()) return outOfTime("grasp sets, the others placed");
    const std::vector<GraspCombination> placed_combinations =
        bestCombinations(problem, placed, grasp_checker, full_checker, options.combinations);
    if (tryCombinations(placed, placed_combinations, std::vector<std::vector<int>>(arms))) {
      out.grasp_sets = placed;
      return finish(PlanStatus::Success, "");
    }
    if (setup.deadline.expired()) return outOfTime("approaches");
  }
  if (failed_combinations > 0) best_problem = "the best-scored combination: " + best_problem;
  if (failed_combinations > 1)
    best_problem += " (and " + std::to_string(failed_combinations - 1) + " more combinations failed)";
  return finish(PlanStatus::GraspInCollision, "no goal posture clear by the margin: " + best_problem);
}

SamplingResult sampleToPregrasp(const CaptureSetup& setup, const GoalSet& goals) {
  SamplingResult out;
  const CapturePlannerOptions& options = *setup.options;
  setup.progress("sampling-based path to the pre-grasp (OMPL)");
  CollisionChecker checker(*setup.full, setup.placement.R_IB, setup.placement.c_I, setup.planning_margin,
                           options.resolution);
  if (setup.deadline.expired()) {
    out.status = PlanStatus::TimeBudgetExceeded;
    out.message = setup.budgetMessage("the sampling stage");
    return out;
  }
  SamplingPlannerOptions sampling;
  sampling.planner = options.planner;
  sampling.seed = options.seed;
  sampling.time_budget = 0.5 * setup.deadline.remaining();
  out.time_budget = sampling.time_budget;
  out.path = planJointPath(checker, setup.bounds, setup.start_joints, goals.pregrasp_joints, sampling);
  if (!out.path.solved) {
    out.status = PlanStatus::NoPathWithinBudget;
    out.message = "no path to the pre-grasp within " + std::to_string(sampling.time_budget) + " s";
  }
  return out;
}

Verification checkPlannedClearance(const CaptureSetup& setup, const JointPath& trajectory, BaseMode mode,
                                   double time_scale, double pregrasp_time) {
  Verification out;
  out.time_scale = time_scale;
  out.pregrasp_time = pregrasp_time;
  out.samples = sampleTrajectory(*setup.model, trajectory, mode, setup.placement.R_IB, setup.placement.c_I);
  out.clearance = trajectoryClearanceFigures(*setup.full, *setup.grasp, out.samples, pregrasp_time,
                                             setup.verificationMargin(), setup.options->resolution);
  return out;
}

std::optional<ExecutedMotion> verifyExecution(const CaptureSetup& setup, const TrajectorySamples& samples,
                                             double pregrasp_time) {
  const Model& model = *setup.model;
  const CapturePlannerOptions& options = *setup.options;
  RobotState start;
  start.q = setup.start_q;
  start.u = VecX::Zero(model.nv);
  ExecutedMotion out;
  out.scenario = executionScenario(model, options.robot_file, start,
                                   samplesTrajectory(model, samples, options.base_mode, setup.placement.R_IB),
                                   setup.torque_limit, options.base_torque_limit, options.execution);
  std::vector<GraspGoal> goals;
  for (const ArmGoal& g : setup.goals) goals.push_back({g.arm, g.X_IG});
  ExecutionOptions execution = options.execution;
  execution.deadline = setup.deadline;
  try {
    out.check = checkExecution(model, out.scenario, *setup.full, *setup.grasp, pregrasp_time,
                               setup.verificationMargin(), options.resolution, goals, execution);
  } catch (const DeadlineExpired&) {
    return std::nullopt;
  }
  return out;
}

OptimisedTrajectory optimiseTrajectory(const CaptureSetup& setup, const GoalSet& goals,
                                       const SamplingResult& sampling) {
  OptimisedTrajectory out;
  const Model& model = *setup.model;
  const CapturePlannerOptions& options = *setup.options;
  const auto t0 = Clock::now();
  setup.progress("trajectory optimisation (Ipopt)");
  const std::vector<VecX>& sampled_path = sampling.path.waypoints;
  const int n = options.control_points;
  const int intervals = n - 3;
  double T_transfer = 0.0, T_approach = 0.0;
  if (options.duration > 0.0) {
    T_transfer = 0.75 * options.duration;
    T_approach = 0.25 * options.duration;
  } else {
    // Peak rates of a minimum-jerk traversal are 15/8 of the mean; aim at
    // 80 % of the rate limits.
    T_transfer = std::max(3.0, 15.0 / 8.0 / 0.8 * maxJointTravel(setup, sampled_path));
    double longest = 0.0;
    for (const Handle& h : setup.target->handles) longest = std::max(longest, h.standoff);
    T_approach = std::max({2.0, 15.0 / 8.0 * longest / options.approach_speed,
                           15.0 / 8.0 / 0.8 * maxJointTravel(setup, goals.approach_path)});
  }
  const double h = (T_transfer + T_approach) / intervals;
  const int approach_intervals = std::clamp(static_cast<int>(std::lround(T_approach / h)), 1, intervals - 2);
  const double T = h * intervals;
  const double t_pre = h * (intervals - approach_intervals);

  TrajectoryProblemData data;
  data.model = &model;
  data.collision = setup.full.get();
  data.grasp_collision = setup.grasp.get();
  data.R_IB0 = setup.placement.R_IB;
  data.c_I = setup.placement.c_I;
  data.start_joints = setup.start_joints;
  data.goals = setup.goals;
  data.bounds = setup.bounds;
  data.rate_limit = setup.rate_limit;
  TrajectoryProblemSettings settings = options.weights;
  settings.base_mode = options.base_mode;
  settings.duration = T;
  settings.control_points = n;
  settings.approach_intervals = approach_intervals;
  settings.subsamples = options.subsamples;
  settings.threads = threadCount(options.threads);
  // Grid points are ~T/N apart: a small allowance keeps the clearance at
  // the margin between them too (the verification checks it continuously).
  const double nlp_margin = setup.planning_margin + 0.005;
  const double grid_interval = h / settings.subsamples;

  // Warm starts, in a fixed order, until one gives a verified plan: the
  // sampled path; joint-space straight to the pre-grasp where that is clear
  // (unless the sampled path is that already); other sampled paths (seeds
  // derived from this one), three warm starts in all.
  // Each is solved once and, when its result is feasible but falls short of
  // the margin in the continuous or executed check, once more from its
  // result (up to kRuns - 1 times) with clearance rows added between the
  // grid points (where the NLP did not look) around the instants where the
  // checked motion came within the NLP margin; an executed motion that
  // reached the grasp but came too close also raises the margin by how far
  // (at most 3 cm).
  //
  // What one run hands to the next, all of it (the results so far are in
  // `out`: the last run's optimiser result, the last executed trajectory).
  struct RetryState {
    std::vector<std::vector<VecX>> transfers;   // the warm starts' paths to the pre-grasp, in order
    double margin = 0.0;                        // the current warm start's NLP margin
    double floor = 0.0;                         // and the least its relaxed clearance rows may ask
    std::vector<double> extra_clearance_times;  // the current warm start's added clearance instants [s]
    VecX last_x;                                // the last run's point: the next run starts there
    // An executed motion that does not end at the grasp (or breaks a torque
    // limit), or that is clear and still fails, is the executor's
    // shortfall, not the path's: no other path or margin mends it. Only a
    // motion that tracked the plan to the grasp but came too close is
    // re-planned.
    bool executor_falls_short = false;
    unsigned resamples = 0;  // paths asked of the sampler so far
  } state;
  // A verified plan whose drift is not reduced enough, while a run from it
  // tries to do better.
  struct KeptPlan {
    std::unique_ptr<JointPath> trajectory;
    Verification verification;
    OptimizerResult optimizer;
    int warm_start = -1;
    double drift = 0.0;
  };
  std::optional<KeptPlan> kept;
  // Per warm start: the first solve and re-solves from its result, each with
  // the margin raised and rows added where the last came close. A motion that
  // a close pair follows from run to run (target, then base, then its own
  // links) needs more than two re-solves.
  constexpr int kRuns = 5;
  state.transfers.push_back(sampled_path);
  {
    CollisionChecker checker(*setup.full, setup.placement.R_IB, setup.placement.c_I, setup.planning_margin,
                             options.resolution);
    const bool sampled_is_straight = sampled_path.size() == 2;
    if (!sampled_is_straight && checker.isMotionValid(setup.start_joints, goals.pregrasp_joints))
      state.transfers.push_back({setup.start_joints, goals.pregrasp_joints});
  }
  for (std::size_t start_index = 0; !out.verified && !state.executor_falls_short && setup.deadline.remaining() > 0.0;
       ++start_index) {
    if (start_index == state.transfers.size()) {
      if (state.transfers.size() >= 3) break;
      std::optional<std::vector<VecX>> other = resample(setup, goals, ++state.resamples, out.resampling_time);
      // Where the straight line is clear the sampler returns it again: the
      // same warm start would give the same optimum.
      if (!other || std::find(state.transfers.begin(), state.transfers.end(), *other) != state.transfers.end()) break;
      state.transfers.push_back(std::move(*other));
    }
    const PhasedPolyline reference(state.transfers[start_index], goals.approach_path, t_pre, T);
    state.margin = nlp_margin;
    // Half the resolution above what the verification needs: a posture
    // at the relaxed bound keeps some room for the motion between samples.
    state.floor = setup.verificationMargin() + 0.5 * options.resolution;
    state.extra_clearance_times.clear();
    for (int run = 0; run < kRuns && setup.deadline.remaining() > 0.0; ++run) {
      TrajectoryProblemSettings run_settings = settings;
      run_settings.margin = state.margin;
      run_settings.extra_clearance_times = state.extra_clearance_times;
      TrajectoryProblem problem(data, run_settings);
      const VecX x0 = run == 0 ? problem.initialGuess(reference) : state.last_x;
      problem.normaliseCosts(x0);
      problem.relaxClearanceBounds(x0, std::min(state.floor, state.margin), &reference);
      OptimizerOptions optimizer = options.optimizer;
      optimizer.deadline = setup.deadline;
      out.optimizer = optimize(problem, problem.variableLower(), problem.variableUpper(), problem.constraintLower(),
                               problem.constraintUpper(), x0, optimizer);
      ++out.runs;
      out.warm_start = static_cast<int>(start_index);
      state.last_x = out.optimizer.x;
      // A feasible last iterate is a valid trajectory even when Ipopt
      // stopped at its limits before certifying optimality (reported).
      if (!out.optimizer.feasible) {
        out.message = "warm start " + std::to_string(start_index) + ": Ipopt " + out.optimizer.status +
                      " without a feasible point";
        break;
      }
      const CubicBSplinePath spline = problem.path(out.optimizer.x);
      double factor = 1.0;
      std::unique_ptr<JointPath> scaled = withinLimits(setup, spline, options.base_mode, factor);
      setup.progress("verification (continuous clearance check)");
      const auto t_verify = Clock::now();
      Verification candidate = checkPlannedClearance(setup, *scaled, options.base_mode, factor, t_pre * factor);
      out.verification_time += secondsSince(t_verify);
      if (candidate.clearance.clear) {
        setup.progress("verification (the executed motion, full plant)");
        const auto t_execute = Clock::now();
        std::optional<ExecutedMotion> executed = verifyExecution(setup, candidate.samples, candidate.pregrasp_time);
        out.verification_time += secondsSince(t_execute);
        if (!executed) {  // the deadline passed inside the check
          out.message = "the execution check was cut short";
          break;
        }
        candidate.scenario = std::move(executed->scenario);
        candidate.execution = std::move(executed->check);
        out.trajectory = std::move(scaled);
        out.verification = std::move(candidate);
        const ExecutionCheck& execution = out.verification.execution;
        if (execution.verified) {
          out.verified = true;
          if (options.base_mode == BaseMode::Held || run == kRuns - 1) break;
          // Verified, but Ipopt may have stopped (iteration limit, stall)
          // before the drift came down 20x: once more from this point, this
          // plan kept unless the next is verified with less drift.
          const double drift = finalDrift(out.verification.samples);
          const double straight = finalDrift(
              straightSamples(setup, out.verification.samples.joints.back(), out.trajectory->duration(), BaseMode::Free));
          if (driftReduced(options, drift, straight)) break;
          if (!kept || drift < kept->drift)
            kept = KeptPlan{std::move(out.trajectory), std::move(out.verification), out.optimizer, out.warm_start,
                            drift};
          out.verified = false;
          out.message = "verified, but its " + driftShortfall(options, drift, straight) + "; optimised again";
          continue;
        }
        const bool tracked = execution.final_position_error <= options.execution.position_tolerance &&
                             execution.final_angle_error <= options.execution.angle_tolerance &&
                             execution.limits_respected;
        if (execution.clearance.clear || !tracked) {
          state.executor_falls_short = true;
          break;
        }
        const double shortfall = setup.verificationMargin() - execution.clearance.overall_minimum;
        if (shortfall > 0.0) state.margin += std::min(shortfall, 0.03) + 0.002;
        refineCloseIntervals(execution.executed.time, execution.clearance.per_sample, nlp_margin, factor, T,
                             grid_interval, state.extra_clearance_times);
        out.message = "execution check failed (" + execution.problem + ")";
      } else {
        refineCloseIntervals(candidate.samples.time, candidate.clearance.per_sample, nlp_margin, factor, T,
                             grid_interval, state.extra_clearance_times);
        out.message = "clearance re-check failed (" + candidate.clearance.violation + ")";
      }
      // The rows are the NLP's clearance (the drift collocated at the grid
      // points, interpolated between them), the checks the motion itself: a
      // motion held at the floor by its rows came out 0.01-0.12 mm below
      // the verification margin on five two-arm battery cases, run after
      // run. Each failed check leaves it more room.
      state.floor += 0.5 * options.resolution;
      out.message += "; optimised again with margin " + std::to_string(state.margin) + " m and clearance rows at " +
                     std::to_string(state.extra_clearance_times.size()) + " more instants";
    }
    if (kept) {  // a verified plan: no other warm start; the one with less drift
      if (!out.verified || kept->drift < finalDrift(out.verification.samples)) {
        out.trajectory = std::move(kept->trajectory);
        out.verification = std::move(kept->verification);
        out.optimizer = std::move(kept->optimizer);
        out.warm_start = kept->warm_start;
        out.verified = true;
      }
      break;
    }
  }
  out.optimisation_time = secondsSince(t0) - out.verification_time;
  return out;
}

FallbackTrajectory fallbackTrajectory(const CaptureSetup& setup, const GoalSet& goals,
                                      const SamplingResult& sampling) {
  FallbackTrajectory out;
  const Model& model = *setup.model;
  const CapturePlannerOptions& options = *setup.options;
  const WaypointPath waypoints =
      WaypointPath::withLimits(fallbackWaypoints(goals, sampling), 0.8 * setup.rate_limit, setup.acceleration_limit);
  double factor = 1.0;
  out.trajectory = withinLimits(setup, waypoints, BaseMode::Held, factor);
  const double pregrasp_time = factor * waypoints.knotTimes()[sampling.path.waypoints.size() - 1];
  const auto t_verify = Clock::now();
  out.verification = checkPlannedClearance(setup, *out.trajectory, BaseMode::Held, factor, pregrasp_time);
  out.verification_time = secondsSince(t_verify);
  RobotState start;
  start.q = setup.start_q;
  start.u = VecX::Zero(model.nv);
  out.verification.scenario =
      executionScenario(model, options.robot_file, start,
                        samplesTrajectory(model, out.verification.samples, BaseMode::Held, setup.placement.R_IB),
                        setup.torque_limit, options.base_torque_limit, options.execution);
  return out;
}

PlanFigures planFigures(const CaptureSetup& setup, const GoalSet& goals, const SamplingResult& sampling,
                        const TrajectorySamples& samples, double duration, double pregrasp_time, BaseMode mode) {
  PlanFigures out;
  const Model& model = *setup.model;
  const Mat3& R_IB = setup.placement.R_IB;
  const Vec3& c_I = setup.placement.c_I;
  out.plan = trajectoryFigures(model, samples, mode);
  const WaypointPath sampled =
      WaypointPath::withLimits(fallbackWaypoints(goals, sampling), 0.8 * setup.rate_limit, setup.acceleration_limit);
  out.sampled = trajectoryFigures(model, sampleTrajectory(model, sampled, mode, R_IB, c_I), mode);
  const TrajectorySamples straight_samples = straightSamples(setup, samples.joints.back(), duration, mode);
  out.straight = trajectoryFigures(model, straight_samples, mode);
  out.straight_clearance = trajectoryClearanceFigures(*setup.full, *setup.grasp, straight_samples, pregrasp_time,
                                                      setup.verificationMargin(),
                                                      setup.options->resolution);
  // Predicted tool errors at the end, at the base pose the motion produces.
  Data data(model);
  const VecX& q_end = samples.configuration.back();
  for (const ArmGoal& goal : setup.goals) {
    const Vec6 e = toolPoseError(model, data, goal.arm, goal.X_IG, q_end);
    out.final_tool_position_error = std::max(out.final_tool_position_error, e.head<3>().norm());
    out.final_tool_angle_error = std::max(out.final_tool_angle_error, e.tail<3>().norm());
  }
  return out;
}

std::string driftShortfall(const CapturePlannerOptions& options, double plan_drift, double straight_drift) {
  return "final drift " + std::to_string(plan_drift) + " rad is not 1/" +
         std::to_string(static_cast<int>(std::lround(1.0 / options.drift_reduction))) +
         " of straight interpolation's " + std::to_string(straight_drift) + " rad";
}

TrajectorySamples straightSamples(const CaptureSetup& setup, const VecX& end_joints, double duration, BaseMode mode) {
  const WaypointPath straight({setup.start_joints, end_joints}, {duration});
  return sampleTrajectory(*setup.model, straight, mode, setup.placement.R_IB, setup.placement.c_I);
}

JointTrajectory samplesTrajectory(const Model& model, const TrajectorySamples& s, BaseMode mode, const Mat3& R_IB0) {
  if (s.time.empty()) throw std::invalid_argument("planTrajectory: the plan has no trajectory");
  const int n = static_cast<int>(s.time.size());
  JointTrajectory trajectory;
  trajectory.names = controlCoordinateNames(model);
  trajectory.time = s.time;
  const int coordinates = 3 + model.nj;
  trajectory.position.resize(n, coordinates);
  trajectory.rate.resize(n, coordinates);
  trajectory.acceleration.resize(n, coordinates);
  const Vec3 rpy0 = rollPitchYawFromRotation(R_IB0);
  for (int k = 0; k < n; ++k) {
    if (mode == BaseMode::Free) {
      const Vec3 rpy = rollPitchYawFromRotation(s.R_IB_free[k]);
      trajectory.position.row(k).head<3>() = rpy.transpose();
      trajectory.rate.row(k).head<3>() = (angleRatesFromAngularVelocity(rpy) * s.w_IB_B_free[k]).transpose();
    } else {
      trajectory.position.row(k).head<3>() = rpy0.transpose();
      trajectory.rate.row(k).head<3>().setZero();
    }
    trajectory.position.row(k).tail(model.nj) = s.joints[k].transpose();
    trajectory.rate.row(k).tail(model.nj) = s.joint_rates[k].transpose();
    trajectory.acceleration.row(k).tail(model.nj) = s.joint_accelerations[k].transpose();
  }
  // Attitude accelerations by central differences of the attitude rates
  // (zero at the ends, where the motion is at rest).
  for (int k = 0; k < n; ++k) {
    if (mode == BaseMode::Held || k == 0 || k == n - 1) {
      trajectory.acceleration.row(k).head<3>().setZero();
      continue;
    }
    trajectory.acceleration.row(k).head<3>() =
        (trajectory.rate.row(k + 1).head<3>() - trajectory.rate.row(k - 1).head<3>()) / (s.time[k + 1] - s.time[k - 1]);
  }
  return trajectory;
}

}  // namespace srw
