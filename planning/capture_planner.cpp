#include "planning/capture_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/kinematics.hpp"
#include "core/parallel.hpp"
#include "core/rotation.hpp"
#include "planning/configuration_checker.hpp"
#include "planning/so3.hpp"

namespace srw {

const char* planStatusName(PlanStatus status) {
  switch (status) {
    case PlanStatus::Success: return "success";
    case PlanStatus::Unreachable: return "unreachable";
    case PlanStatus::HandlePenetrates: return "handle_penetrates";
    case PlanStatus::TargetOverlapsRobot: return "target_overlaps_robot";
    case PlanStatus::StartInCollision: return "start_in_collision";
    case PlanStatus::GraspInCollision: return "grasp_in_collision";
    case PlanStatus::NoPathWithinBudget: return "no_path_within_budget";
    case PlanStatus::OptimizerNotConverged: return "optimizer_not_converged";
    case PlanStatus::ExecutionNotVerified: return "execution_not_verified";
    case PlanStatus::DriftNotReduced: return "drift_not_reduced";
    case PlanStatus::TimeBudgetExceeded: return "time_budget_exceeded";
  }
  return "?";
}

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

struct Candidate {
  VecX joints;  // whole-robot joints of the solve it came from
  double score = 0.0;
};

class Planner {
 public:
  Planner(const Model& model, const CaptureTarget& target, const RobotState& start,
          const CapturePlannerOptions& options)
      : model_(model),
        target_(target),
        options_(options),
        data_(model),
        base_(model),
        deadline_(options.time_budget) {
    if (start.u.size() != model.nv || start.q.size() != model.nq)
      throw std::invalid_argument("planCapture: the start state does not fit the robot");
    if (start.u.norm() > 1e-12)
      throw std::invalid_argument("planCapture: the start state must be at rest (capture planning assumes zero momentum)");
    if (!(options.margin >= 0.0) || !(options.resolution > 0.0) || !(options.time_budget > 0.0))
      throw std::invalid_argument("planCapture: margin >= 0, resolution > 0 and a positive time budget are required");
    if (!(options.torque_safety > 0.0 && options.torque_safety <= 1.0))
      throw std::invalid_argument("planCapture: torque_safety must be in (0, 1]");
    const int nj = model.nj;
    bounds_.lower.resize(nj);
    bounds_.upper.resize(nj);
    rate_limit_.resize(nj);
    acceleration_limit_.setConstant(nj, options.default_acceleration_limit);
    torque_limit_.resize(nj);
    for (int j = 0; j < nj; ++j) {
      const JointLimits& limits = model.bodies[model.joint_body[j]].limits;
      bounds_.lower[j] = limits.position_min.value_or(-options.default_position_limit);
      bounds_.upper[j] = limits.position_max.value_or(options.default_position_limit);
      rate_limit_[j] = limits.rate.value_or(options.default_rate_limit);
      torque_limit_[j] = limits.torque.value_or(options.default_torque_limit);
    }
    start_q_ = start.q;
    normalizeConfiguration(model, start_q_);
    start_ = start_q_.tail(nj);
    for (int j = 0; j < nj; ++j)
      if (start_[j] < bounds_.lower[j] || start_[j] > bounds_.upper[j])
        throw std::invalid_argument("planCapture: start joint " + model.bodies[model.joint_body[j]].name +
                                    " is outside the planning bounds");
    placement_.R_IB = baseRotation(start_q_);
    placement_.c_I = systemCenterOfMass(model, base_, start_q_);

    std::vector<WorldObject> world{targetWorldObject(target.geometry)};
    full_ = std::make_unique<CollisionModel>(model, world);
    std::vector<std::pair<std::string, std::string>> touching;
    for (const Handle& h : target.handles)
      touching.emplace_back(model.bodies[model.arms[h.arm].bodies.back()].name, target.geometry.name);
    grasp_ = std::make_unique<CollisionModel>(full_->withAllowedPairs(touching));
    planning_margin_ = options.margin + options.resolution;

    grasp_goals_.assign(model.arms.size(), std::nullopt);
    for (const Handle& h : target.handles) {
      grasp_goals_[h.arm] = target.graspPose(h);
      ArmGoal goal;
      goal.arm = h.arm;
      goal.X_IG = target.graspPose(h);
      goal.X_IPre = target.preGraspPose(h);
      goals_.push_back(goal);
    }
  }

  CapturePlan run() {
    CapturePlan plan;
    plan.R_IB0 = placement_.R_IB;
    plan.c_I = placement_.c_I;
    plan.start_joints = start_;
    plan.base_mode = options_.base_mode;
    if (checkStart(plan) && checkHandles(plan) && findGoals(plan) && sample(plan)) optimizeAndVerify(plan);
    plan.times.total = deadline_.elapsed();
    return plan;
  }

 private:
  void progress(const std::string& message) const {
    if (options_.progress) options_.progress(message);
  }
  double remaining() const { return deadline_.remaining(); }
  // Ends the plan when the deadline has passed; false then.
  bool withinBudget(CapturePlan& plan, const std::string& stage) {
    if (!deadline_.expired()) return true;
    plan.status = PlanStatus::TimeBudgetExceeded;
    plan.trajectory.reset();
    plan.fallback = false;
    plan.message = "the time budget (" + std::to_string(options_.time_budget) + " s) ran out in " + stage;
    return false;
  }
  // The final trajectory is verified at the margin itself: at or above it at
  // every sample, and (the continuous check's guarantee) at or above it less
  // the resolution between samples. Goals and sampled paths are checked at
  // margin + resolution, so that their straight segments keep the margin.
  double verificationMargin() const { return std::max(0.0, planning_margin_ - options_.resolution); }

  bool checkStart(CapturePlan& plan) {
    CollisionData cd(*full_);
    const ClearanceResult r = clearance(*full_, cd, start_q_);
    for (PairCategory c : {PairCategory::ArmWorld, PairCategory::BaseWorld}) {
      const PairDistance& d = r.category(c);
      if (d.pair >= 0 && d.distance < 0.0) {
        plan.status = PlanStatus::TargetOverlapsRobot;
        plan.message = "the target overlaps the robot in the start state: " + full_->pairName(d.pair) + " " +
                       std::to_string(-d.distance) + " m deep";
        return false;
      }
    }
    if (r.minimum.pair >= 0 && r.minimum.distance < 0.0) {
      plan.status = PlanStatus::StartInCollision;
      plan.message = "the start state is in collision: " + full_->pairName(r.minimum.pair);
      return false;
    }
    if (r.minimum.pair >= 0 && r.minimum.distance < planning_margin_) {
      // A start closer than the margin (a stowed posture may be): the plan
      // may not make it worse, and must get clear of it.
      start_clearance_ = r.minimum.distance;
      planning_margin_ = std::max(0.0, r.minimum.distance - options_.resolution);
      plan.message = "start clearance " + std::to_string(r.minimum.distance) + " m (" +
                     full_->pairName(r.minimum.pair) + ") is below the margin: margin lowered to " +
                     std::to_string(planning_margin_) + " m";
    }
    return true;
  }

  // ------------------------------------------------------------ goals
  // A tool that would sit inside the target (or the base) at its grasp is a
  // fact about the handle, known before any posture is searched: the last
  // link's pose there is fixed by the grasp frame alone.
  bool checkHandles(CapturePlan& plan) {
    CollisionData cd(*full_);
    updatePlacements(*full_, cd, configurationWithCenterOfMass(model_, base_, placement_.R_IB, placement_.c_I, start_));
    const int target_object = full_->objectIndex(target_.geometry.name);
    for (const Handle& h : target_.handles) {
      const Arm& arm = model_.arms[h.arm];
      const int tool_body = arm.bodies.back();
      Eigen::Isometry3d X_IL = target_.graspPose(h);
      X_IL.translation() -= X_IL.linear() * arm.p_LTool;
      placeBody(*full_, cd, tool_body, X_IL);
      for (int o = 0; o < static_cast<int>(full_->objects().size()); ++o) {
        if (full_->objects()[o].body != tool_body) continue;
        for (int other : {target_object, full_->objectIndex(model_.bodies[0].name)}) {
          const int pair = full_->pairIndex(o, other);
          if (other < 0 || pair < 0) continue;
          const PairDistance d = pairDistance(*full_, cd, pair);
          if (d.distance < -options_.penetration_tolerance) {
            plan.status = PlanStatus::HandlePenetrates;
            plan.unreachable_arm = h.arm;
            plan.message = "the handle of " + arm.name + " puts its tool " + std::to_string(-d.distance) +
                           " m inside " + full_->objects()[other].name + " at the grasp (" +
                           full_->pairName(pair) + "): move the handle's point out along its approach";
            return false;
          }
        }
      }
    }
    return true;
  }

  bool findGoals(CapturePlan& plan) {
    const auto t0 = Clock::now();
    progress("goal configurations (grasp sets)");
    CollisionChecker grasp_checker(*grasp_, placement_.R_IB, placement_.c_I, planning_margin_, options_.resolution);
    CollisionChecker full_checker(*full_, placement_.R_IB, placement_.c_I, planning_margin_, options_.resolution);
    const int arms = static_cast<int>(model_.arms.size());
    GraspProblem problem;
    problem.model = &model_;
    problem.base = placement_;
    problem.bounds = bounds_;
    problem.start_joints = start_;
    problem.grasp = grasp_goals_;
    problem.pregrasp.assign(arms, std::nullopt);
    for (const ArmGoal& goal : goals_) problem.pregrasp[goal.arm] = goal.X_IPre;
    problem.margin = planning_margin_;
    problem.deadline = deadline_;

    // One arm's set does not depend on another's: in parallel, each with its
    // own checkers; the result is the same for any number of threads.
    std::vector<ArmGraspSet> sets(arms);
    std::vector<int> with_handle;
    for (int a = 0; a < arms; ++a)
      if (grasp_goals_[a]) with_handle.push_back(a);
    parallelFor(static_cast<int>(with_handle.size()), threadCount(options_.threads), [&](int k) {
      const int a = with_handle[k];
      auto grasp_copy = grasp_checker.clone();
      auto full_copy = full_checker.clone();
      sets[a] = enumerateGraspSet(problem, a, *grasp_copy, *full_copy, options_.grasp_set);
    });
    for (int a = 0; a < arms; ++a) sets[a].arm = a;
    plan.grasp_sets = sets;
    if (!withinBudget(plan, "the goal stage (grasp sets)")) {
      plan.times.goals = secondsSince(t0);
      return false;
    }

    for (int a : with_handle) {
      const ArmGraspSet& set = sets[a];
      if (set.reach == ReachKind::Reachable) continue;
      plan.status = PlanStatus::Unreachable;
      plan.unreachable_arm = a;
      if (set.reach == ReachKind::PositionUnreachable) {
        plan.out_of_reach = set.position_distance;
        plan.message = "the handle of " + model_.arms[a].name + " is out of reach by " +
                       std::to_string(set.position_distance) +
                       " m: no posture brings the tool point to the handle's point";
      } else {
        plan.out_of_reach_angle = set.angle_distance;
        plan.message = "the handle of " + model_.arms[a].name +
                       " is out of reach in orientation: the tool point reaches the handle's point, but with it "
                       "there the tool frame stays at least " +
                       std::to_string(set.angle_distance * 180.0 / 3.14159265358979323846) +
                       " deg from the grasp frame";
      }
      plan.times.goals = secondsSince(t0);
      return false;
    }
    for (int a : with_handle) {
      if (!sets[a].postures.empty()) continue;
      plan.status = PlanStatus::GraspInCollision;
      plan.unreachable_arm = a;
      plan.message = "none of the " + std::to_string(sets[a].solutions) + " postures of " + model_.arms[a].name +
                     " at its handle is clear by the margin on its own (the closest: " + sets[a].rejection + ")";
      plan.times.goals = secondsSince(t0);
      return false;
    }

    const std::vector<GraspCombination> combinations =
        bestCombinations(problem, sets, grasp_checker, full_checker, options_.combinations);
    if (!withinBudget(plan, "the goal stage (combinations)")) {
      plan.times.goals = secondsSince(t0);
      return false;
    }
    std::string last_problem;
    if (combinations.empty()) {
      GraspCombination best;
      best.posture.assign(arms, 0);
      last_problem = "no combination of the arms' postures is clear of each other at the grasp and the pre-grasp "
                     "(the best-scored one: " +
                     grasp_checker.closestPair(combinationJoints(problem, sets, best), -1) + ")";
    }
    for (const GraspCombination& combination : combinations) {
      if (!withinBudget(plan, "the goal stage (approaches)")) {
        plan.times.goals = secondsSince(t0);
        return false;
      }
      // The sets placed the base with the other arms at their start; every
      // arm at once moves it by a few centimetres more.
      const IkResult combined =
          solveRobotIk(model_, data_, base_, placement_, grasp_goals_, combinationJoints(problem, sets, combination), bounds_);
      std::vector<VecX> approach;
      if (!combined.converged) {
        last_problem = "the combined inverse kinematics did not converge";
      } else if (!grasp_checker.isValid(combined.joints)) {
        last_problem = "the best combination, every arm at once, is closer than the margin: " +
                       grasp_checker.closestPair(combined.joints, -1);
      } else if (approachPath(combined.joints, grasp_checker, full_checker, approach, last_problem)) {
        plan.grasp_joints = combined.joints;
        plan.pregrasp_joints = approach.front();
        plan.approach_path = approach;
        plan.grasp_combination = combination;
        plan.times.goals = secondsSince(t0);
        return true;
      }
    }
    plan.status = PlanStatus::GraspInCollision;
    plan.message = "no goal posture clear by the margin: " + last_problem;
    plan.times.goals = secondsSince(t0);
    return false;
  }

  // The straight approach, computed from the grasp backwards: all tools move
  // back along their approach directions together, 1 cm per step.
  bool approachPath(const VecX& grasp, CollisionChecker& grasp_checker, CollisionChecker& full_checker,
                    std::vector<VecX>& path, std::string& problem) {
    double longest = 0.0;
    for (const Handle& h : target_.handles) longest = std::max(longest, h.standoff);
    const int steps = std::max(2, static_cast<int>(std::ceil(longest / 0.01)));
    std::vector<VecX> backwards{grasp};
    VecX joints = grasp;
    for (int k = 1; k <= steps; ++k) {
      std::vector<std::optional<Eigen::Isometry3d>> goals(model_.arms.size());
      const double s = static_cast<double>(k) / steps;
      for (const Handle& h : target_.handles) {
        Eigen::Isometry3d X = target_.graspPose(h);
        X.translation() -= s * h.standoff * target_.approachDirection(h);
        goals[h.arm] = X;
      }
      const IkResult r = solveRobotIk(model_, data_, base_, placement_, goals, joints, bounds_);
      if (!r.converged || (r.joints - joints).norm() > 0.5) {
        problem = "the straight approach leaves the arms' reach or jumps between postures";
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

  // ------------------------------------------------------------ sampling
  bool sample(CapturePlan& plan) {
    progress("sampling-based path to the pre-grasp (OMPL)");
    CollisionChecker checker(*full_, placement_.R_IB, placement_.c_I, planning_margin_, options_.resolution);
    if (!withinBudget(plan, "the sampling stage")) return false;
    SamplingPlannerOptions sampling;
    sampling.planner = options_.planner;
    sampling.seed = options_.seed;
    sampling.time_budget = 0.5 * remaining();
    plan.sampling = planJointPath(checker, bounds_, start_, plan.pregrasp_joints, sampling);
    plan.times.sampling = plan.sampling.planning_time + plan.sampling.simplification_time;
    if (!plan.sampling.solved) {
      plan.status = PlanStatus::NoPathWithinBudget;
      plan.message = "no path to the pre-grasp within " + std::to_string(sampling.time_budget) + " s";
      return false;
    }
    plan.sampled_path = plan.sampling.waypoints;
    return true;
  }

  // ------------------------------------------------------------ optimisation
  double maxJointTravel(const std::vector<VecX>& points) const {
    VecX travel = VecX::Zero(model_.nj);
    for (std::size_t i = 1; i < points.size(); ++i) travel += (points[i] - points[i - 1]).cwiseAbs();
    return (travel.array() / rate_limit_.array()).maxCoeff();  // [s] at the rate limit
  }

  std::vector<VecX> fallbackWaypoints(const CapturePlan& plan) const {
    std::vector<VecX> waypoints = plan.sampled_path;
    waypoints.insert(waypoints.end(), plan.approach_path.begin() + 1, plan.approach_path.end());
    return waypoints;
  }

  // Slows a path down until its torques (and rates) are within the limits
  // times the safety factor. Torques scale as 1/s^2 (no gravity).
  std::unique_ptr<JointPath> withinLimits(const JointPath& path, BaseMode mode, double& factor) const {
    const TrajectorySamples s = sampleTrajectory(model_, path, mode, placement_.R_IB, placement_.c_I, 4, 100, 1);
    const TrajectoryFigures f = trajectoryFigures(model_, s, mode);
    factor = 1.0;
    for (std::size_t k = 0; k < s.time.size(); ++k) {
      factor = std::max(factor, (s.joint_rates[k].cwiseAbs().array() / rate_limit_.array()).maxCoeff());
      const VecX& tau = f.joint_torque[k];
      factor = std::max(factor, std::sqrt((tau.cwiseAbs().array() / (options_.torque_safety * torque_limit_.array())).maxCoeff()));
      if (mode == BaseMode::Held)
        factor = std::max(factor, std::sqrt(f.base_torque_held[k].cwiseAbs().maxCoeff() /
                                            (options_.torque_safety * options_.base_torque_limit)));
    }
    factor *= 1.0 + 1e-9;
    return path.timeScaled(factor);
  }

  void optimizeAndVerify(CapturePlan& plan) {
    const auto t0 = Clock::now();
    progress("trajectory optimisation (Ipopt)");
    const int n = options_.control_points;
    const int intervals = n - 3;
    double T_transfer = 0.0, T_approach = 0.0;
    if (options_.duration > 0.0) {
      T_transfer = 0.75 * options_.duration;
      T_approach = 0.25 * options_.duration;
    } else {
      // Peak rates of a minimum-jerk traversal are 15/8 of the mean; aim at
      // 80 % of the rate limits.
      T_transfer = std::max(3.0, 15.0 / 8.0 / 0.8 * maxJointTravel(plan.sampled_path));
      double longest = 0.0;
      for (const Handle& h : target_.handles) longest = std::max(longest, h.standoff);
      T_approach = std::max({2.0, 15.0 / 8.0 * longest / options_.approach_speed,
                             15.0 / 8.0 / 0.8 * maxJointTravel(plan.approach_path)});
    }
    const double h = (T_transfer + T_approach) / intervals;
    const int approach_intervals = std::clamp(static_cast<int>(std::lround(T_approach / h)), 1, intervals - 2);
    const double T = h * intervals;
    const double t_pre = h * (intervals - approach_intervals);

    TrajectoryProblemData data;
    data.model = &model_;
    data.collision = full_.get();
    data.grasp_collision = grasp_.get();
    data.R_IB0 = placement_.R_IB;
    data.c_I = placement_.c_I;
    data.start_joints = start_;
    data.goals = goals_;
    data.bounds = bounds_;
    data.rate_limit = rate_limit_;
    TrajectoryProblemSettings settings = options_.weights;
    settings.base_mode = options_.base_mode;
    settings.duration = T;
    settings.control_points = n;
    settings.approach_intervals = approach_intervals;
    settings.subsamples = options_.subsamples;
    settings.threads = threadCount(options_.threads);
    // Grid points are ~T/N apart: a small allowance keeps the clearance at
    // the margin between them too (the verification checks it continuously).
    const double nlp_margin = planning_margin_ + 0.005;

    // Warm starts, in a fixed order, until one gives a verified plan: the
    // sampled path; joint-space straight to the pre-grasp where that is
    // clear (unless the sampled path is that already); a second sampled path
    // (another seed, derived from this one).
    // Each is solved once and, when its result is feasible but falls short
    // of the margin in the continuous or executed check, once more from its
    // result (twice at most) with clearance rows added at the instants where
    // the checked motion came closest (between the grid points, where the
    // NLP did not look); an executed motion that reached the grasp but came
    // too close also raises the margin by how far (at most 3 cm).
    std::vector<std::vector<VecX>> transfers{plan.sampled_path};
    {
      CollisionChecker checker(*full_, placement_.R_IB, placement_.c_I, planning_margin_, options_.resolution);
      const bool sampled_is_straight = plan.sampled_path.size() == 2;
      if (!sampled_is_straight && checker.isMotionValid(start_, plan.pregrasp_joints))
        transfers.push_back({start_, plan.pregrasp_joints});
    }
    std::unique_ptr<JointPath> result;
    // An executed motion that does not end at the grasp (or breaks a torque
    // limit), or that is clear and still fails, is the executor's shortfall,
    // not the path's: no other path or margin mends it. Only a motion that
    // tracked the plan to the grasp but came too close is re-planned.
    bool executor_falls_short = false;
    for (std::size_t start_index = 0; !result && !executor_falls_short && remaining() > 0.0; ++start_index) {
      if (start_index == transfers.size()) {
        if (transfers.size() >= 3) break;
        std::vector<VecX> other;
        if (!resample(plan, other)) break;
        transfers.push_back(std::move(other));
      }
      const PhasedPolyline reference(transfers[start_index], plan.approach_path, t_pre, T);
      double margin = nlp_margin;
      settings.extra_clearance_times.clear();
      for (int run = 0; run < 3 && remaining() > 0.0; ++run) {
        settings.margin = margin;
        TrajectoryProblem problem(data, settings);
        VecX x0;
        if (run == 0) {
          x0 = problem.initialGuess(reference);
        } else {
          x0 = last_x_;
        }
        problem.normaliseCosts(x0);
        // Half the resolution above what the verification needs: a posture
        // at the relaxed bound keeps some room for the motion between samples.
        problem.relaxClearanceBounds(x0, verificationMargin() + 0.5 * options_.resolution);
        OptimizerOptions optimizer = options_.optimizer;
        optimizer.deadline = deadline_;
        plan.optimizer = optimize(problem, problem.variableLower(), problem.variableUpper(),
                                  problem.constraintLower(), problem.constraintUpper(), x0, optimizer);
        ++plan.optimizer_runs;
        plan.warm_start = static_cast<int>(start_index);
        last_x_ = plan.optimizer.x;
        // A feasible last iterate is a valid trajectory even when Ipopt
        // stopped at its limits before certifying optimality (reported).
        if (!plan.optimizer.feasible) {
          plan.message = "warm start " + std::to_string(start_index) + ": Ipopt " + plan.optimizer.status +
                         " without a feasible point";
          break;
        }
        const CubicBSplinePath spline = problem.path(plan.optimizer.x);
        double factor = 1.0;
        std::unique_ptr<JointPath> scaled = withinLimits(spline, options_.base_mode, factor);
        progress("verification (continuous clearance check)");
        const auto t_verify = Clock::now();
        TrajectorySamples samples =
            sampleTrajectory(model_, *scaled, options_.base_mode, placement_.R_IB, placement_.c_I);
        ClearanceFigures clearance = trajectoryClearanceFigures(*full_, *grasp_, samples, t_pre * factor,
                                                                verificationMargin(), options_.resolution);
        plan.times.verification += secondsSince(t_verify);
        if (clearance.clear) {
          plan.time_scale = factor;
          plan.pregrasp_time = t_pre * factor;
          plan.plan_samples = std::move(samples);
          plan.plan_clearance = std::move(clearance);
          progress("verification (the executed motion, full plant)");
          const auto t_execute = Clock::now();
          const bool checked = verifyExecution(plan);
          plan.times.verification += secondsSince(t_execute);
          if (!checked) break;  // the deadline passed inside the check
          executed_ = std::move(scaled);
          if (plan.execution.verified) {
            result = std::move(executed_);
            break;
          }
          const bool tracked = plan.execution.final_position_error <= options_.execution.position_tolerance &&
                               plan.execution.final_angle_error <= options_.execution.angle_tolerance &&
                               plan.execution.limits_respected;
          if (plan.execution.clearance.clear || !tracked) {
            executor_falls_short = true;
            break;
          }
          const double shortfall = verificationMargin() - plan.execution.clearance.overall_minimum;
          if (shortfall > 0.0) margin += std::min(shortfall, 0.03) + 0.002;
          addClosestInstants(plan.execution.executed.time, plan.execution.clearance.per_sample, factor, T,
                             settings.extra_clearance_times);
          plan.message = "execution check failed (" + plan.execution.problem + ")";
        } else {
          addClosestInstants(samples.time, clearance.per_sample, factor, T, settings.extra_clearance_times);
          plan.message = "clearance re-check failed (" + clearance.violation + ")";
        }
        plan.message += "; optimised again with margin " + std::to_string(margin) + " m and clearance rows at " +
                        std::to_string(settings.extra_clearance_times.size()) + " more instants";
      }
    }
    plan.times.optimization = secondsSince(t0) - plan.times.verification;

    if (result) {
      plan.trajectory = std::move(result);
      plan.status = PlanStatus::Success;
      plan.message.clear();
    } else if (!withinBudget(plan, "the optimisation and verification (" + plan.message + ")")) {
      return;
    } else if (executed_) {
      // Planned and clear as planned, but the executor does not do it: the
      // trajectory goes out for inspection, flagged.
      plan.trajectory = std::move(executed_);
      plan.status = PlanStatus::ExecutionNotVerified;
      plan.message = "the executed motion falls short: " + plan.execution.problem;
    } else {
      // Fallback: the sampled path and the approach, rest-to-rest, with the
      // base held (the path was checked at the start attitude).
      plan.status = PlanStatus::OptimizerNotConverged;
      plan.fallback = true;
      plan.base_mode = BaseMode::Held;
      const std::string why = plan.optimizer_runs == 0
                                  ? std::string("the time budget ran out before the optimisation")
                                  : "Ipopt: " + plan.optimizer.status;
      plan.message = (plan.message.empty() ? "" : plan.message + "; ") + why +
                     "; the trajectory is the sampled path, time-parameterised, base held";
      const WaypointPath waypoints =
          WaypointPath::withLimits(fallbackWaypoints(plan), 0.8 * rate_limit_, acceleration_limit_);
      double factor = 1.0;
      plan.trajectory = withinLimits(waypoints, BaseMode::Held, factor);
      plan.time_scale = factor;
      plan.pregrasp_time = factor * waypoints.knotTimes()[plan.sampled_path.size() - 1];
      const auto t_verify = Clock::now();
      plan.plan_samples = sampleTrajectory(model_, *plan.trajectory, BaseMode::Held, placement_.R_IB, placement_.c_I);
      plan.plan_clearance = trajectoryClearanceFigures(*full_, *grasp_, plan.plan_samples, plan.pregrasp_time,
                                                       verificationMargin(), options_.resolution);
      plan.times.verification += secondsSince(t_verify);
      RobotState start;
      start.q = start_q_;
      start.u = VecX::Zero(model_.nv);
      plan.execution_scenario = executionScenario(model_, options_.robot_file, start, planTrajectory(model_, plan),
                                                  torque_limit_, options_.base_torque_limit, options_.execution);
    }
    if (!withinBudget(plan, "the figures of the plan")) return;
    figures(plan);
    if (plan.status == PlanStatus::Success && options_.base_mode == BaseMode::Free &&
        plan.plan_figures.final_drift > std::max(options_.drift_reduction * plan.straight_figures.final_drift,
                                                 options_.drift_floor)) {
      plan.status = PlanStatus::DriftNotReduced;
      plan.message = "the plan's final drift " + std::to_string(plan.plan_figures.final_drift) +
                     " rad is not 1/" + std::to_string(static_cast<int>(std::lround(1.0 / options_.drift_reduction))) +
                     " of straight interpolation's " + std::to_string(plan.straight_figures.final_drift) + " rad";
    }
  }

  // Runs the trajectory through the executor it is handed to and checks the
  // executed motion (execution_check.hpp); false when the deadline passed
  // inside the run.
  bool verifyExecution(CapturePlan& plan) {
    RobotState start;
    start.q = start_q_;
    start.u = VecX::Zero(model_.nv);
    plan.execution_scenario = executionScenario(model_, options_.robot_file, start, planTrajectory(model_, plan),
                                                torque_limit_, options_.base_torque_limit, options_.execution);
    std::vector<GraspGoal> goals;
    for (const ArmGoal& g : goals_) goals.push_back({g.arm, g.X_IG});
    ExecutionOptions execution = options_.execution;
    execution.deadline = deadline_;
    try {
      plan.execution = checkExecution(model_, plan.execution_scenario, *full_, *grasp_, plan.pregrasp_time,
                                      verificationMargin(), options_.resolution, goals, execution);
    } catch (const DeadlineExpired&) {
      plan.message = "the execution check was cut short";
      return false;
    }
    return true;
  }

  // The instants (in the unscaled trajectory's time) where a checked motion
  // came closer than the verification margin plus one resolution: the local
  // minima of its per-sample clearance, at most 8 more per call, none
  // within 1 % of the duration of one already there.
  void addClosestInstants(const std::vector<double>& time, const std::vector<double>& per_sample, double factor,
                          double duration, std::vector<double>& instants) const {
    const double threshold = verificationMargin() + options_.resolution;
    std::vector<std::pair<double, double>> minima;  // (clearance, time)
    for (std::size_t k = 1; k + 1 < per_sample.size() && k < time.size(); ++k)
      if (per_sample[k] < threshold && per_sample[k] <= per_sample[k - 1] && per_sample[k] <= per_sample[k + 1])
        minima.emplace_back(per_sample[k], time[k] / factor);
    std::sort(minima.begin(), minima.end());
    int added = 0;
    for (const auto& [distance, t] : minima) {
      if (added == 8) break;
      if (!(t > 0.0 && t < duration)) continue;
      bool near = false;
      for (double existing : instants) near = near || std::abs(existing - t) < 0.01 * duration;
      if (near) continue;
      instants.push_back(t);
      ++added;
    }
  }

  // Another path to the pre-grasp: the sampling stage again with a seed
  // derived from the plan's (so the plan still depends on its seed alone).
  bool resample(CapturePlan& plan, std::vector<VecX>& path) {
    if (remaining() <= 0.0) return false;
    CollisionChecker checker(*full_, placement_.R_IB, placement_.c_I, planning_margin_, options_.resolution);
    SamplingPlannerOptions sampling;
    sampling.planner = options_.planner;
    sampling.seed = options_.seed * 2654435761u + 1u;
    sampling.time_budget = 0.25 * remaining();
    const SamplingPlanResult other = planJointPath(checker, bounds_, start_, plan.pregrasp_joints, sampling);
    plan.times.sampling += other.planning_time + other.simplification_time;
    if (!other.solved) return false;
    path = other.waypoints;
    return true;
  }

  void figures(CapturePlan& plan) {
    plan.plan_figures = trajectoryFigures(model_, plan.plan_samples, plan.base_mode);
    const WaypointPath sampled = WaypointPath::withLimits(fallbackWaypoints(plan), 0.8 * rate_limit_, acceleration_limit_);
    plan.sampled_figures = trajectoryFigures(
        model_, sampleTrajectory(model_, sampled, plan.base_mode, placement_.R_IB, placement_.c_I), plan.base_mode);
    const VecX end = plan.plan_samples.joints.back();
    const WaypointPath straight({start_, end}, {plan.trajectory->duration()});
    const TrajectorySamples straight_samples =
        sampleTrajectory(model_, straight, plan.base_mode, placement_.R_IB, placement_.c_I);
    plan.straight_figures = trajectoryFigures(model_, straight_samples, plan.base_mode);
    plan.straight_clearance = trajectoryClearanceFigures(*full_, *grasp_, straight_samples, plan.pregrasp_time,
                                                         verificationMargin(), options_.resolution);
    // Predicted tool errors at the end, at the base pose the motion produces.
    const VecX& q_end = plan.plan_samples.configuration.back();
    for (const ArmGoal& goal : goals_) {
      const Vec6 e = toolPoseError(model_, data_, goal.arm, goal.X_IG, q_end);
      plan.final_tool_position_error = std::max(plan.final_tool_position_error, e.head<3>().norm());
      plan.final_tool_angle_error = std::max(plan.final_tool_angle_error, e.tail<3>().norm());
    }
  }

  const Model& model_;
  const CaptureTarget& target_;
  const CapturePlannerOptions& options_;
  Data data_;
  BaseMotionData base_;
  Deadline deadline_;  // the whole call's (started with it): every stage polls it
  JointBounds bounds_;
  VecX rate_limit_, acceleration_limit_, torque_limit_;
  VecX start_q_, start_;
  BasePlacement placement_;
  std::unique_ptr<CollisionModel> full_, grasp_;
  double planning_margin_ = 0.0;
  double start_clearance_ = std::numeric_limits<double>::infinity();
  std::vector<std::optional<Eigen::Isometry3d>> grasp_goals_;
  std::vector<ArmGoal> goals_;
  VecX last_x_;
  std::unique_ptr<JointPath> executed_;  // the last trajectory the executor ran
};

}  // namespace

CapturePlan planCapture(const Model& model, const CaptureTarget& target, const RobotState& start,
                        const CapturePlannerOptions& options) {
  Planner planner(model, target, start, options);
  return planner.run();
}

JointTrajectory planTrajectory(const Model& model, const CapturePlan& plan) {
  if (plan.plan_samples.time.empty()) throw std::invalid_argument("planTrajectory: the plan has no trajectory");
  const TrajectorySamples& s = plan.plan_samples;
  const int n = static_cast<int>(s.time.size());
  JointTrajectory trajectory;
  trajectory.names = controlCoordinateNames(model);
  trajectory.time = s.time;
  const int coordinates = 3 + model.nj;
  trajectory.position.resize(n, coordinates);
  trajectory.rate.resize(n, coordinates);
  trajectory.acceleration.resize(n, coordinates);
  const Vec3 rpy0 = rollPitchYawFromRotation(plan.R_IB0);
  for (int k = 0; k < n; ++k) {
    if (plan.base_mode == BaseMode::Free) {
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
    if (plan.base_mode == BaseMode::Held || k == 0 || k == n - 1) {
      trajectory.acceleration.row(k).head<3>().setZero();
      continue;
    }
    trajectory.acceleration.row(k).head<3>() =
        (trajectory.rate.row(k + 1).head<3>() - trajectory.rate.row(k - 1).head<3>()) / (s.time[k + 1] - s.time[k - 1]);
  }
  return trajectory;
}

}  // namespace srw
