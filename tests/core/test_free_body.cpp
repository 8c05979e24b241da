// Torque-free motion of a free rigid body (core/free_body.hpp) against a
// fine RK4 integration of Euler's equations written out here, and its
// invariants.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "core/free_body.hpp"

namespace srw {
namespace {

Mat3 randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  return Eigen::Quaterniond(gauss(rng), gauss(rng), gauss(rng), gauss(rng)).normalized().toRotationMatrix();
}

FreeBody bodyWithMoments(const Vec3& moments, const Mat3& R_TP) {
  FreeBody body;
  body.mass = 800.0;
  body.p_TCm = Vec3(0.1, -0.2, 0.05);
  body.I_Cm_T = R_TP * moments.asDiagonal() * R_TP.transpose();
  return body;
}

FreeBodyState randomState(std::mt19937& rng, double rate) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  FreeBodyState state;
  state.p_ICm = Vec3(unit(rng), unit(rng), unit(rng));
  state.R_IT = randomRotation(rng);
  state.v_ICm = 0.1 * Vec3(unit(rng), unit(rng), unit(rng));
  state.w_IT_T = rate * Vec3(unit(rng), unit(rng), unit(rng));
  return state;
}

// Euler's equations I w_dot = -w x I w and R_dot = R [w]x, fixed-step RK4
// with the rotation re-orthonormalised: the independent reference.
FreeBodyState eulerReference(const FreeBody& body, FreeBodyState state, double duration, int steps) {
  const Mat3 I = body.I_Cm_T, I_inverse = I.inverse();
  auto skew = [](const Vec3& v) {
    Mat3 m;
    m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return m;
  };
  auto rates = [&](const Mat3& R, const Vec3& w, Mat3& R_dot, Vec3& w_dot) {
    R_dot = R * skew(w);
    w_dot = I_inverse * (-w.cross(I * w));
  };
  const double h = duration / steps;
  for (int i = 0; i < steps; ++i) {
    Mat3 R = state.R_IT, dR1, dR2, dR3, dR4;
    Vec3 w = state.w_IT_T, dw1, dw2, dw3, dw4;
    rates(R, w, dR1, dw1);
    rates(R + 0.5 * h * dR1, w + 0.5 * h * dw1, dR2, dw2);
    rates(R + 0.5 * h * dR2, w + 0.5 * h * dw2, dR3, dw3);
    rates(R + h * dR3, w + h * dw3, dR4, dw4);
    R += h / 6.0 * (dR1 + 2 * dR2 + 2 * dR3 + dR4);
    w += h / 6.0 * (dw1 + 2 * dw2 + 2 * dw3 + dw4);
    const Eigen::JacobiSVD<Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
    state.R_IT = svd.matrixU() * svd.matrixV().transpose();
    state.w_IT_T = w;
  }
  state.p_ICm += duration * state.v_ICm;
  return state;
}

void expectClose(const FreeBodyState& a, const FreeBodyState& b, double tolerance) {
  EXPECT_LT((a.R_IT - b.R_IT).norm(), tolerance);
  EXPECT_LT((a.w_IT_T - b.w_IT_T).norm(), tolerance * (1.0 + b.w_IT_T.norm()));
  EXPECT_LT((a.p_ICm - b.p_ICm).norm(), tolerance);
  EXPECT_EQ(a.v_ICm, b.v_ICm);
}

TEST(FreeBody, AxisymmetricClosedFormMatchesEulerEquations) {
  std::mt19937 rng(1520);
  // A cube (all moments equal), a prolate and an oblate body, axes tilted.
  for (const Vec3& moments : {Vec3(133.3, 133.3, 133.3), Vec3(100, 100, 180), Vec3(150, 150, 90), Vec3(90, 150, 150)}) {
    const FreeBody body = bodyWithMoments(moments, randomRotation(rng));
    const FreeBodyState start = randomState(rng, 0.2);
    const FreeMotionResult exact = torqueFreeMotion(body, start, 20.0);
    EXPECT_TRUE(exact.exact);
    expectClose(exact.state, eulerReference(body, start, 20.0, 20000), 1e-10);
  }
}

TEST(FreeBody, TriaxialSplittingMatchesEulerEquations) {
  std::mt19937 rng(1521);
  const FreeBody body = bodyWithMoments(Vec3(110, 140, 175), randomRotation(rng));
  const FreeBodyState start = randomState(rng, 0.2);
  const FreeMotionResult split = torqueFreeMotion(body, start, 20.0, 1e-2);
  EXPECT_FALSE(split.exact);
  expectClose(split.state, eulerReference(body, start, 20.0, 20000), 1e-9);
}

TEST(FreeBody, MotionIsAFlowAndConservesMomentumAndEnergy) {
  std::mt19937 rng(1522);
  for (const Vec3& moments : {Vec3(100, 100, 180), Vec3(110, 140, 175)}) {
    const FreeBody body = bodyWithMoments(moments, randomRotation(rng));
    const FreeBodyState start = randomState(rng, 0.3);
    const FreeMotionResult whole = torqueFreeMotion(body, start, 7.0, 1e-3);
    const FreeMotionResult first = torqueFreeMotion(body, start, 3.0, 1e-3);
    const FreeMotionResult second = torqueFreeMotion(body, first.state, 4.0, 1e-3);
    // The closed form is a flow to rounding; the splitting to its step's error.
    expectClose(second.state, whole.state, whole.exact ? 1e-12 : 1e-10);
    const Vec3 L0 = angularMomentum(body, start), L1 = angularMomentum(body, whole.state);
    EXPECT_LT((L1 - L0).norm(), 1e-12 * L0.norm());
    EXPECT_LT(std::abs(kineticEnergy(body, whole.state) - kineticEnergy(body, start)),
              (whole.exact ? 1e-12 : 1e-11) * kineticEnergy(body, start));
    EXPECT_LT((whole.state.R_IT.transpose() * whole.state.R_IT - Mat3::Identity()).norm(), 1e-13);
  }
}

TEST(FreeBody, RejectsNonPhysicalBodiesAndStates) {
  FreeBody body = bodyWithMoments(Vec3(1, 1, 1), Mat3::Identity());
  EXPECT_NO_THROW(validateFreeBody(body));
  FreeBody bad = body;
  bad.mass = 0.0;
  EXPECT_THROW(validateFreeBody(bad), std::invalid_argument);
  bad = body;
  bad.I_Cm_T = Vec3(1, 1, 3).asDiagonal();  // violates the triangle inequality
  EXPECT_THROW(validateFreeBody(bad), std::invalid_argument);
  FreeBodyState state;
  state.w_IT_T = Vec3(std::nan(""), 0, 0);
  EXPECT_THROW(torqueFreeMotion(body, state, 1.0), std::invalid_argument);
  EXPECT_THROW(torqueFreeMotion(body, FreeBodyState{}, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace srw
