// Closed-chain dynamics of the robot holding a free target with welds
// (core/closed_chain.hpp), checked against independent computations:
// the tree in which the target is one more rigid body welded to an arm's
// last link, a dense KKT solve, the null-space formulation, finite
// differences of the weld errors, and the invariants (momentum, energy,
// work) over long runs.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <random>

#include "core/closed_chain.hpp"
#include "core/dynamics.hpp"
#include "core/integrators.hpp"
#include "core/kinematics.hpp"
#include "tests/support/grasped_target.hpp"
#include "tests/support/random_state.hpp"
#include "tests/support/reference_robot.hpp"

namespace srw {
namespace {

using testing::asymmetricTarget;
using testing::consistentSpeeds;
using testing::graspAt;
using testing::Grasped;
using testing::referenceRobot;

VecX randomJointTorques(const Model& robot, int nv, std::mt19937& rng, double size) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  VecX Q = VecX::Zero(nv);
  for (int j = 0; j < robot.nj; ++j) Q[6 + j] = size * unit(rng);
  return Q;
}

// Joint torques that accelerate each joint by about `acceleration` rad/s^2
// on its own (its diagonal mass-matrix entry at q): the wrist's light links
// get small torques, so long runs stay slow and smooth.
VecX scaledJointTorques(const Model& robot, const VecX& q, int nv, std::mt19937& rng, double acceleration) {
  Data data(robot);
  const VecX diagonal = massMatrix(robot, data, q.head(robot.nq)).diagonal();
  VecX Q = randomJointTorques(robot, nv, rng, acceleration);
  Q.segment(6, robot.nj) = Q.segment(6, robot.nj).cwiseProduct(diagonal.tail(robot.nj));
  return Q;
}

std::string scientific(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", x);
  return text;
}

double relative(const VecX& a, const VecX& b) { return (a - b).norm() / std::max(a.norm(), b.norm()); }

// ---------------------------------------------------------------------------
// The weld Jacobian and its velocity-product term are the derivatives of the
// weld errors (central differences along the motion).

TEST(ClosedChain, WeldJacobianAndBiasMatchFiniteDifferences) {
  const Model& robot = referenceRobot();
  std::mt19937 rng(1501);
  for (int trial = 0; trial < 5; ++trial) {
    // At e = 0 the rate of the rotation-vector error is exactly w_E - w_G.
    Grasped g = graspAt(robot, asymmetricTarget(), {0, 1, 2}, rng);
    const ClosedChainModel model(robot, asymmetricTarget(), g.welds);
    ClosedChainData data(model), other(model);
    const VecX u = consistentSpeeds(model, g.q, rng);
    VecX u_dot = VecX::Random(model.nv);
    weldKinematics(model, data, g.q, u);
    const MatX J = data.J;
    const VecX bias = data.bias;
    const double h = 1e-6;
    VecX q_plus = g.q, q_minus = g.q;
    integrateConfiguration(model, q_plus, h * u);
    integrateConfiguration(model, q_minus, -h * u);
    weldKinematics(model, other, q_plus, u);
    const VecX e_plus = other.error;
    const MatX J_plus = other.J;
    weldKinematics(model, other, q_minus, u);
    const VecX e_minus = other.error;
    const MatX J_minus = other.J;
    const VecX e_rate = (e_plus - e_minus) / (2 * h);
    EXPECT_LT((e_rate - J * u).norm(), 1e-7 * (1.0 + u.norm())) << "trial " << trial;
    // d/dt (J u) along the motion with speeds u + t u_dot.
    const VecX d_Ju = (J_plus * (u + h * u_dot) - J_minus * (u - h * u_dot)) / (2 * h);
    EXPECT_LT((d_Ju - J * u_dot - bias).norm(), 1e-6 * (1.0 + bias.norm())) << "trial " << trial;
    EXPECT_GT(bias.norm(), 1e-3);  // the check is not vacuous
  }
}

// ---------------------------------------------------------------------------
// One grasp: the closed chain equals the tree in which the target is part of
// the arm's last link (built here from the robot file with the combined
// inertia).

Model robotWithTargetWelded(const Model& robot, const FreeBody& target, const GraspWeld& weld) {
  Model combined = robot;
  const Arm& arm = combined.arms[weld.arm];
  Body& link = combined.bodies[arm.bodies.back()];
  Eigen::Isometry3d X_LE = Eigen::Isometry3d::Identity();
  X_LE.translation() = arm.p_LTool;
  const Eigen::Isometry3d X_LT = X_LE * weld.X_TG.inverse();
  const Vec3 c_link = link.p_LCm, c_target = X_LT * target.p_TCm;
  const double m = link.mass + target.mass;
  const Vec3 c = (link.mass * c_link + target.mass * c_target) / m;
  auto shift = [](double mass, const Vec3& d) { return mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()); };
  link.I_Cm_L = link.I_Cm_L + shift(link.mass, c_link - c) + X_LT.linear() * target.I_Cm_T * X_LT.linear().transpose() +
                shift(target.mass, c_target - c);
  link.mass = m;
  link.p_LCm = c;
  combined.finalize();
  return combined;
}

// Closed-chain speeds from the tree's: the target moves with the last link.
VecX closedSpeeds(const Model& robot, const ClosedChainModel& model, const VecX& q, const VecX& u_robot, int arm) {
  Data data(robot);
  forwardKinematics(robot, data, q.head(robot.nq));
  const int last = robot.arms[arm].bodies.back();
  const FreeBodyState target = targetState(model, q, VecX::Zero(model.nv));
  VecX u(model.nv);
  u.head(robot.nv) = u_robot;
  u.segment<3>(robot.nv) = pointJacobian(robot, data, last, target.p_ICm) * u_robot;
  const MatX J_tool = toolJacobian(robot, data, arm);
  u.segment<3>(robot.nv + 3) = target.R_IT.transpose() * (J_tool.bottomRows<3>() * u_robot);
  return u;
}

// How far the tree's accelerations move (relative) when its configuration
// and speeds are perturbed at the rounding level (relative 2e-16, seeded):
// the floor of any double-precision comparison at this state.
double treeRoundingSensitivity(const Model& tree_model, const VecX& q, const VecX& u, const VecX& Q, std::mt19937& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  VecX q_perturbed = q, u_perturbed = u;
  for (int i = 0; i < q.size(); ++i) q_perturbed[i] *= 1.0 + 2e-16 * gauss(rng);
  for (int i = 0; i < u.size(); ++i) u_perturbed[i] *= 1.0 + 2e-16 * gauss(rng);
  Data a(tree_model), b(tree_model);
  return relative(forwardDynamics(tree_model, a, q, u, Q), forwardDynamics(tree_model, b, q_perturbed, u_perturbed, Q));
}

TEST(ClosedChain, OneGraspEqualsTheTreeWithTheTargetWeldedToTheLastLink) {
  const Model& robot = referenceRobot();
  std::mt19937 rng(1502);
  std::mt19937 perturbation_rng(1512);
  int within_1e12 = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const int arm = trial % 3;
    const FreeBody target = asymmetricTarget();
    Grasped g = graspAt(robot, target, {arm}, rng);
    const ClosedChainModel model(robot, target, g.welds);
    const Model combined = robotWithTargetWelded(robot, target, g.welds[0]);
    const VecX q_robot = g.q.head(robot.nq);
    const VecX u_robot = testing::randomSpeeds(robot, rng, 0.1, 0.3);
    const VecX u = closedSpeeds(robot, model, g.q, u_robot, arm);
    const VecX Q = randomJointTorques(robot, model.nv, rng, 20.0);
    ClosedChainData data(model);
    Data tree(combined);

    // Mass matrix: N^T M_closed N with N the map from the tree's speeds to
    // the closed chain's (its target rows from the tree's kinematics).
    MatX N = MatX::Zero(model.nv, robot.nv);
    N.topRows(robot.nv).setIdentity();
    for (int c = 0; c < robot.nv; ++c)
      N.col(c) = closedSpeeds(robot, model, g.q, VecX::Unit(robot.nv, c), arm);
    const MatX M_closed = closedChainMassMatrix(model, data, g.q);
    const MatX M_tree = massMatrix(combined, tree, q_robot);
    EXPECT_LT((N.transpose() * M_closed * N - M_tree).norm(), 1e-12 * M_tree.norm()) << "trial " << trial;

    // Accelerations under the same torques, and Q_N (accelerations at Q = 0).
    const double sensitivity =
        treeRoundingSensitivity(combined, q_robot, u_robot, Q.head(robot.nv), perturbation_rng);
    for (auto method : {ClosedChainMethod::RangeSpace, ClosedChainMethod::NullSpace}) {
      ClosedChainOptions options;
      options.method = method;
      const VecX closed = closedChainForwardDynamics(model, data, g.q, u, Q, options).head(robot.nv);
      const VecX open = forwardDynamics(combined, tree, q_robot, u_robot, Q.head(robot.nv));
      // Both sides are rounding-limited: cond(M_tree) ~ 1e6 with the 800 kg
      // target on a 6 kg wrist link. Measured: 3e-15 .. 4e-13 in five
      // trials; in trial 3 3.5e-12 (range space) and 2.1e-12 (null space)
      // where the tree against itself, inputs perturbed at 2e-16, moves by
      // 4.3e-12.
      // 1e-12, or three times the tree's own rounding sensitivity at this
      // state when that is larger (an ill-conditioned posture: no double
      // computation of these accelerations can agree better than that).
      EXPECT_LT(relative(closed, open), std::max(1e-12, 3.0 * sensitivity))
          << "trial " << trial << ", rounding sensitivity " << sensitivity;
      if (relative(closed, open) < 1e-12) ++within_1e12;
      EXPECT_EQ(data.status, GraspStatus::Regular);
    }
    const VecX at_rest_torque = closedChainForwardDynamics(model, data, g.q, u, VecX::Zero(model.nv)).head(robot.nv);
    const VecX Q_N_tree = nonlinearEffects(combined, tree, q_robot, u_robot);
    massMatrix(combined, tree, q_robot);
    EXPECT_LT(relative(-(tree.M * at_rest_torque), Q_N_tree), 1e-12) << "trial " << trial;
  }
  RecordProperty("accelerations_within_1e-12", std::to_string(within_1e12) + " of 12");
}

// The largest configuration difference between the closed chain and the
// welded tree over `steps` RK4 steps of size h (the closed chain projected
// after every step), and how far the tree's joints moved.
struct TrajectoryGap {
  double worst = 0.0;
  double joint_motion = 0.0;
};

TrajectoryGap oneGraspTrajectoryGap(double h, int steps) {
  const Model& robot = referenceRobot();
  std::mt19937 rng(1503);
  const FreeBody target = asymmetricTarget();
  Grasped g = graspAt(robot, target, {1}, rng);
  const ClosedChainModel model(robot, target, g.welds);
  const Model combined = robotWithTargetWelded(robot, target, g.welds[0]);
  const VecX u_robot = testing::randomSpeeds(robot, rng, 0.1, 0.3);
  const VecX Q = scaledJointTorques(robot, g.q, model.nv, rng, 0.5);
  const VecX Q_robot = Q.head(robot.nv);

  ClosedChainData data(model);
  VecX y_closed(model.nq + model.nv);
  y_closed << g.q, closedSpeeds(robot, model, g.q, u_robot, 1);
  const OdeRightHandSide closed_rhs = [&](double, const VecX& y, VecX& y_dot) {
    y_dot.resize(y.size());
    closedChainConfigurationRate(model, y.head(model.nq), y.tail(model.nv), y_dot.head(model.nq));
    y_dot.tail(model.nv) = closedChainForwardDynamics(model, data, y.head(model.nq), y.tail(model.nv), Q);
  };
  ClosedChainData projection_data(model);
  const StateProjection closed_projection = [&](VecX& y) {
    projectClosedChainState(model, projection_data, y.head(model.nq), y.tail(model.nv));
  };
  Data tree(combined);
  VecX y_tree(robot.nq + robot.nv);
  y_tree << g.q.head(robot.nq), u_robot;
  const OdeRightHandSide tree_rhs = [&](double, const VecX& y, VecX& y_dot) {
    y_dot.resize(y.size());
    configurationRate(combined, y.head(robot.nq), y.tail(robot.nv), y_dot.head(robot.nq));
    y_dot.tail(robot.nv) = forwardDynamics(combined, tree, y.head(robot.nq), y.tail(robot.nv), Q_robot);
  };
  const StateProjection tree_projection = [&](VecX& y) { normalizeConfiguration(combined, y.head(robot.nq)); };
  RungeKutta4 closed_stepper, tree_stepper;
  TrajectoryGap gap;
  for (int step = 0; step < steps; ++step) {
    closed_stepper.step(closed_rhs, step * h, y_closed, h, closed_projection);
    tree_stepper.step(tree_rhs, step * h, y_tree, h, tree_projection);
    gap.worst = std::max(gap.worst, (y_closed.head(robot.nq) - y_tree.head(robot.nq)).cwiseAbs().maxCoeff());
  }
  gap.joint_motion = (y_tree.segment(7, robot.nj) - g.q.segment(7, robot.nj)).norm();
  return gap;
}

TEST(ClosedChain, OneGraspTrajectoryEqualsTheWeldedTree) {
  // Both integrated over the same 2 s with the same fixed-step RK4. The two
  // are RK4 in different coordinates (the closed chain integrates the
  // target's pose as a free body and projects it back; the tree carries it
  // on the link), so their truncation errors differ: the gap is O(h^4)
  // until rounding (~2e-13: the tree against itself from a state perturbed
  // at 2e-16). Measured 5.8e-12 at h = 1 ms, 3.8e-13 at 0.5 ms.
  const TrajectoryGap coarse = oneGraspTrajectoryGap(1e-3, 2000);
  const TrajectoryGap fine = oneGraspTrajectoryGap(5e-4, 4000);
  EXPECT_GT(fine.joint_motion, 1e-2);  // the joints moved by much more than the gap
  EXPECT_LT(fine.worst, 1e-12);
  // Fourth order: a modelling difference would not shrink with the step.
  EXPECT_GT(coarse.worst / fine.worst, 8.0);
  RecordProperty("largest_configuration_difference_1ms", scientific(coarse.worst));
  RecordProperty("largest_configuration_difference_0_5ms", scientific(fine.worst));
}

// ---------------------------------------------------------------------------
// Three grasps: the range-space (Schur) route, the null-space route and a
// dense KKT solve agree.

TEST(ClosedChain, ThreeGraspsRangeSpaceNullSpaceAndKktAgree) {
  const Model& robot = referenceRobot();
  std::mt19937 rng(1504);
  for (int trial = 0; trial < 10; ++trial) {
    Grasped g = graspAt(robot, asymmetricTarget(), {0, 1, 2}, rng);
    const ClosedChainModel model(robot, asymmetricTarget(), g.welds);
    ClosedChainData data(model);
    const VecX u = consistentSpeeds(model, g.q, rng);
    VecX Q = randomJointTorques(robot, model.nv, rng, 30.0);
    Q.segment<6>(robot.nv) = 10.0 * VecX::Random(6);  // a wrench on the target too

    ClosedChainOptions options;
    const VecX range = closedChainForwardDynamics(model, data, g.q, u, Q, options);
    const VecX lambda_range = data.lambda;
    ASSERT_EQ(data.status, GraspStatus::Regular) << "trial " << trial;
    EXPECT_EQ(data.rank, 18);
    options.method = ClosedChainMethod::NullSpace;
    const VecX null_space = closedChainForwardDynamics(model, data, g.q, u, Q, options);
    EXPECT_EQ(data.rank, 18);
    EXPECT_LT(relative(range, null_space), 1e-10) << "trial " << trial;
    EXPECT_LT(relative(lambda_range, data.lambda), 1e-9) << "trial " << trial;

    // Dense KKT: [[M, -J^T], [J, 0]] [u_dot; lambda] = [Q - Q_N; -bias].
    const MatX M = closedChainMassMatrix(model, data, g.q);
    weldKinematics(model, data, g.q, u);
    VecX Q_N(model.nv);
    Q_N.head(robot.nv) = data.robot.Q_N;
    const Vec3 w = u.tail<3>();
    Q_N.segment<3>(robot.nv).setZero();
    Q_N.tail<3>() = w.cross(model.target.I_Cm_T * w);
    const int n = model.nv, m = model.nc;
    MatX K = MatX::Zero(n + m, n + m);
    K.topLeftCorner(n, n) = M;
    K.topRightCorner(n, m) = -data.J.transpose();
    K.bottomLeftCorner(m, n) = data.J;
    VecX rhs(n + m);
    rhs << Q - Q_N, -data.bias;
    const VecX x = K.fullPivLu().solve(rhs);
    EXPECT_LT(relative(range, x.head(n)), 1e-10) << "trial " << trial;
    EXPECT_LT(relative(lambda_range, x.tail(m)), 1e-9) << "trial " << trial;
    // The constraint accelerations vanish.
    EXPECT_LT((data.J * range + data.bias).norm(), 1e-9 * (data.J * range).norm() + 1e-12);
  }
}

// ---------------------------------------------------------------------------
// Long runs: momentum with internal torques, energy without, the work-energy
// balance, and the loop-closure drift.

struct LongRun {
  double linear_drift = 0.0, angular_drift = 0.0, energy_drift = 0.0;
  double position_drift = 0.0, rotation_drift = 0.0;
  double joint_travel = 0.0;
};

AdaptiveOptions tight() {
  AdaptiveOptions options;
  options.relative_tolerance = 1e-12;
  options.absolute_tolerance = 1e-13;
  options.max_step = 0.05;
  return options;
}

LongRun runThreeGrasps(unsigned seed, double acceleration, double duration) {
  const Model& robot = referenceRobot();
  std::mt19937 rng(seed);
  Grasped g = graspAt(robot, asymmetricTarget(), {0, 1, 2}, rng);
  const ClosedChainModel model(robot, asymmetricTarget(), g.welds);
  VecX u = consistentSpeeds(model, g.q, rng);
  const VecX Q = scaledJointTorques(robot, g.q, model.nv, rng, acceleration);
  ClosedChainData data(model), check(model);
  const Momentum start = closedChainMomentum(model, check, g.q, u);
  const double energy = closedChainKineticEnergy(model, check, g.q, u);
  LongRun run;
  VecX y(model.nq + model.nv);
  y << g.q, u;
  const OdeRightHandSide rhs = [&](double, const VecX& state, VecX& y_dot) {
    y_dot.resize(state.size());
    closedChainConfigurationRate(model, state.head(model.nq), state.tail(model.nv), y_dot.head(model.nq));
    y_dot.tail(model.nv) = closedChainForwardDynamics(model, data, state.head(model.nq), state.tail(model.nv), Q);
  };
  const StateProjection project = [&](VecX& state) {
    projectClosedChainState(model, check, state.head(model.nq), state.tail(model.nv));
  };
  DormandPrince integrator(tight());
  const AdaptiveResult result = integrator.integrate(rhs, 0.0, duration, y, project, [&](double, const VecX& state) {
    const auto q = state.head(model.nq);
    const auto v = state.tail(model.nv);
    const Momentum now = closedChainMomentum(model, check, q, v);
    run.linear_drift = std::max(run.linear_drift, (now.linear - start.linear).norm() / start.linear.norm());
    run.angular_drift = std::max(
        run.angular_drift, (now.angular_about_com - start.angular_about_com).norm() / start.angular_about_com.norm());
    run.energy_drift = std::max(run.energy_drift, std::abs(closedChainKineticEnergy(model, check, q, v) - energy) / energy);
    weldKinematics(model, check, q, v);
    for (int i = 0; i < model.nc; i += 6) {
      run.position_drift = std::max(run.position_drift, check.error.segment<3>(i).norm());
      run.rotation_drift = std::max(run.rotation_drift, check.error.segment<3>(i + 3).norm());
    }
  });
  EXPECT_EQ(result.status, AdaptiveResult::Status::Success);
  run.joint_travel = (y.segment(7, robot.nj) - g.q.segment(7, robot.nj)).norm();
  return run;
}

TEST(ClosedChain, MomentumConservedAndLoopsClosedOverAMinuteWithJointTorques) {
  const LongRun run = runThreeGrasps(1505, 0.05, 60.0);
  EXPECT_GT(run.joint_travel, 0.05);  // the torques moved the chain
  EXPECT_LT(run.linear_drift, 1e-10);
  EXPECT_LT(run.angular_drift, 1e-10);
  EXPECT_LT(run.position_drift, 1e-9);
  EXPECT_LT(run.rotation_drift, 1e-9);
  RecordProperty("linear_drift", scientific(run.linear_drift));
  RecordProperty("angular_drift", scientific(run.angular_drift));
  RecordProperty("position_drift", scientific(run.position_drift));
  RecordProperty("rotation_drift", scientific(run.rotation_drift));
}

TEST(ClosedChain, EnergyConservedWithoutTorques) {
  const LongRun run = runThreeGrasps(1506, 0.0, 10.0);
  EXPECT_GT(run.joint_travel, 0.05);
  EXPECT_LT(run.energy_drift, 1e-9);
  EXPECT_LT(run.linear_drift, 1e-10);
  EXPECT_LT(run.angular_drift, 1e-10);
  RecordProperty("energy_drift", scientific(run.energy_drift));
}

TEST(ClosedChain, EnergyChangeIsTheWorkOfTheJointTorques) {
  const Model& robot = referenceRobot();
  std::mt19937 rng(1507);
  Grasped g = graspAt(robot, asymmetricTarget(), {0, 1, 2}, rng);
  const ClosedChainModel model(robot, asymmetricTarget(), g.welds);
  const VecX u0 = consistentSpeeds(model, g.q, rng);
  std::uniform_real_distribution<double> amplitude(0.5, 2.0), frequency(0.5, 2.0), phase(0.0, 6.283);
  VecX a = VecX::Zero(model.nv), omega = VecX::Zero(model.nv), phi = VecX::Zero(model.nv);
  Data tree(robot);
  const VecX diagonal = massMatrix(robot, tree, g.q.head(robot.nq)).diagonal();
  for (int j = 6; j < robot.nv; ++j) {
    a[j] = amplitude(rng) * diagonal[j];
    omega[j] = frequency(rng);
    phi[j] = phase(rng);
  }
  ClosedChainData data(model), projection(model);
  const int n = model.nq + model.nv;
  const OdeRightHandSide rhs = [&](double t, const VecX& y, VecX& y_dot) {
    y_dot.resize(n + 1);
    const VecX Q = a.cwiseProduct((omega * t + phi).array().sin().matrix());
    closedChainConfigurationRate(model, y.head(model.nq), y.segment(model.nq, model.nv), y_dot.head(model.nq));
    y_dot.segment(model.nq, model.nv) =
        closedChainForwardDynamics(model, data, y.head(model.nq), y.segment(model.nq, model.nv), Q);
    y_dot[n] = Q.dot(y.segment(model.nq, model.nv));
  };
  const StateProjection project = [&](VecX& y) {
    projectClosedChainState(model, projection, y.head(model.nq), y.segment(model.nq, model.nv));
  };
  VecX y(n + 1);
  y << g.q, u0, 0.0;
  DormandPrince integrator(tight());
  ASSERT_EQ(integrator.integrate(rhs, 0.0, 10.0, y, project).status, AdaptiveResult::Status::Success);
  ClosedChainData check(model);
  const double start = closedChainKineticEnergy(model, check, g.q, u0);
  const double end = closedChainKineticEnergy(model, check, y.head(model.nq), y.segment(model.nq, model.nv));
  const double work = y[n];
  ASSERT_GT(std::abs(work), 1e-2 * start);
  EXPECT_LT(std::abs((end - start) - work), 1e-7 * std::abs(work)) << "energy change " << end - start << " J, work "
                                                                  << work << " J";
}

// ---------------------------------------------------------------------------
// Projection onto the constraint manifold.

TEST(ClosedChain, ProjectionRestoresTheWeldsAndConservesMomentum) {
  const Model& robot = referenceRobot();
  std::mt19937 rng(1508);
  for (int trial = 0; trial < 5; ++trial) {
    Grasped g = graspAt(robot, asymmetricTarget(), {0, 1, 2}, rng);
    const ClosedChainModel model(robot, asymmetricTarget(), g.welds);
    ClosedChainData data(model);
    VecX q = g.q;
    VecX u = consistentSpeeds(model, q, rng);
    // Knock the state off the manifold by 1e-4 (m, rad) and break the speeds.
    integrateConfiguration(model, q, 1e-4 * VecX::Random(model.nv));
    u += 1e-3 * VecX::Random(model.nv);
    ProjectionResult result = projectClosedChainState(model, data, q, u);
    EXPECT_LT(result.position_error, 1e-12);
    EXPECT_LT(result.rotation_error, 1e-12);
    EXPECT_GT(result.iterations, 1);
    weldKinematics(model, data, q, u);
    EXPECT_LT(data.error.cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((data.J * u).norm(), 1e-12 * u.norm());
    // On the manifold, broken speeds: the velocity step is an internal
    // impulse and conserves momentum to rounding.
    u += 1e-3 * VecX::Random(model.nv);
    const Momentum before = closedChainMomentum(model, data, q, u);
    result = projectClosedChainState(model, data, q, u);
    EXPECT_EQ(result.iterations, 0);
    const Momentum after = closedChainMomentum(model, data, q, u);
    EXPECT_LT((after.linear - before.linear).norm(), 1e-12 * before.linear.norm()) << "trial " << trial;
    EXPECT_LT((after.angular_about_com - before.angular_about_com).norm(),
              1e-12 * before.angular_about_com.norm())
        << "trial " << trial;
    weldKinematics(model, data, q, u);
    EXPECT_LT((data.J * u).norm(), 1e-12 * u.norm());
  }
}

// ---------------------------------------------------------------------------
// A singular arm: the weld rows lose rank, and the solve says so.

TEST(ClosedChain, OneSingularArmLeavesTheWeldsIndependent) {
  const Model& robot = referenceRobot();
  std::mt19937 rng(1509);
  Grasped g = graspAt(robot, asymmetricTarget(), {0, 1, 2}, rng);
  // Arm 1 singular: joints 1, 5, 6 and 7 at zero leave their twists only
  // three directions (w_z, v_y, w_x in the mount frame), and joint 3 set so
  // that the parallel (-y) axes of joints 2, 3 and 4 lie in one plane
  // spans only two more: rank 5. Joint 3's angle by a secant solve on the
  // coplanarity of the three hinges.
  for (int j = 0; j < 7; ++j) g.q[7 + j] = 0.0;
  const Arm& arm = robot.arms[0];
  Data kin(robot);
  const auto misalignment = [&](double q3) {
    g.q[7 + 2] = q3;
    forwardKinematics(robot, kin, g.q.head(robot.nq));
    const Vec3 a = kin.p_IL[arm.bodies[2]] - kin.p_IL[arm.bodies[1]];
    const Vec3 b = kin.p_IL[arm.bodies[3]] - kin.p_IL[arm.bodies[2]];
    return a.cross(b).dot(kin.axis_I[arm.bodies[1]]);
  };
  double x0 = 0.0, x1 = 0.05, f0 = misalignment(x0), f1 = misalignment(x1);
  for (int i = 0; i < 50 && std::abs(f1) > 1e-15; ++i) {
    const double x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
    x0 = x1;
    f0 = f1;
    x1 = x2;
    f1 = misalignment(x1);
  }
  misalignment(x1);
  const Eigen::Isometry3d X_IT = targetState(ClosedChainModel(robot, asymmetricTarget(), g.welds), g.q,
                                             VecX::Zero(robot.nv + 6))
                                     .framePose(asymmetricTarget());
  g.welds[0].X_TG = X_IT.inverse() * toolPose(robot, kin, 0);
  const ClosedChainModel model(robot, asymmetricTarget(), g.welds);
  const MatX J_arm = toolJacobian(robot, kin, 0).middleCols(6, 7);
  const Eigen::JacobiSVD<MatX> svd(J_arm);
  ASSERT_LT(svd.singularValues()[5], 1e-12 * svd.singularValues()[0]) << "arm 1 is not singular";

  // With the base and the target free, one singular arm does not make the
  // welds dependent: a dependent combination needs wrenches that every
  // welded arm resists without joint torque and that cancel on the base
  // and on the target, so at least two singular arms that line up. Both
  // routes must see rank 18 here.
  ClosedChainData data(model);
  const VecX u = consistentSpeeds(model, g.q, rng);
  const VecX Q = randomJointTorques(robot, model.nv, rng, 10.0);
  const VecX range = closedChainForwardDynamics(model, data, g.q, u, Q);
  EXPECT_EQ(data.status, GraspStatus::Regular);
  EXPECT_EQ(data.rank, 18);
  ClosedChainOptions options;
  options.method = ClosedChainMethod::NullSpace;
  const VecX null_space = closedChainForwardDynamics(model, data, g.q, u, Q, options);
  EXPECT_EQ(data.rank, 18);
  EXPECT_LT(relative(range, null_space), 1e-9);
}

// Two one-joint arms welded to one target: base, arms and target form a
// loop with two hinges and six loop constraints, four of them redundant
// (rank 8 of 12 rows). Both routes must say SingularGrasp, find the rank,
// agree on the motion, and keep the constraint accelerations at zero.
TEST(ClosedChain, RedundantWeldsGiveSingularGraspStatus) {
  Model robot;
  robot.name = "two_hinges";
  Body base;
  base.name = "base";
  base.mass = 500.0;
  base.I_Cm_L = Vec3(200, 250, 300).asDiagonal();
  robot.bodies.push_back(base);
  for (int a = 0; a < 2; ++a) {
    Body link;
    link.name = "arm" + std::to_string(a + 1) + "/link1";
    link.parent = 0;
    link.arm = a;
    link.p_PJ = Vec3(0.5, a == 0 ? 0.4 : -0.4, 0.1);
    link.axis_L = (a == 0 ? Vec3(0.2, 0.1, 1.0) : Vec3(0.0, 1.0, 0.3)).normalized();
    link.mass = 10.0;
    link.p_LCm = Vec3(0.4, 0.0, 0.0);
    link.I_Cm_L = Vec3(0.1, 0.8, 0.8).asDiagonal();
    robot.bodies.push_back(link);
    Arm arm;
    arm.name = "arm" + std::to_string(a + 1);
    arm.bodies = {a + 1};
    arm.first_joint = a;
    arm.p_LTool = Vec3(0.9, 0.0, 0.0);
    robot.arms.push_back(arm);
  }
  robot.finalize();
  std::mt19937 rng(1511);
  const FreeBody target = asymmetricTarget();
  Grasped g = graspAt(robot, target, {0, 1}, rng);
  const ClosedChainModel model(robot, target, g.welds);
  ClosedChainData data(model);
  const VecX u = consistentSpeeds(model, g.q, rng);
  ASSERT_GT(u.norm(), 1e-3);
  VecX Q = VecX::Zero(model.nv);
  Q[6] = 3.0;
  Q[7] = -2.0;
  Q.tail<6>() << 5, -3, 2, 1, -1, 2;
  const VecX range = closedChainForwardDynamics(model, data, g.q, u, Q);
  EXPECT_EQ(data.status, GraspStatus::SingularGrasp);
  EXPECT_EQ(data.rank, 8);
  EXPECT_TRUE(data.lambda.allFinite());
  weldKinematics(model, data, g.q, u);
  EXPECT_LT((data.J * range + data.bias).norm(), 1e-8 * (1.0 + data.bias.norm() + (data.J * range).norm()));
  ClosedChainOptions options;
  options.method = ClosedChainMethod::NullSpace;
  const VecX null_space = closedChainForwardDynamics(model, data, g.q, u, Q, options);
  EXPECT_EQ(data.status, GraspStatus::SingularGrasp);
  EXPECT_EQ(data.rank, 8);
  EXPECT_LT(relative(range, null_space), 1e-8);
  // The loop is rigid: the hinges cannot move.
  EXPECT_LT(std::abs(range[6]) + std::abs(range[7]), 1e-8 * range.norm());
}

// ---------------------------------------------------------------------------
// Grasp matrix: the net wrench is G w, internal wrenches are in its null space.

TEST(GraspMatrix, SplitIsOrthogonalAndKeepsTheNetWrench) {
  std::mt19937 rng(1510);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    const Vec3 com(unit(rng), unit(rng), unit(rng));
    std::vector<Vec3> points;
    for (int i = 0; i < 3; ++i) points.push_back(com + Vec3(unit(rng), unit(rng), unit(rng)));
    const MatX G = graspMatrix(points, com);
    const VecX w = 10.0 * VecX::Random(18);
    // Net wrench about the centre of mass, summed by hand.
    Vec6 net = Vec6::Zero();
    for (int i = 0; i < 3; ++i) {
      net.head<3>() += w.segment<3>(6 * i);
      net.tail<3>() += w.segment<3>(6 * i + 3) + (points[i] - com).cross(w.segment<3>(6 * i));
    }
    const GraspWrenchSplit split = splitGraspWrenches(G, w);
    EXPECT_LT((split.net - net).norm(), 1e-12 * net.norm());
    EXPECT_LT((G * split.internal).norm(), 1e-12 * w.norm());
    EXPECT_LT((G * split.manipulating - net).norm(), 1e-12 * net.norm());
    EXPECT_LT(std::abs(split.internal.dot(split.manipulating)), 1e-10 * w.squaredNorm());
    EXPECT_LT((split.internal + split.manipulating - w).norm(), 1e-12 * w.norm());
  }
}

}  // namespace
}  // namespace srw
