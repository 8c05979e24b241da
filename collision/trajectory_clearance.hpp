#pragma once
/// @file
/// Clearance along a sampled trajectory (what `srclear --trajectory` runs),
/// and the reader of joint trajectory CSV files.
///
/// Trajectory CSV. It reads `srw-trajectory/1` files (core/joint_trajectory.hpp: `time`,
/// `base_roll`..., `arm1/link1`, `arm1/link1_rate`, `arm1/link1_acc`...)
/// and, more loosely, any CSV time history with these columns: a header row,
/// then one row per sample, comma-separated; blank lines and lines starting
/// with '#' are skipped. Column names are matched after removing a unit
/// suffix (`_s`, `_m`, `_rad`, `_deg`; `_deg` converts degrees, no suffix
/// means SI units):
///   time, t                    required, strictly increasing [s]
///   <arm>/<link>, q_<arm>_<link>  the joint angle of that link's joint, e.g.
///                              `arm1/link1`, `arm1/link1_deg`, `q_arm2_link7_rad`;
///                              every joint of the robot is required
///   p_x p_y p_z | base_x base_y base_z     optional base position [m]
///   base_roll base_pitch base_yaw | roll pitch yaw | quat_w quat_x quat_y quat_z
///                              optional base attitude (R_IB = Rz(yaw) Ry(pitch) Rx(roll))
/// Other columns (rates, accelerations, torques...) are ignored. Without base
/// columns the base pose is the default configuration's. It is looser than
/// core's reader (readJointTrajectoryCsv) on purpose: srexec's history.csv,
/// with the base pose as simulated, is what `make demo` checks.
#include <array>
#include <string>
#include <vector>

#include "collision/motion_check.hpp"

namespace srw {

/// Samples of a trajectory: times [s] and configurations (size nq).
struct ConfigurationSamples {
  std::vector<double> time;
  std::vector<VecX> q;
};

/// Reads a trajectory CSV (above). `q_default` (size nq) gives the base pose
/// when the file has no base columns. Throws InputError naming the file, the
/// line and the column.
ConfigurationSamples loadTrajectoryCsv(const Model& model, const std::string& file_name, const VecX& q_default);

/// Accepted column names of joint `joint`'s angle, without unit suffix.
std::vector<std::string> jointColumnNames(const Model& model, int joint);

struct TrajectoryClearanceOptions {
  double margin = 0.0;       ///< [m]
  double resolution = 1e-3;  ///< of the motion check between samples [m]
  bool continuous = true;    ///< run the motion check between consecutive samples
};

/// A minimum over the samples and where it occurs.
struct SampleMinimum {
  PairDistance distance;
  int sample = -1;
  double time = 0.0;
};

struct TrajectoryClearance {
  SampleMinimum minimum;
  std::array<SampleMinimum, kPairCategoryCount> by_category;
  /// The first configuration found closer than the margin: at a sample or,
  /// by the motion check, between samples `segment` and `segment + 1`.
  bool violation = false;
  bool violation_between_samples = false;
  int violation_segment = -1;
  double violation_time = 0.0;
  PairDistance violation_pair;
  /// The motion check between samples gave up (step limit) somewhere.
  bool unresolved = false;
  int motion_steps = 0;  ///< configurations the motion checks evaluated
};

/// Per-category minima at the samples, and (options.continuous) the motion
/// check between consecutive samples with the margin and resolution of the
/// options. `clear` when no violation and nothing unresolved.
TrajectoryClearance trajectoryClearance(const CollisionModel& cm, CollisionData& cd,
                                        const ConfigurationSamples& samples,
                                        const TrajectoryClearanceOptions& options = {});

}  // namespace srw
