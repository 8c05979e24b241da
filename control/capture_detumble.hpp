#pragma once
/// @file
/// The capture and the detumble as one run: the grasps close on the target
/// (checked against position and velocity tolerances, then the capture
/// impulse, core/closed_chain.hpp), and the cooperative detumble law
/// (cooperative_detumble.hpp) brings the captured system to rest on the
/// closed-chain plant. No files: the caller writes them.
///
/// Loop. The law runs every `period` and its torques are held over the
/// period (zero-order hold) while classical RK4 with the same step advances
/// the closed chain; after every step the state is projected back onto the
/// welds' manifold (projectClosedChainState). The state is augmented by
/// the external angular impulse integral of R_IB T_B dt, so the angular
/// momentum balance L(t) - L(0) - J(t) = 0 is checked (the base torque is
/// the only external action; linear momentum must stay constant).
///
/// Convergence: the run is detumbled at the first recorded instant from
/// which on the target's angular rate |w_T| stays below `rate_tolerance`
/// and the base attitude error below `attitude_tolerance` up to the end.
#include <functional>
#include <string>
#include <vector>

#include "control/cooperative_detumble.hpp"
#include "core/closed_chain.hpp"

namespace srw {

struct CaptureDetumbleSettings {
  double duration = 60.0;         ///< [s] after the capture
  double period = 0.005;          ///< [s] control period = RK4 step
  double output_interval = 0.05;  ///< [s] history sampling
  Vec3 rpy_setpoint = Vec3::Zero();  ///< base attitude set-point [rad]
  DetumbleGains gains;
  DetumbleLimits limits;
  double rate_tolerance = 1e-4;      ///< [rad/s]
  double attitude_tolerance = 1e-6;  ///< [rad]
  /// The grasps close only when every tool is this close to its handle.
  double capture_position_tolerance = 0.01;  ///< [m]
  double capture_rotation_tolerance = 0.02;  ///< [rad]
  double capture_velocity_tolerance = 0.2;   ///< [m/s] and [rad/s], relative tool-handle twist
  /// 0: every grasp closes at the capture. > 0: the grasps close one by one
  /// in the model's weld order, this long apart [s] (one arm, then two,
  /// ...), each checked against the tolerances when it closes; the law
  /// acts through the grasps closed so far (the open arms get their
  /// velocity-product compensation only) and the base holds its attitude
  /// of the first closing until the last grasp has closed.
  double closing_interval = 0.0;
  /// Gripper closing time [s] (> 0) over which the capture impulse is taken
  /// as delivered, for the holding figure of CaptureReport: the model's
  /// capture is impulsive (rigid welds), a real gripper's is not, and the
  /// mean wrench Lambda_k / closing_time it must transmit is what the
  /// joint torque limit is checked against.
  double closing_time = 0.1;
};

/// One recorded instant.
struct DetumbleSample {
  double time = 0.0;             ///< [s] since the capture
  double target_rate = 0.0;      ///< |w_T| [rad/s]
  double relative_rate = 0.0;    ///< |w_T - w_B| [rad/s]
  double relative_speed = 0.0;   ///< target centre of mass relative to the base [m/s]
  Vec3 target_rpy = Vec3::Zero();  ///< target attitude [rad]
  Vec3 base_rpy = Vec3::Zero();    ///< base attitude [rad]
  Vec3 base_torque = Vec3::Zero(); ///< applied [N m], base axes
  double peak_joint_torque = 0.0;  ///< applied, over all joints [N m]
  std::vector<double> grasp_force;     ///< |f_i| of the realised grasp wrench per weld [N]
  std::vector<double> internal_force;  ///< |internal part of f_i| per weld [N]
  double position_drift = 0.0;   ///< max weld position error [m]
  double rotation_drift = 0.0;   ///< max weld rotation error [rad]
  Vec3 linear_momentum = Vec3::Zero();   ///< [kg m/s]
  Vec3 angular_momentum = Vec3::Zero();  ///< about the system centre of mass [kg m^2/s]
  Vec3 angular_balance = Vec3::Zero();   ///< L(t) - L(0) - J(t)
  double kinetic_energy = 0.0;   ///< [J]
  double grasp_gap = 0.0;        ///< before the capture: largest tool-handle distance [m]; 0 after
  VecX q_robot;                  ///< the robot's configuration (size robot.nq), for the 3D view
  Eigen::Isometry3d X_IT = Eigen::Isometry3d::Identity();  ///< target frame T in I, for the 3D view
};

/// One closing: the welds closed together at that instant.
struct GraspClosing {
  double time = 0.0;                 ///< [s] since the capture
  std::vector<int> arms;             ///< arm indices closed at this instant
  int closed = 0;                    ///< grasps closed after it
  double energy_lost = 0.0;          ///< [J] from the impulse (closed form)
  double kinetic_energy_before = 0.0, kinetic_energy_after = 0.0;  ///< [J], measured
  double linear_momentum_change = 0.0;   ///< |P_after - P_before| [kg m/s]
  double angular_momentum_change = 0.0;  ///< [kg m^2/s]
};

struct CaptureReport {
  std::vector<GraspClosing> closings;  ///< in time order (one when all close at once)
  std::vector<double> impulse_force;   ///< |linear part of the impulse| per weld [N s]
  std::vector<double> impulse_torque;  ///< |angular part| per weld [N m s]
  double energy_lost = 0.0;            ///< [J], over all closings
  double linear_momentum_change = 0.0;   ///< largest of the closings' [kg m/s]
  double angular_momentum_change = 0.0;  ///< [kg m^2/s]
  std::vector<double> position_gap;    ///< tool-handle distance per weld at closing [m]
  std::vector<double> rotation_gap;    ///< [rad]
  std::vector<double> closing_speed;   ///< |relative linear velocity| per weld [m/s]
  /// Holding figure (settings.closing_time = dt): the capture impulse of
  /// weld k, Lambda_k = [p_k; h_k] (linear at the grasp point, angular; N s,
  /// N m s, in I), spread evenly over dt is the mean grasp wrench
  /// F_k = Lambda_k / dt; the arm transmits it statically with the joint
  /// torques tau_k = J_k^T F_k (J_k: the arm's columns of its tool Jacobian
  /// at the capture posture). The grasp holds within the limits when every
  /// |tau_k| <= the joint torque limit. A mean, not a peak: a gripper whose
  /// force rises and falls over dt peaks higher (x2 for a triangle).
  std::vector<double> closing_force;         ///< |p_k| / dt per weld [N]
  std::vector<double> closing_torque;        ///< |h_k| / dt per weld [N m]
  std::vector<double> closing_joint_torque;  ///< max |tau_k| per weld [N m]
  double peak_closing_joint_torque = 0.0;    ///< over the welds [N m]
  bool closing_within_limits = true;         ///< peak_closing_joint_torque <= joint limit (no limit: true)
};

struct CaptureDetumbleResult {
  enum class Status { Detumbled, NotDetumbled, GraspTooFar, SingularGrasp };
  Status status = Status::NotDetumbled;
  std::string message;
  CaptureReport capture;
  std::vector<DetumbleSample> history;
  double detumble_time = -1.0;       ///< [s] since the capture; < 0: not reached
  double peak_joint_torque = 0.0;    ///< applied [N m]
  double peak_base_torque = 0.0;     ///< applied, largest axis [N m]
  double peak_internal_force = 0.0;  ///< [N]
  double peak_grasp_force = 0.0;     ///< [N]
  bool limits_respected = true;
  double saturated_fraction = 0.0;   ///< of the control instants
  double max_position_drift = 0.0, max_rotation_drift = 0.0;
  double linear_momentum_drift = 0.0, angular_momentum_drift = 0.0;
  double final_target_rate = 0.0, final_attitude_error = 0.0;
  double wall_time = 0.0, real_time_factor = 0.0;
};

const char* statusName(CaptureDetumbleResult::Status status);

/// Closes the grasps of `model` on the state (q, u) (closed-chain
/// coordinates, the target's part its free motion up to now), applies the
/// capture impulse, and runs the detumble. Tolerances not met give the
/// status GraspTooFar with the weld and the gap in the message (nothing is
/// simulated). Throws std::invalid_argument for non-finite or mis-sized
/// states or settings that are not positive.
CaptureDetumbleResult captureAndDetumble(const ClosedChainModel& model, VecX q, VecX u,
                                         const CaptureDetumbleSettings& settings,
                                         const std::function<void(double)>& progress = nullptr);

}  // namespace srw
