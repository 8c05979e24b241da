#include "planning/grasp_set.hpp"

#include "core/base_motion.hpp"
#include "core/kinematics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>

namespace srw {
namespace {

constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

Vec3 rotationVector(const Mat3& R) {
  const Eigen::AngleAxisd angle_axis(R);
  return angle_axis.angle() * angle_axis.axis();
}

Vec6 poseError(const Eigen::Isometry3d& X_desired, const Eigen::Isometry3d& X) {
  Vec6 e;
  e.head<3>() = X_desired.translation() - X.translation();
  e.tail<3>() = rotationVector(X_desired.linear() * X.linear().transpose());
  return e;
}

// Radical-inverse (Halton) coordinate `index` in base `base`, in (0, 1).
double halton(int index, int base) {
  double f = 1.0, r = 0.0;
  for (int i = index + 1; i > 0; i /= base) {
    f /= base;
    r += f * (i % base);
  }
  return r;
}

// The tool of one arm in I with the base placed by the centre of mass; the
// other arms' first moment is fixed.
class ArmSolver {
 public:
  ArmSolver(const GraspProblem& problem, int arm, const GraspSetOptions& options)
      : model_(*problem.model), arm_(arm), options_(options), R_IB_(problem.base.R_IB), c_I_(problem.base.c_I) {
    const Arm& a = model_.arms[arm];
    first_ = a.first_joint;
    n_ = static_cast<int>(a.bodies.size());
    lower_ = problem.bounds.lower.segment(first_, n_);
    upper_ = problem.bounds.upper.segment(first_, n_);
    other_moment_ = firstMomentWithoutArm(model_, arm, problem.start_joints);
  }

  int size() const { return n_; }
  const VecX& lower() const { return lower_; }
  const VecX& upper() const { return upper_; }

  // Tool pose in I and its Jacobian over the arm's joints, the base placed
  // by the centre of mass with the other arms at their start (its recoil is
  // in the Jacobian).
  void tool(const VecX& joints, Eigen::Isometry3d& X_IT, Matrix6X& J) {
    armToolWithRecoil(model_, arm_, R_IB_, c_I_, other_moment_, joints, chain_, X_IT, J);
  }

  // Into the bounds: by 2 pi where that fits, else clamped.
  void bound(VecX& joints) const {
    for (int i = 0; i < n_; ++i) {
      while (joints[i] > upper_[i] && joints[i] - kTwoPi >= lower_[i]) joints[i] -= kTwoPi;
      while (joints[i] < lower_[i] && joints[i] + kTwoPi <= upper_[i]) joints[i] += kTwoPi;
      joints[i] = std::clamp(joints[i], lower_[i], upper_[i]);
    }
  }

  enum class Task { Pose, Position };

  // Damped least squares (Levenberg-Marquardt damping) on the joints marked
  // active; the others stay. The position task is the pose task with the
  // rotation rows weighted zero. Returns the final error.
  Vec6 solve(const Eigen::Isometry3d& goal, VecX& joints, const std::vector<bool>& active, Task task,
             int max_iterations = -1) {
    if (max_iterations < 0) max_iterations = options_.max_iterations;
    const double l = task == Task::Position ? 0.0 : options_.orientation_length;
    Vec6 weight;
    weight << 1.0, 1.0, 1.0, l, l, l;
    bound(joints);
    Eigen::Isometry3d X, X_trial;
    tool(joints, X, J_);
    Vec6 e = poseError(goal, X);
    auto done = [&](const Vec6& error) {
      return error.head<3>().norm() <= options_.tolerance &&
             (task == Task::Position || error.tail<3>().norm() <= options_.tolerance);
    };
    double norm = weight.cwiseProduct(e).squaredNorm();
    double damping = 1e-4;
    for (int iteration = 0; iteration < max_iterations && !done(e); ++iteration) {
      Ja_.resize(6, n_);
      for (int i = 0; i < n_; ++i) Ja_.col(i) = active[i] ? Vec6(weight.cwiseProduct(J_.col(i))) : Vec6::Zero();
      const Vec6 ew = weight.cwiseProduct(e);
      const Eigen::Matrix<double, 6, 6> JJt = Ja_ * Ja_.transpose();
      bool improved = false;
      for (int attempt = 0; attempt < 12 && !improved; ++attempt) {
        const Vec6 y = (JJt + damping * Eigen::Matrix<double, 6, 6>::Identity()).llt().solve(ew);
        trial_ = joints;
        trial_.noalias() += Ja_.transpose() * y;
        bound(trial_);
        tool(trial_, X_trial, J_trial_);
        const Vec6 e_trial = poseError(goal, X_trial);
        const double norm_trial = weight.cwiseProduct(e_trial).squaredNorm();
        if (norm_trial < norm) {
          joints = trial_;
          J_.swap(J_trial_);
          e = e_trial;
          norm = norm_trial;
          damping = std::max(damping / 3.0, 1e-12);
          improved = true;
        } else {
          damping *= 4.0;
        }
      }
      if (!improved) break;
    }
    return e;
  }

  // A unit vector spanning the null space of the 6 x 7 tool Jacobian at
  // `joints` (the self-motion's direction): [-A^-1 b; 1] for J = [A b]
  // when A is well conditioned, else from the SVD.
  VecX selfMotionDirection(const VecX& joints) {
    Eigen::Isometry3d X;
    tool(joints, X, J_);
    VecX null(n_);
    if (n_ == 7) {
      const Eigen::Matrix<double, 6, 6> A = J_.leftCols<6>();
      const Eigen::PartialPivLU<Eigen::Matrix<double, 6, 6>> lu(A);
      if (std::abs(lu.determinant()) > 1e-8) {
        null.head<6>() = -lu.solve(Vec6(J_.col(6)));
        null[6] = 1.0;
        return null.normalized();
      }
    }
    Eigen::JacobiSVD<MatX> svd(MatX(J_), Eigen::ComputeFullV);
    return svd.matrixV().col(n_ - 1);
  }

  // The least rotation error with the tool point held on the goal's point:
  // the position task first, the orientation in its null space (task
  // priority, damped), from `joints`. Returns the angle [rad] when the
  // position is attained (to 1e-7 m), infinity otherwise.
  double leastAngleAtPosition(const Eigen::Isometry3d& goal, VecX joints) {
    double best = std::numeric_limits<double>::infinity();
    Eigen::Isometry3d X;
    for (int iteration = 0; iteration < 4 * options_.max_iterations; ++iteration) {
      tool(joints, X, J_);
      const Vec6 e = poseError(goal, X);
      if (e.head<3>().norm() < 1e-7) best = std::min(best, e.tail<3>().norm());
      const MatX Jp = J_.topRows<3>(), Jw = J_.bottomRows<3>();
      const double damping = 1e-6;
      const MatX Jp_pinv = Jp.transpose() * (Jp * Jp.transpose() + damping * Mat3::Identity()).inverse();
      const MatX N = MatX::Identity(n_, n_) - Jp_pinv * Jp;
      const MatX JwN = Jw * N;
      const VecX dq_p = Jp_pinv * e.head<3>();
      const Vec3 residual = e.tail<3>() - Jw * dq_p;
      const VecX dq_w = N * (JwN.transpose() * (JwN * JwN.transpose() + 1e-4 * Mat3::Identity()).inverse() * residual);
      const VecX step = dq_p + 0.5 * dq_w;
      if (step.norm() < 1e-12) break;
      joints += step;
      bound(joints);
    }
    return best;
  }

 private:
  const Model& model_;
  int arm_;
  const GraspSetOptions& options_;
  Mat3 R_IB_;
  Vec3 c_I_;
  int first_ = 0, n_ = 0;
  VecX lower_, upper_;
  Vec3 other_moment_;
  ArmChainKinematics chain_;
  Matrix6X J_, J_trial_, Ja_;
  VecX trial_;
};

double maxAbs(const VecX& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

// max |a_i - b_i|, the difference taken modulo 2 pi for the joints whose
// bounds span a full turn (there the two ends are one posture).
double wrappedDistance(const VecX& a, const VecX& b, const VecX& lower, const VecX& upper) {
  double d = 0.0;
  for (int i = 0; i < a.size(); ++i) {
    const double difference = a[i] - b[i];
    d = std::max(d, std::abs(upper[i] - lower[i] >= kTwoPi - 1e-9 ? std::remainder(difference, kTwoPi) : difference));
  }
  return d;
}

// Grid values of the free joints (every combination), each over its bounds.
std::vector<VecX> freeJointGrid(const VecX& lower, const VecX& upper, int free, double step) {
  std::vector<VecX> grid{VecX::Zero(free)};
  for (int f = 0; f < free; ++f) {
    const double span = upper[f] - lower[f];
    // A joint whose bounds span a full turn needs no second end value.
    const bool full_turn = span >= kTwoPi - 1e-9;
    const int count = std::max(1, static_cast<int>(std::ceil(span / step - 1e-9)) + (full_turn ? 0 : 1));
    std::vector<VecX> extended;
    for (const VecX& partial : grid)
      for (int k = 0; k < count; ++k) {
        VecX value = partial;
        value[f] = count == 1 ? 0.5 * (lower[f] + upper[f]) : lower[f] + span * k / (full_turn ? count : count - 1);
        extended.push_back(value);
      }
    grid = std::move(extended);
  }
  return grid;
}

}  // namespace

ArmGraspSet enumerateGraspSet(const GraspProblem& problem, int arm, ConfigurationChecker& grasp_checker,
                              ConfigurationChecker& full_checker, const GraspSetOptions& options) {
  const Model& model = *problem.model;
  if (arm < 0 || arm >= static_cast<int>(model.arms.size()) || !problem.grasp.at(arm) || !problem.pregrasp.at(arm))
    throw std::invalid_argument("enumerateGraspSet: arm without a grasp frame");
  const Eigen::Isometry3d& goal = *problem.grasp[arm];
  const Eigen::Isometry3d& pregrasp_goal = *problem.pregrasp[arm];
  ArmSolver solver(problem, arm, options);
  const Arm& a = model.arms[arm];
  const int n = solver.size();
  const int free = std::max(0, n - 6);
  const VecX start = problem.start_joints.segment(a.first_joint, n);

  ArmGraspSet set;
  set.arm = arm;
  const std::vector<VecX> grid = freeJointGrid(solver.lower(), solver.upper(), free, options.free_joint_step);
  set.grid_values = static_cast<int>(grid.size());

  // Fixed seeds for the solved joints: the start, the straight posture, a
  // Halton sequence over the bounds.
  std::vector<VecX> fixed_seeds{start, VecX::Zero(n)};
  static const int primes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};
  for (int s = 0; s < options.halton_seeds; ++s) {
    VecX seed(n);
    for (int i = 0; i < n; ++i)
      seed[i] = solver.lower()[i] + halton(s, primes[i % 16]) * (solver.upper()[i] - solver.lower()[i]);
    fixed_seeds.push_back(seed);
  }
  std::vector<bool> active(n, true);
  for (int f = 0; f < free; ++f) active[f] = false;

  auto reaches = [&](const Vec6& e) {
    return e.head<3>().norm() <= 10 * options.tolerance && e.tail<3>().norm() <= 10 * options.tolerance;
  };
  // Seeds of the branches: the free-joint grid (each value solved from the
  // neighbours' solutions and the fixed seeds).
  std::vector<VecX> seeds_found, previous;
  for (const VecX& value : grid) {
    if (problem.deadline.expired()) {
      set.timed_out = true;
      return set;
    }
    // Seven joints: the branches are traced below, the grid only has to
    // meet each; more joints: the grid is the enumeration, so each value
    // also starts from its neighbour's solutions.
    std::vector<VecX> seeds = free == 1 ? std::vector<VecX>() : previous;
    seeds.insert(seeds.end(), fixed_seeds.begin(), fixed_seeds.end());
    std::vector<VecX> found;
    for (VecX joints : seeds) {
      joints.head(free) = value;
      const Vec6 e = solver.solve(goal, joints, active, ArmSolver::Task::Pose, options.seed_iterations);
      if (!reaches(e)) continue;
      bool duplicate = false;
      for (const VecX& f : found) duplicate = duplicate || maxAbs(f - joints) < options.duplicate_distance;
      if (!duplicate) found.push_back(joints);
    }
    seeds_found.insert(seeds_found.end(), found.begin(), found.end());
    previous = std::move(found);
  }
  // And every fixed seed with all joints free (the least-norm solve lands on
  // whichever branch is nearest): a branch whose free-joint range falls
  // between two grid values is still met.
  if (free == 1)
    for (VecX joints : fixed_seeds) {
      const Vec6 e = solver.solve(goal, joints, std::vector<bool>(n, true), ArmSolver::Task::Pose,
                                  options.seed_iterations);
      if (reaches(e)) seeds_found.push_back(joints);
    }
  std::vector<VecX> solutions;
  if (free != 1) {
    solutions = seeds_found;
  } else {
    // One free joint: each branch of the self-motion is a curve; follow it
    // from every seed not already on a traced one, in steps of trace_step
    // (max-norm), each step projected back onto the grasp frame.
    const double h = options.trace_step;
    const std::vector<bool> all(n, true);
    auto traced = [&](const VecX& q) {
      for (const VecX& t : solutions)
        if (wrappedDistance(q, t, solver.lower(), solver.upper()) < 1.5 * h) return true;
      return false;
    };
    for (const VecX& seed : seeds_found) {
      if (problem.deadline.expired()) {
        set.timed_out = true;
        return set;
      }
      if (traced(seed)) continue;
      std::vector<VecX> curve{seed};
      bool closed = false;
      for (int direction : {+1, -1}) {
        if (closed) break;
        VecX q = seed;
        VecX previous_null;
        for (int step = 0; step < options.max_trace_steps; ++step) {
          VecX null = solver.selfMotionDirection(q);
          if (step == 0) null *= direction;
          else if (null.dot(previous_null) < 0.0) null = -null;
          previous_null = null;
          VecX next = q + h * null / maxAbs(null);
          // A planning bound ends the branch, unless it is the seam of a
          // joint whose bounds span a full turn (the posture wraps round).
          bool at_bound = false;
          for (int i = 0; i < n; ++i)
            at_bound = at_bound || ((next[i] < solver.lower()[i] || next[i] > solver.upper()[i]) &&
                                    solver.upper()[i] - solver.lower()[i] < kTwoPi - 1e-9);
          if (at_bound) break;
          VecX projected = next;
          const Vec6 e = solver.solve(goal, projected, all, ArmSolver::Task::Pose);
          if (!reaches(e) || wrappedDistance(projected, q, solver.lower(), solver.upper()) > 2.0 * h) break;
          if (step > 2 && wrappedDistance(projected, seed, solver.lower(), solver.upper()) < h) {
            closed = true;  // back where it began: the branch is a loop
            break;
          }
          curve.push_back(projected);
          q = projected;
        }
      }
      solutions.insert(solutions.end(), curve.begin(), curve.end());
    }
  }
  set.solutions = static_cast<int>(solutions.size());

  if (solutions.empty()) {
    // Reach: the least tool-point distance over every posture (all joints
    // free), from the grid and the fixed seeds; then, if the point is
    // attained, the least rotation with the point held.
    std::vector<bool> all(n, true);
    double least = std::numeric_limits<double>::infinity();
    std::vector<VecX> attaining;
    for (const VecX& value : grid)
      for (VecX joints : fixed_seeds) {
        if (problem.deadline.expired()) {
          set.timed_out = true;
          return set;
        }
        joints.head(free) = value;
        const Vec6 e = solver.solve(goal, joints, all, ArmSolver::Task::Position);
        least = std::min(least, e.head<3>().norm());
        if (e.head<3>().norm() < 1e-7 && attaining.size() < 64) attaining.push_back(joints);
      }
    if (least > 1e-6) {
      set.reach = ReachKind::PositionUnreachable;
      set.position_distance = least;
    } else {
      set.reach = ReachKind::OrientationUnreachable;
      double angle = std::numeric_limits<double>::infinity();
      for (const VecX& joints : attaining) angle = std::min(angle, solver.leastAngleAtPosition(goal, joints));
      set.angle_distance = angle;
    }
    return set;
  }

  // Keep the postures clear on their own with a clear pre-grasp; score them.
  BaseMotionData base(model);
  Data data(model);
  double best_rejected = -std::numeric_limits<double>::infinity();
  for (const VecX& joints_arm : solutions) {
    if (problem.deadline.expired()) {
      set.timed_out = true;
      break;
    }
    VecX joints = problem.start_joints;
    joints.segment(a.first_joint, n) = joints_arm;
    GraspPosture posture;
    posture.joints = joints_arm;
    posture.clearance = grasp_checker.clearance(joints, arm, false);
    std::string problem_text;
    if (posture.clearance < problem.margin) {
      problem_text = "at the grasp " + grasp_checker.closestPair(joints, arm, false);
    } else {
      // The pre-grasp by continuation along the approach; every step clear
      // on its own (the tool may touch only at the grasp), the pre-grasp
      // clear of the target too.
      VecX step_joints = joints_arm;
      for (int k = 1; k <= options.pregrasp_steps && problem_text.empty(); ++k) {
        const double s = static_cast<double>(k) / options.pregrasp_steps;
        Eigen::Isometry3d X = goal;
        X.translation() = (1.0 - s) * goal.translation() + s * pregrasp_goal.translation();
        VecX next = step_joints;
        const Vec6 e = solver.solve(X, next, std::vector<bool>(n, true), ArmSolver::Task::Pose);
        if (!reaches(e) || maxAbs(next - step_joints) > 0.5) {
          problem_text = "its straight approach leaves the arm's reach or jumps between postures";
          break;
        }
        step_joints = next;
        joints.segment(a.first_joint, n) = step_joints;
        ConfigurationChecker& checker = k == options.pregrasp_steps ? full_checker : grasp_checker;
        if (checker.clearance(joints, arm, false) < problem.margin)
          problem_text = (k == options.pregrasp_steps ? "at the pre-grasp " : "on the approach ") +
                         checker.closestPair(joints, arm, false);
      }
      posture.pregrasp = step_joints;
    }
    if (!problem_text.empty()) {
      if (posture.clearance > best_rejected) {
        best_rejected = posture.clearance;
        set.rejection = problem_text;
      }
      continue;
    }
    joints.segment(a.first_joint, n) = joints_arm;
    const VecX q = configurationWithCenterOfMass(model, base, problem.base.R_IB, problem.base.c_I, joints);
    posture.manipulability = manipulability(model, data, arm, q, options.orientation_length);
    posture.bound_distance = std::min((joints_arm - solver.lower()).minCoeff(), (solver.upper() - joints_arm).minCoeff());
    posture.travel = maxAbs(joints_arm - start);
    // computeBaseMotion ran inside configurationWithCenterOfMass.
    posture.reaction = (base.G.middleCols(a.first_joint, n) * (joints_arm - start)).norm();
    posture.score = options.weight_clearance * std::min(posture.clearance, options.clearance_cap) +
                    options.weight_manipulability * posture.manipulability +
                    options.weight_bound * std::min(posture.bound_distance, options.bound_cap) -
                    options.weight_travel * posture.travel - options.weight_reaction * posture.reaction;
    set.postures.push_back(std::move(posture));
  }
  // Ties (none in practice) keep the grid order: deterministic either way.
  std::stable_sort(set.postures.begin(), set.postures.end(),
                   [](const GraspPosture& x, const GraspPosture& y) { return x.score > y.score; });
  return set;
}

VecX combinationJoints(const GraspProblem& problem, const std::vector<ArmGraspSet>& sets,
                       const GraspCombination& combination, bool pregrasp) {
  VecX joints = problem.start_joints;
  for (std::size_t arm = 0; arm < sets.size(); ++arm) {
    if (sets[arm].postures.empty()) continue;
    const Arm& a = problem.model->arms[arm];
    const GraspPosture& p = sets[arm].postures.at(combination.posture.at(arm));
    joints.segment(a.first_joint, a.bodies.size()) = pregrasp ? p.pregrasp : p.joints;
  }
  return joints;
}

std::vector<GraspCombination> bestCombinations(const GraspProblem& problem, const std::vector<ArmGraspSet>& sets,
                                               ConfigurationChecker& grasp_checker, ConfigurationChecker& full_checker,
                                               int count) {
  const Model& model = *problem.model;
  const int arms = static_cast<int>(sets.size());
  if (arms != static_cast<int>(model.arms.size())) throw std::invalid_argument("bestCombinations: one set per arm");
  // An arm without a handle has one choice, its start (index 0).
  std::vector<int> choices(arms);
  for (int a = 0; a < arms; ++a) {
    choices[a] = problem.grasp[a] ? static_cast<int>(sets[a].postures.size()) : 1;
    if (choices[a] == 0) return {};
  }
  auto score = [&](int a, int k) { return problem.grasp[a] ? sets[a].postures[k].score : 0.0; };
  auto place = [&](VecX& joints, int a, int k, bool pregrasp) {
    if (!problem.grasp[a]) return;
    const GraspPosture& p = sets[a].postures[k];
    joints.segment(model.arms[a].first_joint, model.arms[a].bodies.size()) = pregrasp ? p.pregrasp : p.joints;
  };
  // Pairwise compatibility, computed when first asked: -1 unknown.
  std::vector<std::vector<std::vector<signed char>>> memo(arms, std::vector<std::vector<signed char>>(arms));
  for (int a = 0; a < arms; ++a)
    for (int b = a + 1; b < arms; ++b) memo[a][b].assign(static_cast<std::size_t>(choices[a]) * choices[b], -1);
  auto compatible = [&](int a, int i, int b, int j) {
    signed char& m = memo[a][b][static_cast<std::size_t>(i) * choices[b] + j];
    if (m < 0) {
      VecX joints = problem.start_joints;
      place(joints, a, i, false);
      place(joints, b, j, false);
      bool ok = grasp_checker.armsClear(joints, a, b);
      if (ok) {
        place(joints, a, i, true);
        place(joints, b, j, true);
        ok = full_checker.armsClear(joints, a, b);
      }
      m = ok ? 1 : 0;
    }
    return m == 1;
  };
  // A pair of arms none of whose postures are compatible rules out every
  // combination. Proving that pair by pair costs choices_a x choices_b
  // checks, where the depth-first search below would first check every
  // compatible pair of the arms before it (3x the checks with three arms
  // when only the last two clash). Compatible pairs are found at once (the
  // best-scored postures first), and every answer lands in the memo the
  // search reads, so the result is the same.
  for (int a = 0; a < arms; ++a)
    for (int b = a + 1; b < arms; ++b) {
      bool any = false;
      for (int i = 0; i < choices[a] && !any; ++i) {
        if (problem.deadline.expired()) return {};
        for (int j = 0; j < choices[b] && !any; ++j) any = compatible(a, i, b, j);
      }
      if (!any) return {};
    }
  std::vector<double> best_remaining(arms + 1, 0.0);
  for (int a = arms - 1; a >= 0; --a) best_remaining[a] = best_remaining[a + 1] + score(a, 0);

  auto worse = [](const GraspCombination& x, const GraspCombination& y) { return x.score > y.score; };
  std::priority_queue<GraspCombination, std::vector<GraspCombination>, decltype(worse)> kept(worse);
  std::vector<int> chosen(arms, 0);
  std::function<void(int, double)> search = [&](int depth, double partial) {
    if (depth == arms) {
      GraspCombination c{chosen, partial};
      if (static_cast<int>(kept.size()) < count) {
        kept.push(c);
      } else if (partial > kept.top().score) {
        kept.pop();
        kept.push(c);
      }
      return;
    }
    for (int k = 0; k < choices[depth]; ++k) {
      if (problem.deadline.expired()) return;
      const double bound = partial + score(depth, k) + best_remaining[depth + 1];
      // Postures are sorted by score: no later one can do better.
      if (static_cast<int>(kept.size()) == count && bound <= kept.top().score) break;
      bool ok = true;
      for (int b = 0; b < depth && ok; ++b) ok = compatible(b, chosen[b], depth, k);
      if (!ok) continue;
      chosen[depth] = k;
      search(depth + 1, partial + score(depth, k));
    }
  };
  if (count > 0) search(0, 0.0);
  std::vector<GraspCombination> result;
  while (!kept.empty()) {
    result.push_back(kept.top());
    kept.pop();
  }
  std::reverse(result.begin(), result.end());
  return result;
}

}  // namespace srw
