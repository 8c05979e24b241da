#pragma once
/// @file
/// What a joint trajectory does to the base and how close it comes to
/// collisions, evaluated independently of the optimiser: the free base's
/// attitude from the base rows of core's mass matrix (zero momentum,
/// integrated on a fine grid), the held base's torque and every joint torque
/// from core's inverse dynamics (free_floating.hpp: held base,
/// zeroBaseForceInverseDynamics with the base not turning; free base,
/// zeroBaseWrenchInverseDynamics), and
/// the clearance with the collision library's sampled and continuous checks
/// at the base pose the motion produces.
#include <array>
#include <vector>

#include "collision/trajectory_clearance.hpp"
#include "planning/joint_path.hpp"
#include "planning/trajectory_problem.hpp"

namespace srw {

/// Samples of a trajectory with its base: times on the pieces' knots
/// subdivided evenly, joint states, the free base's attitude (R_IB) and
/// angular velocity, and the full configuration for the chosen base mode
/// (free: that attitude; held: the start attitude), base placed by the
/// centre of mass.
struct TrajectorySamples {
  std::vector<double> time;
  std::vector<VecX> joints, joint_rates, joint_accelerations;
  std::vector<Mat3> R_IB_free;
  std::vector<Vec3> w_IB_B_free;
  std::vector<VecX> configuration;  ///< size nq, for the chosen base mode
};

/// Samples `path` at its knot times, each interval split into `per_interval`
/// steps (at least `minimum_samples` in all); the free base attitude is
/// integrated with the exponential midpoint rule on that grid, refined
/// `refinement` times.
TrajectorySamples sampleTrajectory(const Model& model, const JointPath& path, BaseMode mode, const Mat3& R_IB0,
                                   const Vec3& c_I, int per_interval = 8, int minimum_samples = 200,
                                   int refinement = 4);

/// Free base: |Log(R_0^T R(T))| of the samples' attitude [rad].
double finalDrift(const TrajectorySamples& samples);

struct TrajectoryFigures {
  double duration = 0.0;              ///< [s]
  double final_drift = 0.0;           ///< free base: |Log(R_0^T R(T))| [rad]
  Vec3 final_drift_vector = Vec3::Zero();  ///< Log(R_0^T R(T)), base axes [rad]
  double peak_drift = 0.0;            ///< free base: max over time [rad]
  double peak_base_torque = 0.0;      ///< held base: max |T_B| [N m]
  double peak_base_torque_axis = 0.0; ///< held base: max |T_B component| [N m]
  double base_torque_rms = 0.0;       ///< held base: sqrt(mean |T_B|^2) [N m]
  double peak_joint_torque_free = 0.0;  ///< max |tau| over joints, free base [N m]
  double peak_joint_torque_held = 0.0;  ///< max |tau| over joints, held base [N m]
  double peak_joint_rate = 0.0;       ///< [rad/s]
  double joint_path_length = 0.0;     ///< sum over samples of |dq| [rad]
  std::vector<Vec3> base_torque_held; ///< per sample [N m]
  std::vector<VecX> joint_torque;     ///< per sample, for the chosen mode [N m]
};

/// Figures of sampled trajectory (free drift, held torque, joint torques for
/// `mode`).
TrajectoryFigures trajectoryFigures(const Model& model, const TrajectorySamples& samples, BaseMode mode);

/// Clearance along the samples: the full model up to `t_switch`, the grasp
/// model after it (tools may touch the target), each with the continuous
/// motion check between samples.
struct ClearanceFigures {
  bool clear = false;  ///< no violation of the margin, nothing unresolved
  std::array<double, kPairCategoryCount> minimum;  ///< per category over the samples [m] (inf: no pair)
  std::array<std::string, kPairCategoryCount> pair;   ///< the pair at the minimum
  std::array<double, kPairCategoryCount> time;        ///< when [s]
  double overall_minimum = 0.0;
  std::vector<double> per_sample;  ///< minimum over all pairs at each sample [m]
  std::string violation;           ///< description of the first violation
};
ClearanceFigures trajectoryClearanceFigures(const CollisionModel& full, const CollisionModel& grasp,
                                            const TrajectorySamples& samples, double t_switch, double margin,
                                            double resolution);

}  // namespace srw
