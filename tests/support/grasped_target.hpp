#pragma once
// Grasped targets for the closed-chain tests: a random robot configuration
// with the target's grasp frames put where the tools are, so that the welds
// hold exactly, and speeds that satisfy them. The generator is passed in.
#include <Eigen/SVD>

#include <random>
#include <vector>

#include "core/closed_chain.hpp"
#include "core/kinematics.hpp"
#include "tests/support/random_state.hpp"
#include "tests/support/reference_robot.hpp"

namespace srw::testing {

// A target with three distinct moments and an off-centre centre of mass, so
// that no symmetry hides a frame or sign error.
inline FreeBody asymmetricTarget() {
  FreeBody body;
  body.mass = 800.0;
  body.p_TCm = Vec3(0.05, -0.03, 0.08);
  const Mat3 R = Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  body.I_Cm_T = R * Vec3(110.0, 140.0, 175.0).asDiagonal() * R.transpose();
  return body;
}

inline Eigen::Isometry3d randomPose(std::mt19937& rng, double reach) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(gauss(rng), gauss(rng), gauss(rng), gauss(rng)).normalized().toRotationMatrix();
  X.translation() = reach * Vec3(unit(rng), unit(rng), unit(rng));
  return X;
}

// A consistent grasped state: random robot configuration and target pose;
// each welded arm's grasp frame is put where its tool is (so e(q) = 0).
struct Grasped {
  std::vector<GraspWeld> welds;
  VecX q;
};

inline Grasped graspAt(const Model& robot, const FreeBody& target, const std::vector<int>& arms, std::mt19937& rng) {
  Grasped out;
  out.q = VecX::Zero(robot.nq + 7);
  out.q.head(robot.nq) = testing::randomConfiguration(robot, rng);
  FreeBodyState state;
  const Eigen::Isometry3d X_IT = randomPose(rng, 2.0);
  state.R_IT = X_IT.linear();
  state.p_ICm = X_IT * target.p_TCm;
  Data data(robot);
  forwardKinematics(robot, data, out.q.head(robot.nq));
  for (int arm : arms) out.welds.push_back({arm, X_IT.inverse() * toolPose(robot, data, arm)});
  const ClosedChainModel model(robot, target, out.welds);
  VecX u = VecX::Zero(model.nv);
  setTargetState(model, state, out.q, u);
  return out;
}

// Speeds that satisfy the welds: random speeds projected onto null(J) with
// a dense SVD (not the library's M-weighted projection).
inline VecX consistentSpeeds(const ClosedChainModel& model, const VecX& q, std::mt19937& rng) {
  ClosedChainData data(model);
  VecX u(model.nv);
  u.head(model.robot.nv) = testing::randomSpeeds(model.robot, rng, 0.1, 0.3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 6; ++i) u[model.robot.nv + i] = 0.1 * unit(rng);
  weldKinematics(model, data, q, u);
  const Eigen::JacobiSVD<MatX> svd(data.J, Eigen::ComputeFullV);
  const int rank = static_cast<int>(svd.rank());
  const MatX Z = svd.matrixV().rightCols(model.nv - rank);
  return Z * (Z.transpose() * u);
}

// The reference cube (Table 3) and a capture of it by the stowed reference
// robot (for the detumble tests and benchmarks).
inline FreeBody referenceCube() {
  FreeBody body;
  body.mass = 800.0;
  body.I_Cm_T = (400.0 / 3.0) * Mat3::Identity();
  return body;
}

// The stowed robot with the cube's centre at the tools' centroid and the
// grasp frames where the tools are; the cube tumbles at `rate` about a
// random axis and drifts slowly, the robot at rest: the tools meet their
// handles with the handles' own velocity as the residual.
struct CaptureCase {
  std::vector<GraspWeld> welds;
  VecX q, u;
};

inline CaptureCase captureCase(double rate, std::mt19937& rng) {
  const Model& robot = testing::referenceRobot();
  const RobotState& stowed = testing::stowedState();
  Data data(robot);
  forwardKinematics(robot, data, stowed.q);
  Vec3 centroid = Vec3::Zero();
  for (int a = 0; a < 3; ++a) centroid += toolPose(robot, data, a).translation() / 3.0;
  Eigen::Isometry3d X_IT = Eigen::Isometry3d::Identity();
  X_IT.translation() = centroid + Vec3(0.6, 0.0, 0.0);
  CaptureCase out;
  for (int a = 0; a < 3; ++a) out.welds.push_back({a, X_IT.inverse() * toolPose(robot, data, a)});
  const ClosedChainModel model(robot, referenceCube(), out.welds);
  out.q = VecX::Zero(model.nq);
  out.u = VecX::Zero(model.nv);
  out.q.head(robot.nq) = stowed.q;
  std::normal_distribution<double> gauss(0.0, 1.0);
  FreeBodyState target;
  target.p_ICm = X_IT.translation();
  target.R_IT = X_IT.linear();
  target.w_IT_T = rate * Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
  target.v_ICm = 0.005 * Vec3(gauss(rng), gauss(rng), gauss(rng));
  setTargetState(model, target, out.q, out.u);
  return out;
}

}  // namespace srw::testing
