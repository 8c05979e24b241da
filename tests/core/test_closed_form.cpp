// Cases with a closed-form answer: a rigid base under a constant torque and
// torque-free (Euler-Poinsot) precession, a one-link arm on a free base whose
// counter-rotation follows from angular-momentum conservation, and the
// reference robot's mass and straight-posture tool points summed by hand
// from the digest's tables. The expected numbers come from the formulas
// written here, never from the code under test.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>
#include <random>
#include <vector>

#include "core/dynamics.hpp"
#include "core/free_floating.hpp"
#include "core/integrators.hpp"
#include "core/kinematics.hpp"
#include "core/robot_file.hpp"
#include "tests/support/random_state.hpp"
#include "tests/support/reference_robot.hpp"

namespace srw {
namespace {

constexpr double kPi = 3.14159265358979323846;

AdaptiveOptions tightOptions() {
  AdaptiveOptions options;
  options.relative_tolerance = 1e-12;
  options.absolute_tolerance = 1e-13;
  options.initial_step = 1e-3;
  return options;
}

Mat3 rotationOf(const VecX& q) { return Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix(); }

/// Angle of the rotation R_a R_b^T (how far apart two attitudes are) [rad].
double angleBetween(const Mat3& R_a, const Mat3& R_b) { return Eigen::AngleAxisd(R_a * R_b.transpose()).angle(); }

void setQuaternion(VecX& q, const Mat3& R) {
  const Eigen::Quaterniond quat(R);
  q.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
}

/// A model with a base only (no arms): Model::finalize accepts it (nj = 0).
Model rigidBase(double mass, const Mat3& I_Cm) {
  Model model;
  model.name = "rigid_base";
  Body base;
  base.name = "base";
  base.mass = mass;
  base.I_Cm_L = I_Cm;
  model.bodies.push_back(base);
  model.finalize();
  return model;
}

/// Integrates the free-floating robot from y under the constant generalised
/// force Q up to t1, calling `check(t, y)` after every accepted step.
void simulate(const Model& model, VecX& y, const VecX& Q, double t1,
              const std::function<void(double, const VecX&)>& check) {
  Data data(model);
  DormandPrince integrator(tightOptions());
  const AdaptiveResult result =
      integrator.integrate(freeFloatingRightHandSide(model, data, Q), 0.0, t1, y, freeFloatingProjection(model), check);
  ASSERT_EQ(result.status, AdaptiveResult::Status::Success);
}

// ---------------------------------------------------------------------------
// A rigid base from rest under a constant base-frame torque T about a
// principal axis k (and a constant inertial force F): Euler's equations
// reduce to I_k w_dot = T, so w(t) = T t / I_k about axis k, the attitude is
// R0 Rot(e_k, T t^2 / (2 I_k)), and p(t) = p0 + F t^2 / (2 m).
TEST(RigidBase, ConstantTorqueAboutAPrincipalAxisFromRest) {
  const Vec3 moments(4500.0, 5876.0, 5913.0);  // the reference robot's base, kg m^2
  const double mass = 3600.0;
  const Model model = rigidBase(mass, moments.asDiagonal());
  ASSERT_EQ(model.nv, 6);
  const Mat3 R0 = Eigen::AngleAxisd(0.4, Vec3(1.0, -2.0, 0.5).normalized()).toRotationMatrix();
  const Vec3 p0(0.3, -0.2, 1.0);
  const Vec3 force(20.0, -35.0, 10.0);  // N, inertial
  for (int axis = 0; axis < 3; ++axis) {
    const double torque = 100.0;  // N m
    VecX Q = VecX::Zero(6);
    Q.head<3>() = force;
    Q[3 + axis] = torque;
    VecX q = neutralConfiguration(model);
    q.head<3>() = p0;
    setQuaternion(q, R0);
    VecX y = stackState(q, VecX::Zero(6));
    double worst_rate = 0.0, worst_angle = 0.0, worst_position = 0.0;
    simulate(model, y, Q, 10.0, [&](double t, const VecX& state) {
      const double I = moments[axis];
      Vec3 w_expected = Vec3::Zero();
      w_expected[axis] = torque * t / I;
      const Mat3 R_expected = R0 * Eigen::AngleAxisd(torque * t * t / (2.0 * I), Vec3::Unit(axis)).toRotationMatrix();
      const Vec3 p_expected = p0 + force * t * t / (2.0 * mass);
      worst_rate = std::max(worst_rate, (state.segment<3>(10) - w_expected).norm());
      worst_angle = std::max(worst_angle, angleBetween(rotationOf(state), R_expected));
      worst_position = std::max(worst_position, (state.head<3>() - p_expected).norm());
    });
    // At 10 s: w = 0.17-0.22 rad/s, angle = 0.85-1.1 rad, displacement 0.6 m.
    EXPECT_LT(worst_rate, 1e-10) << "axis " << axis;
    EXPECT_LT(worst_angle, 1e-10) << "axis " << axis;
    EXPECT_LT(worst_position, 1e-10) << "axis " << axis;
  }
}

// Torque-free rotation of an axisymmetric body, I = diag(I1, I1, I3).
// Body frame: w3 is constant and (w1, w2) turns at Omega = (I3 - I1) w3 / I1,
//   w1 + i w2 = (w1(0) + i w2(0)) exp(i Omega t).
// Inertial frame: the angular momentum L = R0 I w(0) is fixed and the body
// precesses about it at |L| / I1 while spinning at -Omega about its own
// axis: R(t) = Rot(L/|L|, |L| t / I1) R0 Rot(e3, -Omega t).
TEST(RigidBase, TorqueFreeAxisymmetricBodyPrecessesAtTheKnownRate) {
  const double I1 = 500.0, I3 = 800.0, mass = 1000.0;
  const Model model = rigidBase(mass, Vec3(I1, I1, I3).asDiagonal());
  const Mat3 R0 = Eigen::AngleAxisd(1.1, Vec3(0.3, 1.0, -0.4).normalized()).toRotationMatrix();
  const Vec3 w0(0.3, -0.1, 0.7);
  const Vec3 v0(0.05, 0.02, -0.01);
  const Vec3 L = R0 * (Vec3(I1, I1, I3).asDiagonal() * w0);
  const double precession = L.norm() / I1;
  const double Omega = (I3 - I1) * w0[2] / I1;

  VecX q = neutralConfiguration(model);
  setQuaternion(q, R0);
  VecX u(6);
  u << v0, w0;
  VecX y = stackState(q, u);
  double worst_rate = 0.0, worst_angle = 0.0, worst_position = 0.0;
  simulate(model, y, VecX::Zero(6), 20.0, [&](double t, const VecX& state) {
    const std::complex<double> transverse =
        std::complex<double>(w0[0], w0[1]) * std::exp(std::complex<double>(0.0, Omega * t));
    const Vec3 w_expected(transverse.real(), transverse.imag(), w0[2]);
    const Mat3 R_expected = Eigen::AngleAxisd(precession * t, L.normalized()).toRotationMatrix() * R0 *
                            Eigen::AngleAxisd(-Omega * t, Vec3::UnitZ()).toRotationMatrix();
    worst_rate = std::max(worst_rate, (state.segment<3>(10) - w_expected).norm());
    worst_angle = std::max(worst_angle, angleBetween(rotationOf(state), R_expected));
    worst_position = std::max(worst_position, (state.head<3>() - v0 * t).norm());
  });
  // Over 20 s the body precesses |L| t / I1 = 25 rad and spins 8.4 rad.
  EXPECT_LT(worst_rate, 1e-9);
  EXPECT_LT(worst_angle, 1e-9);
  EXPECT_LT(worst_position, 1e-10);
}

// ---------------------------------------------------------------------------
// A one-link arm on a free base, planar: the hinge sits on the base x axis at
// distance d from the base centre of mass, its axis is the base z axis (a
// principal axis), the link's centre of mass is at distance c along the link
// x axis and z is a principal axis of the link too. Everything starts at
// rest, nothing acts on the base, a joint torque acts on the link. The motion
// stays in the base's x-y plane; let beta be the base's rotation about z and
// theta the joint angle (the link's absolute angle is beta + theta).
//
// The system centre of mass stays put. With rho = (link com - base com) =
// d e(beta) + c e(beta + theta), e(a) = [cos a, sin a], and the reduced mass
// mu = m_b m_l / (m_b + m_l), the angular momentum about the system centre of
// mass is
//   L = I_b beta_dot + I_l (beta_dot + theta_dot) + mu (rho x rho_dot)
//     = (C + 2 B cos theta) beta_dot + (A + B cos theta) theta_dot = 0,
// with A = I_l + mu c^2, B = mu d c, C = I_b + I_l + mu (d^2 + c^2), I_b and
// I_l the central moments about z. Hence, whatever the torque history,
//   d beta / d theta = -(A + B cos theta) / (C + 2 B cos theta)
//                    = -1/2 - (A - C/2) / (C + 2 B cos theta),
// and with  int ds / (a + b cos s) = 2 / sqrt(a^2 - b^2) atan(k tan(s / 2)),
// k = sqrt((a - b) / (a + b)) (a > |b|), continued past |s| = pi as
// atan2(k sin(s / 2), cos(s / 2)) (valid for |s| < 2 pi):
//   beta(theta) = -(theta - theta0) / 2 - (A - C/2) (G(theta) - G(theta0)),
//   G(s) = 2 / sqrt(C^2 - 4 B^2) atan2(k sin(s / 2), cos(s / 2)),
//   k = sqrt((C - 2B) / (C + 2B)).
// The base centre of mass follows from the fixed system centre of mass:
//   p_IB = p_Icom - m_l / (m_b + m_l) R_IB(beta) [d e(0) + c e(theta)].
struct PlanarArm {
  double m_b = 200.0, I_b = 60.0;  // base mass and central moment about z
  double m_l = 30.0, I_l = 3.6;    // link mass and central moment about z
  double d = 0.8, c = 0.6;         // hinge offset, link centre-of-mass offset [m]
};

Model planarArmModel(const PlanarArm& arm) {
  Model model;
  model.name = "planar_arm";
  Body base;
  base.name = "base";
  base.mass = arm.m_b;
  base.I_Cm_L = Vec3(40.0, 55.0, arm.I_b).asDiagonal();
  model.bodies.push_back(base);
  Body link;
  link.name = "arm/link";
  link.parent = 0;
  link.arm = 0;
  link.p_PJ = Vec3(arm.d, 0.0, 0.0);
  link.axis_L = Vec3::UnitZ();
  link.mass = arm.m_l;
  link.p_LCm = Vec3(arm.c, 0.0, 0.0);
  link.I_Cm_L = Vec3(0.2, 3.5, arm.I_l).asDiagonal();
  model.bodies.push_back(link);
  Arm chain;
  chain.name = "arm";
  chain.bodies = {1};
  chain.first_joint = 0;
  chain.p_LTool = Vec3(1.2, 0.0, 0.0);
  model.arms.push_back(chain);
  model.finalize();
  return model;
}

double baseAngleFromJointAngle(const PlanarArm& arm, double theta0, double theta) {
  const double mu = arm.m_b * arm.m_l / (arm.m_b + arm.m_l);
  const double A = arm.I_l + mu * arm.c * arm.c;
  const double B = mu * arm.d * arm.c;
  const double C = arm.I_b + arm.I_l + mu * (arm.d * arm.d + arm.c * arm.c);
  const auto G = [&](double s) {
    const double k = std::sqrt((C - 2.0 * B) / (C + 2.0 * B));
    return 2.0 / std::sqrt(C * C - 4.0 * B * B) * std::atan2(k * std::sin(s / 2.0), std::cos(s / 2.0));
  };
  return -(theta - theta0) / 2.0 - (A - C / 2.0) * (G(theta) - G(theta0));
}

void checkPlanarCounterRotation(const std::function<double(double)>& torque, double duration) {
  const PlanarArm arm;
  const Model model = planarArmModel(arm);
  ASSERT_EQ(model.nv, 7);
  const Mat3 R0 = Eigen::AngleAxisd(0.9, Vec3(-0.2, 0.7, 0.4).normalized()).toRotationMatrix();
  const Vec3 p0(1.0, -0.5, 0.25);
  const double theta0 = 0.3;
  VecX q = neutralConfiguration(model);
  q.head<3>() = p0;
  setQuaternion(q, R0);
  q[7] = theta0;
  const double m_total = arm.m_b + arm.m_l;
  const auto relative = [&](double theta) { return Vec3(arm.d + arm.c * std::cos(theta), arm.c * std::sin(theta), 0.0); };
  const Vec3 com = p0 + arm.m_l / m_total * (R0 * relative(theta0));

  Data data(model);
  VecX Q = VecX::Zero(7);
  const OdeRightHandSide f = [&](double t, const VecX& y, VecX& y_dot) {
    y_dot.resize(y.size());
    Q[6] = torque(t);
    stateDerivative(model, data, y, Q, y_dot);
  };
  VecX y = stackState(q, VecX::Zero(7));
  double worst_angle = 0.0, worst_tilt = 0.0, worst_position = 0.0, theta_range = 0.0;
  DormandPrince integrator(tightOptions());
  const AdaptiveResult result = integrator.integrate(
      f, 0.0, duration, y, freeFloatingProjection(model), [&](double, const VecX& state) {
        const double theta = state[7];
        ASSERT_LT(std::abs(theta), 2.0 * kPi) << "the closed form is written for |theta| < 2 pi";
        theta_range = std::max(theta_range, std::abs(theta - theta0));
        const double beta = baseAngleFromJointAngle(arm, theta0, theta);
        const Mat3 R_relative = R0.transpose() * rotationOf(state);  // should be Rot(z, beta)
        worst_tilt = std::max(worst_tilt, std::abs(1.0 - R_relative(2, 2)));
        worst_angle = std::max(worst_angle, std::abs(std::atan2(R_relative(1, 0), R_relative(0, 0)) - beta));
        const Mat3 R_expected = R0 * Eigen::AngleAxisd(beta, Vec3::UnitZ()).toRotationMatrix();
        const Vec3 p_expected = com - arm.m_l / m_total * (R_expected * relative(theta));
        worst_position = std::max(worst_position, (state.head<3>() - p_expected).norm());
      });
  ASSERT_EQ(result.status, AdaptiveResult::Status::Success);
  // The joint swept a large angle, and the base turned noticeably.
  EXPECT_GT(theta_range, 1.5);
  EXPECT_GT(std::abs(baseAngleFromJointAngle(arm, theta0, y[7])), 0.2);
  EXPECT_LT(worst_angle, 1e-9);
  EXPECT_LT(worst_tilt, 1e-12);
  EXPECT_LT(worst_position, 1e-9);
}

TEST(OneLinkArm, BaseCounterRotationUnderAConstantJointTorque) {
  checkPlanarCounterRotation([](double) { return 0.8; }, 6.0);
}

// The relation between beta and theta does not depend on the torque history.
TEST(OneLinkArm, BaseCounterRotationUnderAReversingJointTorque) {
  checkPlanarCounterRotation([](double t) { return 2.0 * std::sin(0.9 * t) + 0.3; }, 8.0);
}

// ---------------------------------------------------------------------------
// The reference robot against the digest's tables, by hand.

TEST(ReferenceRobotByHand, TotalMassIs3810Kilograms) {
  const Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  EXPECT_DOUBLE_EQ(model.total_mass, 3810.0);
  double sum = 0.0;
  for (const Body& body : model.bodies) sum += body.mass;
  EXPECT_NEAR(sum, 3810.0, 1e-9);
  EXPECT_EQ(model.arms.size(), 3u);
  EXPECT_EQ(model.nj, 21);
}

// Straight posture (all joints zero): every link frame is parallel to its
// mount frame, so the tool point is the mount point plus the mount rotation
// applied to the sum of Table 2's offsets r_{1,2} + ... + r_{6,7} + r_{7,8}:
//   x: 0.12 + 1 + 1.15 + 0.15 + 0.1 + 0.1 + 0 = 2.62
//   y: 0
//   z: 0.1 + 0.12 + 0.12 + 0 + 0 + 0 - 0.3 = 0.04
// Mount frames: arm 1 identity, arms 2 and 3 rotated about base x by -120 and
// -240 deg; Rx(a) [x, 0, z] = [x, -z sin a, z cos a], with sin(-120 deg) =
// -sqrt(3)/2, cos(-120 deg) = -1/2, sin(-240 deg) = +sqrt(3)/2,
// cos(-240 deg) = -1/2. The tool frame is link 7's, i.e. the mount frame.
TEST(ReferenceRobotByHand, ToolPointsInTheStraightPosture) {
  const Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  Data data(model);
  const double half_root3 = std::sqrt(3.0) / 2.0;
  const std::vector<Vec3> expected = {
      Vec3(0.65 + 0.12 + 1.0 + 1.15 + 0.15 + 0.1 + 0.1, 0.0, 0.6928 + 0.1 + 0.12 + 0.12 - 0.3),
      Vec3(0.65 + 2.62, 0.6 + half_root3 * 0.04, -0.3464 - 0.5 * 0.04),
      Vec3(0.65 + 2.62, -0.6 - half_root3 * 0.04, -0.3464 - 0.5 * 0.04)};
  const std::vector<Mat3> mount = {Mat3::Identity(),
                                   Eigen::AngleAxisd(-120.0 * kPi / 180.0, Vec3::UnitX()).toRotationMatrix(),
                                   Eigen::AngleAxisd(-240.0 * kPi / 180.0, Vec3::UnitX()).toRotationMatrix()};
  // Base at the origin, then at a general pose: p_IT = p_IB + R_IB p_BT.
  const Mat3 R_IB = Eigen::AngleAxisd(0.8, Vec3(1.0, 1.0, -2.0).normalized()).toRotationMatrix();
  const Vec3 p_IB(2.0, -1.0, 0.5);
  for (int pose = 0; pose < 2; ++pose) {
    VecX q = neutralConfiguration(model);
    const Mat3 R = pose == 0 ? Mat3::Identity() : R_IB;
    const Vec3 p = pose == 0 ? Vec3::Zero() : p_IB;
    q.head<3>() = p;
    setQuaternion(q, R);
    forwardKinematics(model, data, q);
    for (int arm = 0; arm < 3; ++arm) {
      const Eigen::Isometry3d X_IT = toolPose(model, data, arm);
      EXPECT_LT((X_IT.translation() - (p + R * expected[arm])).norm(), 1e-12) << "arm " << arm + 1 << " pose " << pose;
      EXPECT_LT((X_IT.linear() - R * mount[arm]).cwiseAbs().maxCoeff(), 1e-12) << "arm " << arm + 1 << " pose " << pose;
    }
  }
}

// Mass distribution of the straight posture by hand from Tables 1-3: each
// link's centre of mass is its hinge o_j (the running sum of Table 2's
// offsets in the mount frame) plus c_j = S_j / m_j; Table 3's link inertias
// are about the hinge, so the central ones are J_j - m_j (|c_j|^2 1 - c_j
// c_j^T). The system centre of mass and the locked robot's inertia about it
// (parallel-axis sums) must agree with core's centerOfMass and with the mass
// matrix: a motion with the system centre of mass at rest and the robot
// locked, u = [-(w x (com - p_IB)); w; 0], has T = 1/2 w . I_sys w.
TEST(ReferenceRobotByHand, MassDistributionInTheStraightPosture) {
  const double link_mass[7] = {5.0, 25.0, 25.0, 3.5, 3.5, 2.0, 6.0};
  const Vec3 static_moment[7] = {{0, 0, 0.25},   {12.5, 0, 0}, {14.375, 0, 0}, {0.2625, 0, 0},
                                 {0.2625, 0, 0}, {0.1, 0, 0},  {0, 0, -0.9}};
  const Vec3 hinge_inertia[7] = {{0.01979, 0.01979, 0.01025}, {0.0513, 11.036, 11.036}, {0.0513, 11.036, 11.036},
                                 {0.0107, 0.0294, 0.0294},    {0.0107, 0.0294, 0.0294}, {0.0041, 0.00794, 0.00794},
                                 {0.1838, 0.1838, 0.0123}};
  const Vec3 offset[7] = {{0, 0, 0}, {0.12, 0, 0.1}, {1.0, 0, 0.12}, {1.15, 0, 0.12},
                          {0.15, 0, 0}, {0.1, 0, 0}, {0.1, 0, 0}};  // r_{j-1,j}; joint 1 at the mount
  const Vec3 mount_point[3] = {{0.65, 0.0, 0.6928}, {0.65, 0.6, -0.3464}, {0.65, -0.6, -0.3464}};
  const auto skew_inertia = [](double m, const Vec3& r) {
    return Mat3(m * (r.squaredNorm() * Mat3::Identity() - r * r.transpose()));
  };

  std::vector<double> masses = {3600.0};
  std::vector<Vec3> centres = {Vec3::Zero()};
  std::vector<Mat3> central = {Vec3(4500.0, 5876.0, 5913.0).asDiagonal()};
  for (int arm = 0; arm < 3; ++arm) {
    const Mat3 R_mount = Eigen::AngleAxisd(-120.0 * arm * kPi / 180.0, Vec3::UnitX()).toRotationMatrix();
    Vec3 hinge = Vec3::Zero();
    for (int j = 0; j < 7; ++j) {
      hinge += offset[j];
      const Vec3 c = static_moment[j] / link_mass[j];
      masses.push_back(link_mass[j]);
      centres.push_back(mount_point[arm] + R_mount * (hinge + c));
      const Mat3 I_central = Mat3(hinge_inertia[j].asDiagonal()) - skew_inertia(link_mass[j], c);
      central.push_back(R_mount * I_central * R_mount.transpose());
    }
  }
  double total = 0.0;
  Vec3 com = Vec3::Zero();
  for (std::size_t b = 0; b < masses.size(); ++b) {
    total += masses[b];
    com += masses[b] * centres[b];
  }
  com /= total;
  Mat3 I_system = Mat3::Zero();
  for (std::size_t b = 0; b < masses.size(); ++b) I_system += central[b] + skew_inertia(masses[b], centres[b] - com);

  const Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  Data data(model);
  const VecX q = neutralConfiguration(model);
  forwardKinematics(model, data, q);
  EXPECT_NEAR(total, 3810.0, 1e-9);
  EXPECT_LT((centerOfMass(model, data) - com).norm(), 1e-14 * (1.0 + com.norm()));
  const MatX M = massMatrix(model, data, q);
  for (const Vec3& w : {Vec3(1.0, 0.0, 0.0), Vec3(0.0, 1.0, 0.0), Vec3(0.0, 0.0, 1.0), Vec3(0.3, -0.7, 0.5)}) {
    VecX u = VecX::Zero(model.nv);
    u.head<3>() = -w.cross(com);  // the base centre of mass is at the origin
    u.segment<3>(3) = w;          // base frame = inertial frame here
    const double expected = 0.5 * w.dot(I_system * w);
    EXPECT_LT(std::abs(0.5 * u.dot(M * u) - expected), 1e-12 * expected) << "w = " << w.transpose();
  }
}

// The stowed posture of the paper for arm 1 by hand would need the whole
// chain; instead a one-joint check: turning joint 1 of arm 1 (axis +z of the
// mount frame) by 90 deg swings the straight arm's horizontal reach 2.62 m
// from +x to +y about the mount point.
TEST(ReferenceRobotByHand, FirstJointSwingsTheStraightArmAboutTheMountZAxis) {
  const Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  Data data(model);
  VecX q = neutralConfiguration(model);
  q[7 + 0] = kPi / 2.0;
  forwardKinematics(model, data, q);
  const Vec3 expected(0.65, 2.62, 0.6928 + 0.04);
  EXPECT_LT((toolPose(model, data, 0).translation() - expected).norm(), 1e-12);
}

// Joints 2-7 of arm 1 turned one at a time by +90 deg from the straight
// posture, by hand from the digest. Straight, in the mount frame (= base
// frame for arm 1), the hinges are the running sums of Table 2:
//   o2 = (0.12, 0, 0.1), o3 = (1.12, 0, 0.22), o4 = (2.27, 0, 0.34),
//   o5 = (2.42, 0, 0.34), o6 = (2.52, 0, 0.34), o7 = (2.62, 0, 0.34),
// and the tool point is o7 + (0, 0, -0.3) = (2.62, 0, 0.04). Turning joint j
// by 90 deg rotates the outboard chain about its axis through o_j:
//   about -y: (x, y, z) -> (-z, y, x)   (the arm lifts: +x goes to +z)
//   about +z: (x, y, z) -> (-y, x, z)
//   about +x: (x, y, z) -> (x, -z, y)
// applied to tool - o_j; the tool frame turns by the same rotation. The
// mount point (0.65, 0, 0.6928) is then added. Joint 7's axis passes through
// the tool point, so only the tool's orientation pins its sign.
TEST(ReferenceRobotByHand, EachOfJointsTwoToSevenTurnedByNinetyDegrees) {
  const Model& model = testing::referenceRobot();
  Data data(model);
  Mat3 about_minus_y, about_z, about_x;
  about_minus_y << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  about_z << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  about_x << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  struct Case {
    int joint;  // 1-based, arm 1
    Vec3 tool;  // p_IT, base at the origin with identity attitude
    Mat3 R_IT;
  };
  const std::vector<Case> cases = {
      // tool - o2 = (2.5, 0, -0.06) -> (0.06, 0, 2.5); + o2 = (0.18, 0, 2.6)
      {2, Vec3(0.65 + 0.18, 0.0, 0.6928 + 2.6), about_minus_y},
      // tool - o3 = (1.5, 0, -0.18) -> (0.18, 0, 1.5); + o3 = (1.30, 0, 1.72)
      {3, Vec3(0.65 + 1.30, 0.0, 0.6928 + 1.72), about_minus_y},
      // tool - o4 = (0.35, 0, -0.3) -> (0.3, 0, 0.35); + o4 = (2.57, 0, 0.69)
      {4, Vec3(0.65 + 2.57, 0.0, 0.6928 + 0.69), about_minus_y},
      // tool - o5 = (0.2, 0, -0.3) -> (0, 0.2, -0.3); + o5 = (2.42, 0.2, 0.04)
      {5, Vec3(0.65 + 2.42, 0.2, 0.6928 + 0.04), about_z},
      // tool - o6 = (0.1, 0, -0.3) -> (0.1, 0.3, 0); + o6 = (2.62, 0.3, 0.34)
      {6, Vec3(0.65 + 2.62, 0.3, 0.6928 + 0.34), about_x},
      // tool - o7 = (0, 0, -0.3) lies on the axis: unchanged
      {7, Vec3(0.65 + 2.62, 0.0, 0.6928 + 0.04), about_z},
  };
  for (const Case& c : cases) {
    VecX q = neutralConfiguration(model);
    q[model.jointConfigIndex(c.joint - 1)] = kPi / 2.0;
    forwardKinematics(model, data, q);
    const Eigen::Isometry3d X_IT = toolPose(model, data, 0);
    EXPECT_LT((X_IT.translation() - c.tool).norm(), 1e-12) << "joint " << c.joint << ": "
                                                           << X_IT.translation().transpose();
    EXPECT_LT((X_IT.linear() - c.R_IT).cwiseAbs().maxCoeff(), 1e-12) << "joint " << c.joint;
  }
  // The same turn of joint 2 on arm 2: the mount frame is the base frame
  // turned by -120 deg about x, (x, y, z) -> (x, -y/2 + z sqrt(3)/2,
  // -y sqrt(3)/2 - z/2), so (0.18, 0, 2.6) lands at (0.18, 1.3 sqrt(3), -1.3)
  // from the mount point (0.65, 0.6, -0.3464).
  VecX q = neutralConfiguration(model);
  q[model.jointConfigIndex(model.arms[1].first_joint + 1)] = kPi / 2.0;
  forwardKinematics(model, data, q);
  EXPECT_LT((toolPose(model, data, 1).translation() - Vec3(0.83, 0.6 + 1.3 * std::sqrt(3.0), -0.3464 - 1.3)).norm(),
            1e-12);
}

// The paper's stowed posture, q = [-7.02, 155.24, -142.08, -13.15, -3.37, 0,
// 0] deg, by hand. Joints 2-4 share the axis -y, so after joint 1 the chain
// up to link 4 is planar in the link-1 x-z plane: with P(a)(x, z) =
// (x cos a - z sin a, x sin a + z cos a) (a turn by a about -y) and
// a2 = q2, a3 = q2 + q3, a4 = a3 + q4,
//   o3 = o2 + P(a2)(1, 0.12), o4 = o3 + P(a3)(1.15, 0.12), o5 = o4 + P(a4)(0.15, 0).
// Joint 5 turns about link 4's z, joints 6 and 7 are at zero, so links 5-7
// share one frame, and with link 4's axes ex4 = (cos a4, 0, sin a4),
// ez4 = (-sin a4, 0, cos a4):
//   tool = o5 + 0.2 (cos q5 ex4 + sin q5 e_y) - 0.3 ez4   (link-1 axes),
// then turned by q1 about z and placed at the mount. Every arm starts there
// (the paper gives arm 1 and calls the arms identical); the tool frame is
// R_mount Rz(q1) Rot(-y, a4) Rz(q5).
TEST(ReferenceRobotByHand, ToolPointsOfTheStowedPosture) {
  const Model& model = testing::referenceRobot();
  Data data(model);
  const double deg = kPi / 180.0;
  const double q1 = -7.02 * deg, q2 = 155.24 * deg, q3 = -142.08 * deg, q4 = -13.15 * deg, q5 = -3.37 * deg;
  const auto planar = [](double a, double x, double z) {
    return Eigen::Vector2d(x * std::cos(a) - z * std::sin(a), x * std::sin(a) + z * std::cos(a));
  };
  const double a2 = q2, a3 = q2 + q3, a4 = a3 + q4;
  const Eigen::Vector2d o2(0.12, 0.1);
  const Eigen::Vector2d o3 = o2 + planar(a2, 1.0, 0.12);
  const Eigen::Vector2d o4 = o3 + planar(a3, 1.15, 0.12);
  const Eigen::Vector2d o5 = o4 + planar(a4, 0.15, 0.0);
  const Vec3 ex4(std::cos(a4), 0.0, std::sin(a4)), ez4(-std::sin(a4), 0.0, std::cos(a4));
  const Vec3 tool_link1 = Vec3(o5[0], 0.0, o5[1]) + 0.2 * (std::cos(q5) * ex4 + std::sin(q5) * Vec3::UnitY()) - 0.3 * ez4;
  const Vec3 tool_mount(std::cos(q1) * tool_link1.x() - std::sin(q1) * tool_link1.y(),
                        std::sin(q1) * tool_link1.x() + std::cos(q1) * tool_link1.y(), tool_link1.z());
  const Mat3 R_mount_tool = Eigen::AngleAxisd(q1, Vec3::UnitZ()).toRotationMatrix() *
                            Eigen::AngleAxisd(a4, -Vec3::UnitY()).toRotationMatrix() *
                            Eigen::AngleAxisd(q5, Vec3::UnitZ()).toRotationMatrix();
  const Vec3 mount_point[3] = {{0.65, 0.0, 0.6928}, {0.65, 0.6, -0.3464}, {0.65, -0.6, -0.3464}};

  const double stowed_joints[5] = {q1, q2, q3, q4, q5};
  VecX q = neutralConfiguration(model);
  for (int arm = 0; arm < 3; ++arm)
    for (int j = 0; j < 5; ++j) q[model.jointConfigIndex(7 * arm + j)] = stowed_joints[j];
  forwardKinematics(model, data, q);
  for (int arm = 0; arm < 3; ++arm) {
    const Mat3 R_B_mount = Eigen::AngleAxisd(-120.0 * arm * deg, Vec3::UnitX()).toRotationMatrix();
    const Eigen::Isometry3d X_IT = toolPose(model, data, arm);
    EXPECT_LT((X_IT.translation() - (mount_point[arm] + R_B_mount * tool_mount)).norm(), 1e-12) << "arm " << arm + 1;
    EXPECT_LT((X_IT.linear() - R_B_mount * R_mount_tool).cwiseAbs().maxCoeff(), 1e-12) << "arm " << arm + 1;
  }
  // Folded back over the base, not into it (the digest's reason for the
  // axis signs): the elbow o3 lies behind the mount face (base x = 0.65),
  // above the base cylinder (radius 0.70 about base x) by some 0.4 m.
  const double elbow_x = 0.65 + std::cos(q1) * o3[0];
  const double elbow_radius = 0.6928 + o3[1];  // arm 1: the mount frame's z is the base's
  EXPECT_LT(elbow_x, 0.0);
  EXPECT_GT(elbow_radius, 0.70 + 0.3);
  // The shipped state file is this posture on every arm.
  const VecX& stowed = testing::stowedState().q;
  for (int joint = 0; joint < model.nj; ++joint)
    EXPECT_NEAR(stowed[model.jointConfigIndex(joint)], q[model.jointConfigIndex(joint)], 1e-15) << "joint " << joint;
}

}  // namespace
}  // namespace srw
