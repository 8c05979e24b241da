#include "planning/trajectory_figures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/base_motion.hpp"
#include "core/free_floating.hpp"
#include "planning/so3.hpp"

namespace srw {

TrajectorySamples sampleTrajectory(const Model& model, const JointPath& path, BaseMode mode, const Mat3& R_IB0,
                                   const Vec3& c_I, int per_interval, int minimum_samples, int refinement) {
  const std::vector<double> knots = path.knotTimes();
  const int intervals = static_cast<int>(knots.size()) - 1;
  const int per = std::max(per_interval, (minimum_samples + intervals - 1) / std::max(intervals, 1));
  TrajectorySamples s;
  for (int i = 0; i < intervals; ++i)
    for (int k = 0; k < per; ++k) s.time.push_back(knots[i] + (knots[i + 1] - knots[i]) * k / per);
  s.time.push_back(knots.back());

  Data data(model);
  BaseMotionData base(model);
  VecX q, qd, qdd;
  // Free base attitude by the exponential midpoint rule with w from the base
  // rows of core's mass matrix (zero momentum).
  auto angularVelocity = [&](double t, const Mat3& R) {
    path.evaluate(t, q, qd, qdd);
    const VecX q_full = configurationWithCenterOfMass(model, base, R, c_I, q);
    return Vec3(zeroMomentumSpeeds(model, data, q_full, qd).segment<3>(3));
  };
  Mat3 R = R_IB0;
  for (std::size_t k = 0; k < s.time.size(); ++k) {
    if (k > 0) {
      const double t0 = s.time[k - 1], t1 = s.time[k];
      const double h = (t1 - t0) / refinement;
      for (int r = 0; r < refinement; ++r) R = R * so3::exp(angularVelocity(t0 + (r + 0.5) * h, R) * h);
    }
    path.evaluate(s.time[k], q, qd, qdd);
    s.joints.push_back(q);
    s.joint_rates.push_back(qd);
    s.joint_accelerations.push_back(qdd);
    s.R_IB_free.push_back(R);
    s.w_IB_B_free.push_back(angularVelocity(s.time[k], R));
    s.configuration.push_back(
        configurationWithCenterOfMass(model, base, mode == BaseMode::Free ? R : R_IB0, c_I, s.joints.back()));
  }
  return s;
}

double finalDrift(const TrajectorySamples& s) {
  return so3::log(s.R_IB_free.front().transpose() * s.R_IB_free.back()).norm();
}

TrajectoryFigures trajectoryFigures(const Model& model, const TrajectorySamples& s, BaseMode mode) {
  TrajectoryFigures f;
  Data data(model);
  const std::size_t n = s.time.size();
  f.duration = s.time.back() - s.time.front();
  const Mat3 R0 = s.R_IB_free.front();
  double torque_square_integral = 0.0;
  VecX nu(model.nv - 3), nu_dot(model.nv - 3);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 drift = so3::log(R0.transpose() * s.R_IB_free[k]);
    f.peak_drift = std::max(f.peak_drift, drift.norm());
    if (k + 1 == n) {
      f.final_drift_vector = drift;
      f.final_drift = drift.norm();
    }
    // Forces at the pose each mode gives the base (the torques do not depend
    // on the attitude; the held figure uses the start attitude).
    // Held: w_IB = 0 and no base force (the base translates at zero linear
    // momentum); the base torque is what the attitude controller applies.
    const VecX& q = s.configuration[k];
    nu << Vec3::Zero(), s.joint_rates[k];
    nu_dot << Vec3::Zero(), s.joint_accelerations[k];
    const VecX held =
        zeroBaseForceInverseDynamics(model, data, q, zeroLinearMomentumSpeeds(model, data, q, nu), nu_dot);
    // Free: nothing on the base, zero momentum.
    const VecX free_joint_torques = zeroBaseWrenchInverseDynamics(
        model, data, q, zeroMomentumSpeeds(model, data, q, s.joint_rates[k]), s.joint_accelerations[k]);
    const Vec3 T_B = held.head<3>();
    f.base_torque_held.push_back(T_B);
    f.peak_base_torque = std::max(f.peak_base_torque, T_B.norm());
    f.peak_base_torque_axis = std::max(f.peak_base_torque_axis, T_B.cwiseAbs().maxCoeff());
    if (k + 1 < n) torque_square_integral += T_B.squaredNorm() * (s.time[k + 1] - s.time[k]);
    f.peak_joint_torque_held = std::max(f.peak_joint_torque_held, held.tail(model.nj).cwiseAbs().maxCoeff());
    f.peak_joint_torque_free = std::max(f.peak_joint_torque_free, free_joint_torques.cwiseAbs().maxCoeff());
    f.joint_torque.push_back(mode == BaseMode::Held ? VecX(held.tail(model.nj)) : free_joint_torques);
    f.peak_joint_rate = std::max(f.peak_joint_rate, s.joint_rates[k].cwiseAbs().maxCoeff());
    if (k > 0) f.joint_path_length += (s.joints[k] - s.joints[k - 1]).norm();
  }
  f.base_torque_rms = f.duration > 0.0 ? std::sqrt(torque_square_integral / f.duration) : 0.0;
  return f;
}

ClearanceFigures trajectoryClearanceFigures(const CollisionModel& full, const CollisionModel& grasp,
                                            const TrajectorySamples& s, double t_switch, double margin,
                                            double resolution) {
  ClearanceFigures f;
  f.minimum.fill(std::numeric_limits<double>::infinity());
  f.time.fill(0.0);
  CollisionData cd(full);
  const int n = static_cast<int>(s.time.size());
  int split = 0;
  while (split + 1 < n && s.time[split + 1] <= t_switch + 1e-12) ++split;
  TrajectoryClearanceOptions options;
  options.margin = margin;
  options.resolution = resolution;
  f.clear = true;
  for (int part = 0; part < 2; ++part) {
    const int begin = part == 0 ? 0 : split, end = part == 0 ? split : n - 1;
    if (end <= begin && part == 1) continue;
    const CollisionModel& cm = part == 0 ? full : grasp;
    ConfigurationSamples samples;
    for (int k = begin; k <= end; ++k) {
      samples.time.push_back(s.time[k]);
      samples.q.push_back(s.configuration[k]);
    }
    const TrajectoryClearance r = trajectoryClearance(cm, cd, samples, options);
    for (int c = 0; c < kPairCategoryCount; ++c) {
      const SampleMinimum& m = r.by_category[c];
      if (m.distance.pair >= 0 && m.distance.distance < f.minimum[c]) {
        f.minimum[c] = m.distance.distance;
        f.pair[c] = cm.pairName(m.distance.pair);
        f.time[c] = m.time;
      }
    }
    if ((r.violation || r.unresolved) && f.clear) {
      f.clear = false;
      f.violation = r.unresolved ? "motion check unresolved (step limit)"
                                 : cm.pairName(r.violation_pair.pair) + " at " +
                                       std::to_string(r.violation_pair.distance) + " m, t = " +
                                       std::to_string(r.violation_time) + " s";
    }
  }
  f.overall_minimum = *std::min_element(f.minimum.begin(), f.minimum.end());
  ClearanceOptions options_min;
  options_min.per_category = false;
  for (int k = 0; k < n; ++k) {
    const CollisionModel& cm = k <= split ? full : grasp;
    f.per_sample.push_back(clearance(cm, cd, s.configuration[k], options_min).minimum.distance);
  }
  return f;
}

}  // namespace srw
