// Physics invariants of the free-floating dynamics, checked against
// computations that do not go through the code under test: body velocities
// by finite differences of the forward kinematics along a motion, momentum
// and energy balances over long simulations, and Hamel's (Lagrange's)
// equations by finite differences of the mass matrix. Every check runs on
// the reference robot and on the test robots of tests/data/robots (1 arm x 4
// joints, 2 arms x 7 + 3 joints, oblique axes, full link inertias), and on
// a variant whose base frame is not principal.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/dynamics.hpp"
#include "core/free_floating.hpp"
#include "core/integrators.hpp"
#include "core/kinematics.hpp"
#include "core/robot_file.hpp"
#include "tests/support/random_state.hpp"

namespace srw {
namespace {

// ---------------------------------------------------------------------------
// Robots under test.

Model robotNamed(const std::string& name) {
  if (name == "he2013") return loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  if (name == "one_arm") return loadRobotFile(SRW_TEST_DATA_DIR "/robots/one_arm.yaml");
  if (name == "two_arm") return loadRobotFile(SRW_TEST_DATA_DIR "/robots/two_arm.yaml");
  if (name == "one_arm_nonprincipal_base") {
    // The same robot with its base inertia turned away from the base axes:
    // the dynamics must not rely on the base frame being principal.
    Model model = loadRobotFile(SRW_TEST_DATA_DIR "/robots/one_arm.yaml");
    const Mat3 R = (Eigen::AngleAxisd(0.7, Vec3(1.0, 2.0, -1.0).normalized())).toRotationMatrix();
    model.bodies[0].I_Cm_L = R * model.bodies[0].I_Cm_L * R.transpose();
    return model;
  }
  throw std::invalid_argument("unknown test robot " + name);
}

class Robot : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { model_ = robotNamed(GetParam()); }
  Model model_;
};

// ---------------------------------------------------------------------------
// Independent kinematics.

/// The configuration reached from q after time t under constant speeds u:
/// p_IB + t v_IB, R_IB exp(t [w_IB_B]x) (the angular velocity is in the base
/// frame, so the increment multiplies on the right), joints + t rates. With
/// a unit u this is the exponential-map coordinate chart around q used for
/// the finite differences below. Written here, not taken from core.
VecX advance(const Model& model, const VecX& q, const VecX& u, double t) {
  VecX out = q;
  out.head<3>() += t * u.head<3>();
  const Vec3 w = u.segment<3>(3);
  Eigen::Quaterniond increment = Eigen::Quaterniond::Identity();
  if (w.norm() > 0.0) increment = Eigen::Quaterniond(Eigen::AngleAxisd(t * w.norm(), w.normalized()));
  const Eigen::Quaterniond moved = Eigen::Quaterniond(q[3], q[4], q[5], q[6]) * increment;
  out.segment<4>(3) << moved.w(), moved.x(), moved.y(), moved.z();
  out.tail(model.nj) += t * u.tail(model.nj);
  return out;
}

VecX unitSpeed(const Model& model, int index) {
  VecX e = VecX::Zero(model.nv);
  e[index] = 1.0;
  return e;
}

Vec3 vee(const Mat3& W) { return 0.5 * Vec3(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)); }

/// Fourth-order central difference d/dt g(t) at t = 0:
/// [g(-2h) - 8 g(-h) + 8 g(h) - g(2h)] / (12 h).
constexpr double kStencilOffsets[4] = {-2.0, -1.0, 1.0, 2.0};
constexpr double kStencilWeights[4] = {1.0 / 12.0, -8.0 / 12.0, 8.0 / 12.0, -1.0 / 12.0};

/// Per-body velocities in I: centre-of-mass velocity and angular velocity,
/// from finite differences of data.p_ICm and data.R_IL along q(t) =
/// advance(q, u, t) (w from R_dot R^T).
struct BodyVelocities {
  std::vector<Vec3> v_com;
  std::vector<Vec3> w;
};

BodyVelocities bodyVelocitiesByDifferences(const Model& model, const VecX& q, const VecX& u,
                                           double h = 1e-3) {
  const std::size_t n = model.bodies.size();
  Data data(model);
  std::vector<Vec3> p_dot(n, Vec3::Zero());
  std::vector<Mat3> R_dot(n, Mat3::Zero());
  for (int s = 0; s < 4; ++s) {
    forwardKinematics(model, data, advance(model, q, u, kStencilOffsets[s] * h));
    for (std::size_t k = 0; k < n; ++k) {
      p_dot[k] += (kStencilWeights[s] / h) * data.p_ICm[k];
      R_dot[k] += (kStencilWeights[s] / h) * data.R_IL[k];
    }
  }
  forwardKinematics(model, data, q);
  BodyVelocities out;
  for (std::size_t k = 0; k < n; ++k) {
    out.v_com.push_back(p_dot[k]);
    out.w.push_back(vee(R_dot[k] * data.R_IL[k].transpose()));
  }
  return out;
}

/// Kinetic energy summed body by body: 1/2 m |v_com|^2 + 1/2 w . R I_cm R^T w.
double kineticEnergyBodyByBody(const Model& model, const VecX& q, const VecX& u) {
  const BodyVelocities velocity = bodyVelocitiesByDifferences(model, q, u);
  Data data(model);
  forwardKinematics(model, data, q);
  double energy = 0.0;
  for (std::size_t k = 0; k < model.bodies.size(); ++k) {
    const Body& body = model.bodies[k];
    const Mat3 I_I = data.R_IL[k] * body.I_Cm_L * data.R_IL[k].transpose();
    energy += 0.5 * body.mass * velocity.v_com[k].squaredNorm() + 0.5 * velocity.w[k].dot(I_I * velocity.w[k]);
  }
  return energy;
}

/// Linear momentum sum m v_com and angular momentum about the system centre
/// of mass sum (c_k - c) x m v_com + R I_cm R^T w, body by body.
Momentum momentumBodyByBody(const Model& model, const VecX& q, const VecX& u) {
  const BodyVelocities velocity = bodyVelocitiesByDifferences(model, q, u);
  Data data(model);
  forwardKinematics(model, data, q);
  Momentum out;
  double mass = 0.0;
  out.com.setZero();
  for (std::size_t k = 0; k < model.bodies.size(); ++k) {
    mass += model.bodies[k].mass;
    out.com += model.bodies[k].mass * data.p_ICm[k];
  }
  out.com /= mass;
  out.linear.setZero();
  out.angular_about_com.setZero();
  for (std::size_t k = 0; k < model.bodies.size(); ++k) {
    const Body& body = model.bodies[k];
    const Mat3 I_I = data.R_IL[k] * body.I_Cm_L * data.R_IL[k].transpose();
    out.linear += body.mass * velocity.v_com[k];
    out.angular_about_com +=
        (data.p_ICm[k] - out.com).cross(body.mass * velocity.v_com[k]) + I_I * velocity.w[k];
  }
  return out;
}

/// Joint torques whose size suits each joint: a_j times the joint's own
/// diagonal mass-matrix entry at q (so every joint accelerates by about a_j
/// rad/s^2 whatever its inertia).
VecX jointScale(const Model& model, const VecX& q) {
  Data data(model);
  const MatX& M = massMatrix(model, data, q);
  return M.diagonal().tail(model.nj);
}

AdaptiveOptions tightOptions() {
  AdaptiveOptions options;
  options.relative_tolerance = 1e-12;
  options.absolute_tolerance = 1e-13;
  options.initial_step = 1e-3;
  return options;
}

double relativeDifference(double a, double b) { return std::abs(a - b) / std::max(std::abs(a), std::abs(b)); }

// ---------------------------------------------------------------------------
// The mass matrix is symmetric positive definite.

TEST_P(Robot, MassMatrixIsSymmetricPositiveDefinite) {
  Data data(model_);
  std::mt19937 rng(101);
  for (int trial = 0; trial < 20; ++trial) {
    const VecX q = testing::randomConfiguration(model_, rng);
    const MatX M = massMatrix(model_, data, q);
    ASSERT_EQ(M.rows(), model_.nv);
    ASSERT_EQ(M.cols(), model_.nv);
    const double scale = M.cwiseAbs().maxCoeff();
    EXPECT_LE((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-12 * scale) << "trial " << trial;
    EXPECT_EQ(M.llt().info(), Eigen::Success) << "trial " << trial;
    const Eigen::VectorXd eigenvalues = Eigen::SelfAdjointEigenSolver<MatX>(M).eigenvalues();
    EXPECT_GT(eigenvalues.minCoeff(), 0.0) << "trial " << trial;
  }
}

// ---------------------------------------------------------------------------
// 1/2 u^T M u is the kinetic energy summed body by body.

TEST_P(Robot, QuadraticFormIsKineticEnergyOfTheBodies) {
  Data data(model_);
  std::mt19937 rng(202);
  for (int trial = 0; trial < 20; ++trial) {
    const VecX q = testing::randomConfiguration(model_, rng);
    const VecX u = testing::randomSpeeds(model_, rng);
    const double expected = kineticEnergyBodyByBody(model_, q, u);
    const double quadratic = 0.5 * u.dot(massMatrix(model_, data, q) * u);
    EXPECT_LT(relativeDifference(quadratic, expected), 1e-10) << "trial " << trial;
    EXPECT_LT(relativeDifference(kineticEnergy(model_, data, q, u), expected), 1e-10) << "trial " << trial;
  }
}

// The same with the base at rest: only the arms move, so a wrong arm block
// of M cannot hide behind the base's large energy.
TEST_P(Robot, QuadraticFormIsKineticEnergyOfTheArmsAlone) {
  Data data(model_);
  std::mt19937 rng(203);
  for (int trial = 0; trial < 10; ++trial) {
    const VecX q = testing::randomConfiguration(model_, rng);
    VecX u = testing::randomSpeeds(model_, rng);
    u.head<6>().setZero();
    const double expected = kineticEnergyBodyByBody(model_, q, u);
    EXPECT_LT(relativeDifference(0.5 * u.dot(massMatrix(model_, data, q) * u), expected), 1e-10)
        << "trial " << trial;
  }
}

// ---------------------------------------------------------------------------
// Momentum: core's momentum() against the body sum, and its conservation.

TEST_P(Robot, MomentumIsTheSumOverBodies) {
  Data data(model_);
  std::mt19937 rng(303);
  for (int trial = 0; trial < 20; ++trial) {
    const VecX q = testing::randomConfiguration(model_, rng);
    const VecX u = testing::randomSpeeds(model_, rng);
    const Momentum expected = momentumBodyByBody(model_, q, u);
    const Momentum got = momentum(model_, data, q, u);
    EXPECT_LT((got.com - expected.com).norm(), 1e-12 * (1.0 + expected.com.norm()));
    EXPECT_LT((got.linear - expected.linear).norm(), 1e-10 * expected.linear.norm()) << "trial " << trial;
    EXPECT_LT((got.angular_about_com - expected.angular_about_com).norm(),
              1e-10 * expected.angular_about_com.norm())
        << "trial " << trial;
  }
}

// No force or torque on the base, constant random joint torques, random
// non-zero initial speeds: the joint torques are internal, so the linear
// momentum and the angular momentum about the system centre of mass stay
// constant. Checked after every accepted step of a 10 s run.
TEST_P(Robot, MomentumIsConservedUnderJointTorques) {
  std::mt19937 rng(313);
  const VecX q0 = testing::randomConfiguration(model_, rng);
  const VecX u0 = testing::randomSpeeds(model_, rng);
  VecX Q = VecX::Zero(model_.nv);
  std::uniform_real_distribution<double> acceleration(-0.05, 0.05);  // rad/s^2
  const VecX scale = jointScale(model_, q0);
  for (int j = 0; j < model_.nj; ++j) Q[6 + j] = acceleration(rng) * scale[j];

  Data data(model_), check(model_);
  const Momentum start = momentum(model_, check, q0, u0);
  double linear_drift = 0.0, angular_drift = 0.0;
  VecX y = stackState(q0, u0);
  DormandPrince integrator(tightOptions());
  const AdaptiveResult result = integrator.integrate(
      freeFloatingRightHandSide(model_, data, Q), 0.0, 10.0, y, freeFloatingProjection(model_),
      [&](double, const VecX& state) {
        const Momentum now = momentum(model_, check, state.head(model_.nq), state.tail(model_.nv));
        linear_drift = std::max(linear_drift, (now.linear - start.linear).norm() / start.linear.norm());
        angular_drift = std::max(angular_drift, (now.angular_about_com - start.angular_about_com).norm() /
                                                    start.angular_about_com.norm());
      });
  ASSERT_EQ(result.status, AdaptiveResult::Status::Success);
  // The joints really moved (the torques did something).
  EXPECT_GT((y.tail(model_.nj) - u0.tail(model_.nj)).norm(), 0.1 * u0.tail(model_.nj).norm());
  EXPECT_LT(linear_drift, 1e-9);
  EXPECT_LT(angular_drift, 1e-9);
  RecordProperty("linear_drift", std::to_string(linear_drift));
  RecordProperty("angular_drift", std::to_string(angular_drift));
  RecordProperty("steps", std::to_string(result.accepted_steps));
}

// ---------------------------------------------------------------------------
// Energy: conserved without torques; with torques its change is their work.

TEST_P(Robot, KineticEnergyIsConservedWithoutTorques) {
  std::mt19937 rng(404);
  const VecX q0 = testing::randomConfiguration(model_, rng);
  const VecX u0 = testing::randomSpeeds(model_, rng);
  const VecX Q = VecX::Zero(model_.nv);
  Data data(model_), check(model_);
  const double start = kineticEnergy(model_, check, q0, u0);
  double drift = 0.0;
  VecX y = stackState(q0, u0);
  DormandPrince integrator(tightOptions());
  const AdaptiveResult result = integrator.integrate(
      freeFloatingRightHandSide(model_, data, Q), 0.0, 10.0, y, freeFloatingProjection(model_),
      [&](double, const VecX& state) {
        const double now = kineticEnergy(model_, check, state.head(model_.nq), state.tail(model_.nv));
        drift = std::max(drift, std::abs(now - start) / start);
      });
  ASSERT_EQ(result.status, AdaptiveResult::Status::Success);
  EXPECT_LT(drift, 1e-9);
  RecordProperty("energy_drift", std::to_string(drift));
}

// Sinusoidal joint torques tau_j(t) = a_j sin(omega_j t + phase_j), with
// the work W = integral of tau . q_dot integrated as an extra state next to
// [q; u]. When `with_base_wrench`, a sinusoidal base force (in I) and torque
// (in B) act as well and the power is Q . u (Q is dual to u).
void checkWorkEnergyBalance(const Model& model, unsigned seed, bool with_base_wrench) {
  std::mt19937 rng(seed);
  const VecX q0 = testing::randomConfiguration(model, rng);
  const VecX u0 = testing::randomSpeeds(model, rng);
  std::uniform_real_distribution<double> amplitude(0.05, 0.2), frequency(0.5, 2.0), phase(0.0, 6.283);
  const VecX joint_scale = jointScale(model, q0);
  VecX a(model.nv), omega(model.nv), phi(model.nv);
  for (int i = 0; i < model.nv; ++i) {
    a[i] = amplitude(rng);
    omega[i] = frequency(rng);
    phi[i] = phase(rng);
  }
  a.tail(model.nj) = a.tail(model.nj).cwiseProduct(joint_scale);
  if (with_base_wrench) {
    a.head<3>() *= 0.05 * model.total_mass;  // N
    a.segment<3>(3) *= 0.05 * model.bodies[0].I_Cm_L.trace() / 3.0;  // N m
  } else {
    a.head<6>().setZero();
  }
  const auto force = [&](double t) {
    VecX Q(model.nv);
    for (int i = 0; i < model.nv; ++i) Q[i] = a[i] * std::sin(omega[i] * t + phi[i]);
    return Q;
  };

  const int n = model.nq + model.nv;
  Data data(model);
  const OdeRightHandSide f = [&](double t, const VecX& y, VecX& y_dot) {
    y_dot.resize(n + 1);
    const VecX Q = force(t);
    stateDerivative(model, data, y.head(n), Q, y_dot.head(n));
    y_dot[n] = Q.dot(y.segment(model.nq, model.nv));
  };
  const StateProjection project = [&](VecX& y) { normalizeConfiguration(model, y.head(model.nq)); };

  VecX y(n + 1);
  y << q0, u0, 0.0;
  DormandPrince integrator(tightOptions());
  const AdaptiveResult result = integrator.integrate(f, 0.0, 10.0, y, project);
  ASSERT_EQ(result.status, AdaptiveResult::Status::Success);

  Data check(model);
  const double start = kineticEnergy(model, check, q0, u0);
  const double end = kineticEnergy(model, check, y.head(model.nq), y.segment(model.nq, model.nv));
  const double work = y[n];
  // The torques must do work comparable with the energy, or the test says nothing.
  ASSERT_GT(std::abs(work), 1e-2 * start);
  EXPECT_LT(std::abs((end - start) - work), 1e-7 * std::abs(work))
      << "energy change " << end - start << " J, work " << work << " J";
}

TEST_P(Robot, KineticEnergyChangeIsTheWorkOfTheJointTorques) { checkWorkEnergyBalance(model_, 414, false); }

TEST_P(Robot, KineticEnergyChangeIsTheWorkOfAllGeneralisedForces) {
  checkWorkEnergyBalance(model_, 424, true);
}

// ---------------------------------------------------------------------------
// Q_N from Hamel's form of Lagrange's equations, by finite differences.
//
// With T(q, u) = 1/2 u^T M(q) u and p = dT/du = M(q) u, the equations of
// motion in the speeds u = [v_IB, w_IB_B, theta_dot] are
//   translation (true coordinates p_IB):  d/dt p_v - dT/dp_IB       = F_I
//   rotation (quasi-velocity w_IB_B):     d/dt p_w + w x p_w - X(T) = T_B
//   joints (true coordinates theta):      d/dt p_theta - dT/dtheta  = tau
// where X_k(T) = d/de T(p_IB, R_IB exp(e [e_k]x), theta, u)|e=0 is the
// derivative along the left-invariant (base-frame) rotation fields, and
// w x p_w comes from their commutator [X_i, X_j] = eps_ijk X_k (Hamel's
// transpositional term; for one rigid body it is Euler's w x I w). dT/dp_IB
// is zero (M does not depend on the base position) but is differenced all
// the same. d/dt p = M u_dot + (d/dt M(q(t))) u, so at u_dot = 0:
//   Q_N = (d/dt M(q(t))) u + [0; w x (M u)_w; 0] - dT/dq_e,
// with q(t) = advance(q, u, t) and dT/dq_e the derivative of T along
// advance(q, e_r, e) for each unit speed e_r. Every derivative below is a
// fourth-order central difference of massMatrix, which test 2 checks
// against an independent energy; nonlinearEffects is not used.
// Power identity as a by-product: u . Q_N = 1/2 u^T (d/dt M) u.
VecX nonlinearTermByHamel(const Model& model, const VecX& q, const VecX& u, double h) {
  Data data(model);
  VecX M_dot_u = VecX::Zero(model.nv);
  VecX dT_dq = VecX::Zero(model.nv);
  for (int s = 0; s < 4; ++s) {
    const double weight = kStencilWeights[s] / h;
    M_dot_u += weight * (massMatrix(model, data, advance(model, q, u, kStencilOffsets[s] * h)) * u);
    for (int r = 0; r < model.nv; ++r) {
      const MatX& M = massMatrix(model, data, advance(model, q, unitSpeed(model, r), kStencilOffsets[s] * h));
      dT_dq[r] += weight * 0.5 * u.dot(M * u);
    }
  }
  const VecX p = massMatrix(model, data, q) * u;
  VecX Q_N = M_dot_u - dT_dq;
  Q_N.segment<3>(3) += u.segment<3>(3).cross(p.segment<3>(3));
  return Q_N;
}

TEST_P(Robot, NonlinearTermSatisfiesHamelsEquations) {
  Data data(model_);
  std::mt19937 rng(505);
  for (int trial = 0; trial < 5; ++trial) {
    const VecX q = testing::randomConfiguration(model_, rng);
    const VecX u = testing::randomSpeeds(model_, rng);
    const VecX expected = nonlinearTermByHamel(model_, q, u, 1e-3);
    const VecX got = nonlinearEffects(model_, data, q, u);
    const double scale = expected.norm();
    EXPECT_LT((got - expected).norm(), 1e-6 * scale) << "trial " << trial << "\nexpected " << expected.transpose()
                                                     << "\ngot      " << got.transpose();
    // Each block on its own, so small joint entries cannot hide behind the base's.
    const VecX joints = expected.tail(model_.nj);
    EXPECT_LT((got.tail(model_.nj) - joints).norm(), 1e-6 * joints.norm()) << "trial " << trial;
    // Power identity: u . Q_N = 1/2 u^T M_dot u.
    VecX M_dot_u = VecX::Zero(model_.nv);
    for (int s = 0; s < 4; ++s)
      M_dot_u += (kStencilWeights[s] / 1e-3) *
                 (massMatrix(model_, data, advance(model_, q, u, kStencilOffsets[s] * 1e-3)) * u);
    EXPECT_LT(std::abs(u.dot(got) - 0.5 * u.dot(M_dot_u)), 1e-6 * u.norm() * scale) << "trial " << trial;
  }
}

// Q_N holds only velocity products: it vanishes at rest.
TEST_P(Robot, NonlinearTermVanishesAtRest) {
  Data data(model_);
  std::mt19937 rng(515);
  const VecX q = testing::randomConfiguration(model_, rng);
  EXPECT_EQ(nonlinearEffects(model_, data, q, VecX::Zero(model_.nv)).cwiseAbs().maxCoeff(), 0.0);
}

// Q_N is quadratic in u: Q_N(q, s u) = s^2 Q_N(q, u).
TEST_P(Robot, NonlinearTermIsQuadraticInTheSpeeds) {
  Data data(model_);
  std::mt19937 rng(525);
  const VecX q = testing::randomConfiguration(model_, rng);
  const VecX u = testing::randomSpeeds(model_, rng);
  const VecX once = nonlinearEffects(model_, data, q, u);
  const VecX thrice = nonlinearEffects(model_, data, q, 3.0 * u);
  EXPECT_LT((thrice - 9.0 * once).norm(), 1e-12 * thrice.norm());
}

// ---------------------------------------------------------------------------
// Forward and inverse dynamics are each other's inverse, and forward
// dynamics is the dense Cholesky solution of M u_dot = Q - Q_N.

TEST_P(Robot, ForwardAndInverseDynamicsRoundTrip) {
  Data data(model_);
  std::mt19937 rng(808);
  for (int trial = 0; trial < 20; ++trial) {
    const VecX q = testing::randomConfiguration(model_, rng);
    const VecX u = testing::randomSpeeds(model_, rng);
    VecX Q = testing::randomSpeeds(model_, rng, 1.0, 1.0);
    Q.head<3>() *= 100.0;
    Q.segment<3>(3) *= 100.0;
    const VecX u_dot = forwardDynamics(model_, data, q, u, Q);
    const MatX M = massMatrix(model_, data, q);
    const VecX Q_N = nonlinearEffects(model_, data, q, u);
    const VecX dense = M.llt().solve(Q - Q_N);
    EXPECT_LT((u_dot - dense).norm(), 1e-10 * dense.norm()) << "trial " << trial;
    const VecX back = inverseDynamics(model_, data, q, u, u_dot);
    EXPECT_LT((back - Q).norm(), 1e-10 * (Q.norm() + Q_N.norm())) << "trial " << trial;
    // Inverse dynamics is M u_dot + Q_N for any u_dot.
    const VecX any = testing::randomSpeeds(model_, rng, 1.0, 1.0);
    const VecX tau = inverseDynamics(model_, data, q, u, any);
    EXPECT_LT((tau - (M * any + Q_N)).norm(), 1e-10 * (M * any + Q_N).norm()) << "trial " << trial;
  }
}

// ---------------------------------------------------------------------------
// Tool Jacobians against finite differences of the tool
// pose along every unit speed (base columns included): linear rows from the
// tool point's motion, angular rows from log(R(+e) R(-e)^T) / (2 e).

TEST_P(Robot, ToolJacobianMatchesFiniteDifferencesOfToolPose) {
  Data data(model_), moved(model_);
  std::mt19937 rng(707);
  const double h = 1e-5;
  for (int trial = 0; trial < 5; ++trial) {
    const VecX q = testing::randomConfiguration(model_, rng);
    forwardKinematics(model_, data, q);
    for (int arm = 0; arm < static_cast<int>(model_.arms.size()); ++arm) {
      const MatX J = toolJacobian(model_, data, arm);
      ASSERT_EQ(J.rows(), 6);
      ASSERT_EQ(J.cols(), model_.nv);
      MatX expected(6, model_.nv);
      for (int c = 0; c < model_.nv; ++c) {
        forwardKinematics(model_, moved, advance(model_, q, unitSpeed(model_, c), h));
        const Eigen::Isometry3d plus = toolPose(model_, moved, arm);
        forwardKinematics(model_, moved, advance(model_, q, unitSpeed(model_, c), -h));
        const Eigen::Isometry3d minus = toolPose(model_, moved, arm);
        expected.col(c).head<3>() = (plus.translation() - minus.translation()) / (2.0 * h);
        const Eigen::AngleAxisd turn(plus.linear() * minus.linear().transpose());
        expected.col(c).tail<3>() = turn.angle() * turn.axis() / (2.0 * h);
      }
      EXPECT_LT((J - expected).cwiseAbs().maxCoeff(), 1e-7 * expected.cwiseAbs().maxCoeff())
          << "arm " << arm << " trial " << trial << "\nJ\n" << J << "\nfinite differences\n" << expected;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, Robot,
                         ::testing::Values("he2013", "one_arm", "two_arm", "one_arm_nonprincipal_base"),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace srw
