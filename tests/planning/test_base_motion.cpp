// The planner's predicted free drift (trajectory_figures.hpp) against
// integrating the base's forward dynamics with the joints driven. The base
// relations themselves (core/base_motion.hpp, core/free_floating.hpp) are
// tested in tests/core/test_free_floating.cpp.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "core/dynamics.hpp"
#include "core/free_floating.hpp"
#include "core/integrators.hpp"
#include "core/kinematics.hpp"
#include "core/robot_file.hpp"
#include "planning/joint_path.hpp"
#include "planning/so3.hpp"
#include "planning/trajectory_figures.hpp"
#include "tests/support/random_state.hpp"
#include "tests/support/reference_robot.hpp"

namespace srw {
namespace {

const Model& robot() { return testing::referenceRobot(); }

TEST(BaseMotion, FreeDriftPredictionMatchesTheBaseDynamics) {
  // Drive the joints along a path and integrate only the base by its forward
  // dynamics (zero base wrench, the joints' accelerations prescribed): the
  // attitude at the end matches the planner's prediction from momentum
  // conservation (trajectory_figures.hpp).
  const Model& model = robot();
  Data data(model);
  std::mt19937 rng(14);
  const VecX q0 = testing::randomConfiguration(model, rng);
  const VecX goal = q0.tail(model.nj) + 0.8 * testing::randomSpeeds(model, rng, 0.0, 1.0).tail(model.nj);
  const WaypointPath path({q0.tail(model.nj), goal}, {4.0});
  const Mat3 R0 = baseRotation(q0);
  const Vec3 c_I = systemCenterOfMass(model, data, q0);

  const TrajectorySamples predicted = sampleTrajectory(model, path, BaseMode::Free, R0, c_I, 20, 400, 4);

  VecX y(13);  // base configuration (7) and base speeds (6)
  y.head<7>() = q0.head<7>();
  y.tail<6>().setZero();
  const OdeRightHandSide f = [&](double t, const VecX& state, VecX& y_dot) {
    VecX joints, qd, qdd;
    path.evaluate(t, joints, qd, qdd);
    VecX q(model.nq), u(model.nv);
    q << state.head<7>(), joints;
    u << state.tail<6>(), qd;
    const MatX& M = massMatrix(model, data, q);
    const Eigen::Matrix<double, 6, 6> M_bb = M.topLeftCorner<6, 6>();
    const VecX Q_N = nonlinearEffects(model, data, q, u);
    const Vec6 rhs = -(M.topRightCorner(6, model.nj) * qdd + Q_N.head<6>());
    VecX q_dot(model.nq);
    configurationRate(model, q, u, q_dot);
    y_dot.resize(13);
    y_dot.head<7>() = q_dot.head<7>();
    y_dot.tail<6>() = M_bb.llt().solve(rhs);
  };
  AdaptiveOptions options;
  options.relative_tolerance = 1e-11;
  options.absolute_tolerance = 1e-13;
  DormandPrince integrator(options);
  ASSERT_EQ(integrator.integrate(f, 0.0, 4.0, y, [](VecX& s) { s.segment<4>(3).normalize(); }).status,
            AdaptiveResult::Status::Success);
  VecX q_end(model.nq);
  q_end << y.head<7>(), goal;
  const Mat3 R_end = baseRotation(q_end);
  const double drift = so3::log(R0.transpose() * R_end).norm();
  ASSERT_GT(drift, 1e-3);  // the motion does turn the base
  EXPECT_LT(so3::log(R_end.transpose() * predicted.R_IB_free.back()).norm(), 1e-6 * drift + 1e-9);
  // ... and the centre-of-mass placement of the base is right too.
  EXPECT_LT((q_end.head<3>() - predicted.configuration.back().head<3>()).norm(), 1e-7);
}

}  // namespace
}  // namespace srw
