#pragma once
/// @file
/// The goal stage of the capture, as facts about the target rather than the
/// luck of a random restart: each arm's grasp set enumerated on a fixed grid,
/// the reach of a handle no posture attains, and the combination of the
/// arms' postures chosen by an exhaustive search at that grid's resolution.
/// Nothing here draws a random number, so the planner's seed cannot change
/// whether a goal exists.
///
/// Grasp set. With its tool frame on a handle's grasp frame an arm of n
/// joints keeps an (n - 6)-dimensional self-motion (one for the reference
/// robot's 7-joint arms), in one or several branches. Its branches are met
/// as IKFast discretises a free joint: the arm's first n - 6 joints are set
/// to a grid `free_joint_step` apart over their planning bounds and the other
/// six solved (damped least squares) from fixed seeds (the start, the
/// straight posture, a Halton sequence over the bounds); every fixed seed is
/// also solved with all joints free, so a branch whose free-joint range falls
/// between grid values is met too. For a 7-joint arm each branch met is then
/// followed along its self-motion (the Jacobian's null space) in steps of
/// `trace_step` in every joint, each step projected back onto the grasp
/// frame, until it closes on itself, reaches a planning bound or a
/// singularity: the set holds each branch at that resolution. With more
/// joints the grid itself is the enumeration. Angles are wrapped by 2 pi
/// into the bounds where that fits.
///
/// Base. The base attitude is the start's; its position follows the system
/// centre of mass, which does not move (core/base_motion.hpp): with the arm's
/// first moment S_a(q_a) and the others' S_o, both in base axes,
///   p_IB = c_I - R_IB (S_o + S_a(q_a)) / m_total,
/// and the solve includes that recoil in its Jacobian exactly. An arm's set
/// is computed with the other arms at their start joints; the combination
/// is re-solved with every arm at once afterwards.
///
/// Postures kept: inside the bounds, clear by the margin on their own (the
/// arm against itself, the base and the target; its tool may touch the
/// target at the grasp), with a pre-grasp posture (the tool moved back along
/// the approach by the standoff, solved by continuation) clear of the target
/// too. Each is scored (weights in GraspSetOptions):
///   score = w_c min(clearance, c_cap) + w_m manipulability
///         + w_b min(bound distance, b_cap) - w_t travel - w_r reaction,
/// travel the largest joint change from the start [rad] and reaction the
/// base attitude change a straight joint-space move from the start would
/// cause to first order, |G_a(q) (q_a - q_a,start)| [rad] (G: core/base_motion.hpp).
///
/// Reach. When no posture of an arm attains its grasp frame, the set says
/// which part fails: the position (then `position_distance`, the least
/// distance from the tool point to the handle's point over all postures) or
/// only the orientation (the position is attained; `angle_distance`, the
/// least rotation between the tool frame and the grasp frame with the tool
/// point on the handle). Both are minima over a deterministic multi-start
/// search, so they depend on the target alone.
///
/// Combination. Two arms' postures are compatible when their links are the
/// margin apart at the grasp and at the pre-grasp (the base placed by both).
/// A depth-first search over the arms, with the compatibility of every pair
/// of postures of every pair of arms computed beforehand and a bound on the
/// score still attainable, returns the best-scored combinations of mutually
/// compatible postures: whenever one exists on the grid it is found.
#include <optional>
#include <string>
#include <vector>

#include "core/deadline.hpp"
#include "planning/configuration_checker.hpp"
#include "planning/inverse_kinematics.hpp"

namespace srw {

struct GraspSetOptions {
  /// Grid of the free joints [rad]: for a 7-joint arm it only seeds the
  /// branches (each is then traced at trace_step); with more joints it is
  /// the enumeration's resolution.
  double free_joint_step = 10.0 * 3.14159265358979323846 / 180.0;
  int halton_seeds = 14;         ///< fixed seeds per grid value, besides the start and zero
  /// One free joint (a 7-joint arm): each branch met on the grid is then
  /// followed along its self-motion in steps of this size (max-norm) [rad].
  double trace_step = 3.0 * 3.14159265358979323846 / 180.0;
  int max_trace_steps = 400;     ///< per direction of a branch
  int max_iterations = 60;       ///< of one damped least-squares solve
  int seed_iterations = 40;      ///< ... from a grid seed (most that fail, fail early)
  double tolerance = 1e-10;      ///< position [m] and angle [rad] of a solution
  double orientation_length = 1.0;  ///< [m/rad] weight of the rotation error
  double duplicate_distance = 1e-4; ///< [rad] max-norm: solutions closer are one
  int pregrasp_steps = 3;        ///< continuation steps from the grasp to the pre-grasp
  // Score weights (see the file comment).
  double weight_clearance = 1.0, clearance_cap = 0.2;  ///< [1/m], [m]
  double weight_manipulability = 0.05;
  double weight_bound = 0.2, bound_cap = 0.5;          ///< [1/rad], [rad]
  double weight_travel = 0.05;                         ///< [1/rad]
  double weight_reaction = 2.0;                        ///< [1/rad]
};

/// One posture of an arm at its handle.
struct GraspPosture {
  VecX joints;      ///< the arm's joints at the grasp (size: the arm's joint count) [rad]
  VecX pregrasp;    ///< the arm's joints at the pre-grasp [rad]
  double clearance = 0.0;       ///< on its own at the grasp (self, base, target) [m]
  double manipulability = 0.0;  ///< Yoshikawa's measure of the 6 x n tool Jacobian
  double bound_distance = 0.0;  ///< to the nearest planning bound [rad]
  double travel = 0.0;          ///< max |q - q_start| over the arm's joints [rad]
  double reaction = 0.0;        ///< first-order base attitude change of a straight move [rad]
  double score = 0.0;
};

/// What keeps an arm from its handle.
enum class ReachKind { Reachable, PositionUnreachable, OrientationUnreachable };

/// One arm's grasp set at one handle.
struct ArmGraspSet {
  int arm = -1;
  std::vector<GraspPosture> postures;  ///< kept postures, best score first
  int solutions = 0;          ///< postures attaining the grasp frame before the clearance filter
  int grid_values = 0;        ///< free-joint grid values searched
  ReachKind reach = ReachKind::Reachable;
  double position_distance = 0.0;  ///< when PositionUnreachable [m]
  double angle_distance = 0.0;     ///< when OrientationUnreachable [rad]
  /// When solutions > 0 but none is kept: why the best-scored one was not
  /// (the closest pair and its distance, or the pre-grasp's problem).
  std::string rejection;
  /// The problem's deadline passed before the set was complete (what it
  /// holds then is a part of the set, and its reach is not established).
  bool timed_out = false;
};

/// What the goal stage knows of the robot and the target.
struct GraspProblem {
  const Model* model = nullptr;
  BasePlacement base;          ///< start attitude, system centre of mass
  JointBounds bounds;
  VecX start_joints;           ///< size nj
  /// Per arm (size: number of arms): the grasp and pre-grasp frames of its
  /// tool in I, or none for an arm without a handle (it keeps its start).
  std::vector<std::optional<Eigen::Isometry3d>> grasp, pregrasp;
  double margin = 0.0;         ///< [m]
  /// Polled between solves: enumeration and combination stop when it passes.
  Deadline deadline;
};

/// Enumerates arm `arm`'s grasp set. `grasp_checker` lets the tools touch the
/// target, `full_checker` does not (both at `problem.margin`); each is used
/// by this call alone (clone them for parallel calls).
ArmGraspSet enumerateGraspSet(const GraspProblem& problem, int arm, ConfigurationChecker& grasp_checker,
                              ConfigurationChecker& full_checker, const GraspSetOptions& options = {});

/// One combination: per arm, an index into its set's postures (0 for an
/// arm without a handle), and the sum of the scores.
struct GraspCombination {
  std::vector<int> posture;
  double score = 0.0;
};

/// The arms' joints (size nj) of a combination at the grasp (or the
/// pre-grasp); arms without a handle at their start.
VecX combinationJoints(const GraspProblem& problem, const std::vector<ArmGraspSet>& sets,
                       const GraspCombination& combination, bool pregrasp = false);

/// Up to `count` best-scored combinations of pairwise compatible postures
/// (best first); empty when none exists. `sets` has one entry per arm (an
/// arm without a handle: an empty set, kept at its start).
std::vector<GraspCombination> bestCombinations(const GraspProblem& problem, const std::vector<ArmGraspSet>& sets,
                                               ConfigurationChecker& grasp_checker, ConfigurationChecker& full_checker,
                                               int count);

}  // namespace srw
