#include "control/tuning/settling_bound.hpp"

#include <cmath>
#include <limits>

#include "control/control_coordinates.hpp"
#include "control/control_model.hpp"
#include "core/joint_trajectory.hpp"
#include "core/kinematics.hpp"

namespace srw {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

void massMatrixAt(const Model& model, Data& data, ControlModelKind kind, const VecX& theta, VecX& q, VecX& u,
                  MatX& Mc) {
  plantStateFromControlState(model, theta, VecX::Zero(theta.size()), Vec3::Zero(), Vec3::Zero(), q, u);
  controlMassMatrix(model, data, q, kind, Mc);
}

}  // namespace

double doubleIntegratorTime(double distance, double force_limit, double final_momentum) {
  if (!(distance > 0.0) || force_limit == kInfinity) return 0.0;
  if (!(force_limit > 0.0)) return kInfinity;
  final_momentum = std::max(0.0, final_momentum);
  // Accelerating all the way ends with momentum sqrt(2 F D): allowed?
  if (2.0 * force_limit * distance <= final_momentum * final_momentum)
    return std::sqrt(2.0 * distance / force_limit);
  // Accelerate to the peak, then brake to the allowed final momentum.
  const double peak = std::sqrt((2.0 * force_limit * distance + final_momentum * final_momentum) / 2.0);
  return (2.0 * peak - final_momentum) / force_limit;
}

VecX pathIntegral(const Model& model, ControlModelKind kind, const std::vector<VecX>& path) {
  const int n = 3 + model.nj;
  VecX D = VecX::Zero(n);
  if (path.size() < 2) return D;
  Data data(model);
  VecX q(model.nq), u(model.nv);
  MatX previous, current;
  massMatrixAt(model, data, kind, path[0], q, u, previous);
  for (std::size_t k = 1; k < path.size(); ++k) {
    massMatrixAt(model, data, kind, path[k], q, u, current);
    VecX step = path[k] - path[k - 1];
    for (int i = 0; i < 3; ++i) step[i] = wrappedAngleDifference(path[k][i], path[k - 1][i]);
    D.noalias() += 0.5 * (previous + current) * step;
    std::swap(previous, current);
  }
  return D;
}

SettlingBound perAxisSettlingBound(const Model& model, const Scenario& scenario, int samples) {
  SettlingBound bound;
  const int n = 3 + model.nj;
  if (scenario.reference.isTrajectory()) {
    bound.reason = "the reference is a trajectory (the bound is for a rest-to-rest set-point manoeuvre)";
    return bound;
  }
  if (scenario.initial_state.u.cwiseAbs().maxCoeff() > 1e-12) {
    bound.reason = "the initial state is not at rest";
    return bound;
  }
  samples = std::max(samples, 2);
  TrackingReference target, scratch;
  scenario.reference.evaluate(0.0, target, scratch);
  VecX theta0(n);
  controlCoordinates(model, scenario.initial_state.q, theta0);
  VecX delta = target.position - theta0;
  for (int i = 0; i < 3; ++i) delta[i] = wrappedAngleDifference(target.position[i], theta0[i]);

  std::vector<VecX> path;
  for (int k = 0; k <= samples; ++k) path.push_back(theta0 + delta * (static_cast<double>(k) / samples));
  const ControlModelKind kind = ControlModelKind::ZeroLinearMomentum;
  const VecX D = pathIntegral(model, kind, path);

  // Generalised force bounds (attitude: Tc_att = E^T T_B) over the path, and
  // the band's share of D at the target.
  const VecX& limit = scenario.controller.limits.torque;
  VecX force = limit;
  for (int i = 0; i < 3; ++i) force[i] = 0.0;
  for (const VecX& theta : path) {
    const Mat3 E = angularVelocityFromAngleRates(theta.head<3>());
    for (int i = 0; i < 3; ++i) {
      double f = 0.0;
      for (int k = 0; k < 3; ++k) f += std::abs(E(k, i)) * limit[k];  // inf * 0 cannot occur: |E_ki| limit >= 0
      if (std::isnan(f)) f = kInfinity;
      force[i] = std::max(force[i], f);
    }
  }
  Data data(model);
  VecX q(model.nq), u(model.nv);
  MatX Mc_target;
  massMatrixAt(model, data, kind, target.position, q, u, Mc_target);
  const double band = scenario.analysis.settling_band;
  const std::vector<std::string> names = controlCoordinateNames(model);

  bound.available = true;
  for (int i = 0; i < n; ++i) {
    AxisSettlingBound axis;
    axis.name = names[i];
    axis.distance = std::abs(delta[i]);
    axis.momentum_distance = std::abs(D[i]);
    axis.effective_inertia = axis.distance > 0.0 ? axis.momentum_distance / axis.distance : kNotANumber;
    axis.force_limit = force[i];
    const double band_share = Mc_target.row(i).cwiseAbs().sum() * band;
    const double reach = axis.momentum_distance - band_share;
    axis.time = doubleIntegratorTime(reach, force[i], std::sqrt(4.0 * force[i] * band_share));
    if (i < 3) bound.base_time = std::max(bound.base_time, axis.time);
    if (axis.time > bound.time || bound.limiting_axis < 0) {
      bound.time = axis.time;
      bound.limiting_axis = i;
    }
    bound.axes.push_back(axis);
  }
  return bound;
}

}  // namespace srw
