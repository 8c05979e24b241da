#pragma once
/// @file
/// Time-parameterised reference trajectories of the control coordinates, and
/// their file format (`srw-trajectory/1`, CSV). The planner writes these, the
/// executor tracks them, the clearance checker reads them.
///
/// ## File format (CSV, one header row, SI units)
///
///     # srw-trajectory/1            <- optional comment lines start with '#'
///     time,base_roll,base_roll_rate,base_roll_acc,...,arm1/link1,arm1/link1_rate,arm1/link1_acc,...
///     0,0.0349,0,0,...
///     0.05,...
///
/// - Column 1 is `time` [s], strictly increasing, at least two rows.
/// - Then, for every coordinate, exactly three adjacent columns
///   `<name>`, `<name>_rate`, `<name>_acc`: position [rad], rate [rad/s] and
///   acceleration [rad/s^2] at that time.
/// - Coordinate names: `base_roll`, `base_pitch`, `base_yaw` (the base
///   attitude, R_IB = Rz(yaw) Ry(pitch) Rx(roll); optional as a group: when
///   absent the attitude reference is zero) and, for the joints, the name of
///   the body the joint moves (`arm1/link1` ... `arm3/link7`, model.hpp).
///   Bound to a robot (`bindTrajectory`), every joint of the model must
///   appear; columns may come in any coordinate order.
/// - Every row has as many fields as the header; fields are finite numbers;
///   blank lines and lines starting with '#' are ignored; spaces around
///   fields are allowed.
///
/// ## Interpolation
/// Between knots each coordinate is the quintic Hermite polynomial that
/// matches position, rate and acceleration at both knots: C2 in time (the
/// acceleration, hence the control torque's feed-forward, is continuous) and
/// exact at the knots. Before the first knot the first position is held, after
/// the last the last position, both with zero rate and acceleration (a
/// trajectory that should be followed without a jump ends at rest).
///
/// It lives in core/ because the executor (control/), the clearance checker
/// (collision/) and the planner (planning/) all read or write it.
#include <string>
#include <vector>

#include "core/model.hpp"

namespace srw {

/// Knots of a trajectory: `position(k, c)` is coordinate c at time[k].
struct JointTrajectory {
  std::vector<std::string> names;  ///< coordinate names, file order
  std::vector<double> time;        ///< [s], strictly increasing
  MatX position;                   ///< knots x coordinates [rad]
  MatX rate;                       ///< [rad/s]
  MatX acceleration;               ///< [rad/s^2]

  int knotCount() const { return static_cast<int>(time.size()); }
  int coordinateCount() const { return static_cast<int>(names.size()); }
  /// Index of a coordinate by name; -1 when absent.
  int coordinateIndex(const std::string& name) const;
  double startTime() const { return time.front(); }
  double endTime() const { return time.back(); }

  /// Interpolated position, rate and acceleration of every coordinate (file
  /// order) at time t (any t: held outside [startTime, endTime]). Outputs are
  /// resized to coordinateCount().
  void evaluate(double t, VecX& position_out, VecX& rate_out, VecX& acceleration_out) const;

  /// Checks sizes, finiteness, strictly increasing time and unique names;
  /// throws std::invalid_argument naming the problem (for trajectories built
  /// in code; the reader reports file errors as InputError).
  void validate() const;
};

/// Reads a trajectory file. Throws srw::InputError naming the file and the
/// line/column of the problem (missing file, bad header, wrong number of
/// fields, non-numbers, non-increasing time, fewer than two rows).
JointTrajectory readJointTrajectoryCsv(const std::string& file_name);

/// Parses trajectory text; `source` names it in errors.
JointTrajectory parseJointTrajectoryCsv(const std::string& text, const std::string& source);

/// The file text of a trajectory (full double precision, `# srw-trajectory/1`
/// comment first). Validates it first (std::invalid_argument).
std::string formatJointTrajectoryCsv(const JointTrajectory& trajectory);

/// Control-coordinate names of a robot: `base_roll`, `base_pitch`,
/// `base_yaw`, then each joint's body name, arm-major (the order of Theta).
std::vector<std::string> controlCoordinateNames(const Model& model);

/// Where each control coordinate of a robot is in a trajectory.
struct TrajectoryBinding {
  /// Per control coordinate (3 + nj, Theta order): column in the trajectory,
  /// or -1 when absent (only the base attitude may be absent: reference 0).
  std::vector<int> column;
};

/// Binds a trajectory to a robot: every joint must be present, the base
/// attitude all or none, no unknown names. Throws InputError with `source`
/// as the file name.
TrajectoryBinding bindTrajectory(const Model& model, const JointTrajectory& trajectory, const std::string& source);

}  // namespace srw
