#pragma once
// The robot with a planned joint motion imposed and the base left to the
// physics, integrated with core's forward dynamics (Dormand-Prince, tight
// tolerances): the independent reference the planner's tests check its
// predicted base motion and clearance against.
//   free base: zero base wrench; the base accelerations from the base rows
//     of M u_dot + Q_N = 0 with the joints' accelerations prescribed;
//   held base: the attitude fixed (w = 0), only the translation follows,
//     with no force.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <vector>

#include "core/dynamics.hpp"
#include "core/integrators.hpp"
#include "core/kinematics.hpp"
#include "planning/joint_path.hpp"

namespace srw::testing {

struct DrivenState {
  VecX q, u, joint_acceleration;
};

/// States at `times` (ascending, from 0) of the motion that starts at rest
/// with the base at start_q's base pose and the joints on `path`.
inline std::vector<DrivenState> drivenMotion(const Model& model, const VecX& start_q, const JointPath& path,
                                             bool base_held, const std::vector<double>& times) {
  Data data(model);
  const int nj = model.nj;
  VecX y(13);
  y.head<7>() = start_q.head<7>();
  y.segment<4>(3).normalize();
  y.tail<6>().setZero();
  const OdeRightHandSide f = [&](double t, const VecX& state, VecX& y_dot) {
    VecX joints, rates, accelerations;
    path.evaluate(t, joints, rates, accelerations);
    VecX q(model.nq), u(model.nv), q_dot(model.nq);
    q << state.head<7>(), joints;
    u << state.tail<6>(), rates;
    const MatX& M = massMatrix(model, data, q);
    const VecX Q_N = nonlinearEffects(model, data, q, u);
    configurationRate(model, q, u, q_dot);
    y_dot.setZero(13);
    y_dot.head<7>() = q_dot.head<7>();
    if (base_held)
      y_dot.segment<3>(7) = -M.topLeftCorner<3, 3>().llt().solve(M.topRightCorner(3, nj) * accelerations + Q_N.head<3>());
    else
      y_dot.tail<6>() = -M.topLeftCorner<6, 6>().llt().solve(M.topRightCorner(6, nj) * accelerations + Q_N.head<6>());
  };
  AdaptiveOptions options;
  options.relative_tolerance = 1e-10;
  options.absolute_tolerance = 1e-12;
  options.max_step = 0.05;
  DormandPrince integrator(options);
  std::vector<DrivenState> out;
  double t = 0.0;
  for (double next : times) {
    if (next > t) {
      EXPECT_EQ(integrator.integrate(f, t, next, y, [](VecX& s) { s.segment<4>(3).normalize(); }).status,
                AdaptiveResult::Status::Success);
      t = next;
    }
    DrivenState s;
    VecX joints, rates;
    path.evaluate(next, joints, rates, s.joint_acceleration);
    s.q.resize(model.nq);
    s.u.resize(model.nv);
    s.q << y.head<7>(), joints;
    s.u << y.tail<6>(), rates;
    out.push_back(s);
  }
  return out;
}

}  // namespace srw::testing
