#include "control/cooperative_detumble.hpp"

#include <Eigen/LU>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>

#include "control/control_coordinates.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/rotation.hpp"

namespace srw {
namespace {

Mat3 pointShift(double mass, const Vec3& d) { return mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()); }

}  // namespace

Mat3 lockedInertia(const ClosedChainModel& model, const ClosedChainData& data, const ConstVectorRef& q) {
  const Data& rd = data.robot;
  const Vec3 p_IO = rd.p_IL[0];
  const FreeBodyState target = targetState(model, q, VecX::Zero(model.nv));
  const Data::SpatialInertia& robot = rd.composite[0];  // about O, in I
  const Vec3 d = target.p_ICm - p_IO;
  const Mat3 I_O = robot.I_O + target.R_IT * model.target.I_Cm_T * target.R_IT.transpose() +
                   pointShift(model.target.mass, d);
  const double mass = robot.mass + model.target.mass;
  const Vec3 c = (robot.h + model.target.mass * d) / mass;  // system centre of mass relative to O
  const Mat3 I_com = I_O - pointShift(mass, c);
  const Mat3& R_IB = rd.R_IL[0];
  return R_IB.transpose() * I_com * R_IB;
}

Vec6 targetRelativeTwist(const ClosedChainModel& model, const ClosedChainData& data, const ConstVectorRef& q,
                         const ConstVectorRef& u) {
  const Data& rd = data.robot;
  const FreeBodyState target = targetState(model, q, u);
  const Vec3 w_B = rd.R_IL[0] * u.segment<3>(3);
  const Vec3 v_B_at_target = u.head<3>() + w_B.cross(target.p_ICm - rd.p_IL[0]);
  Vec6 twist;
  twist.head<3>() = target.v_ICm - v_B_at_target;
  twist.tail<3>() = target.R_IT * target.w_IT_T - w_B;
  return twist;
}

DetumbleCommand cooperativeDetumble(const ClosedChainModel& model, ClosedChainData& data, const ConstVectorRef& q,
                                    const ConstVectorRef& u, const Vec3& rpy_setpoint, const DetumbleGains& gains,
                                    const DetumbleLimits& limits) {
  const Model& robot = model.robot;
  Data& rd = data.robot;
  massMatrix(robot, rd, q.head(robot.nq));
  const Mat3 I_lock = lockedInertia(model, data, q);
  nonlinearEffects(robot, rd, q.head(robot.nq), u.head(robot.nv));
  const FreeBodyState target = targetState(model, q, u);

  DetumbleCommand command;
  command.Q = VecX::Zero(model.nv);

  // 1. The target's wrench.
  const Vec6 relative = targetRelativeTwist(model, data, q, u);
  const Mat3 I_I = target.R_IT * model.target.I_Cm_T * target.R_IT.transpose();
  const Vec3 w_T = target.R_IT * target.w_IT_T;
  Vec6 acceleration;  // commanded relative acceleration of the target, at Cm, in I
  acceleration.head<3>() = -gains.k_linear * relative.head<3>();
  acceleration.tail<3>() = -gains.k_angular * relative.tail<3>();
  Vec6 W;
  W.head<3>() = model.target.mass * acceleration.head<3>();
  W.tail<3>() = I_I * acceleration.tail<3>() + w_T.cross(I_I * w_T);
  command.target_wrench = W;

  // 2. Distribution with the grasp matrix, plus the chosen squeeze.
  const int grasps = static_cast<int>(model.welds.size());
  std::vector<Vec3> points;
  for (const GraspWeld& weld : model.welds) points.push_back(toolPose(robot, rd, weld.arm).translation());
  VecX f = VecX::Zero(6 * grasps);
  if (grasps > 0) {
    const MatX G = graspMatrix(points, target.p_ICm);
    VecX squeeze = VecX::Zero(6 * grasps);
    for (int i = 0; i < grasps; ++i) {
      const Vec3 inward = target.p_ICm - points[i];
      if (inward.norm() > 0.0) squeeze.segment<3>(6 * i) = gains.squeeze_force * inward.normalized();
    }
    const Eigen::Matrix<double, 6, 6> GGT = G * G.transpose();
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> solve(GGT);
    f = G.transpose() * solve.solve(W);
    f += squeeze - G.transpose() * solve.solve(G * squeeze);
  }

  // 3. Joint torques.
  VecX tau = rd.Q_N.tail(robot.nj);
  for (int i = 0; i < grasps; ++i) {
    const Arm& arm = robot.arms[model.welds[i].arm];
    const int n = static_cast<int>(arm.bodies.size());
    const MatX J = toolJacobian(robot, rd, model.welds[i].arm).middleCols(6 + arm.first_joint, n);
    // Self-motion damping in the dynamically consistent null space of the
    // tool Jacobian: N^T = 1 - J^T Jbar^T with Jbar = M_a^-1 J^T Lambda_a,
    // Lambda_a = (J M_a^-1 J^T)^-1, M_a the arm's joint-space inertia. A
    // torque N^T tau_0 accelerates the self-motion and exerts no wrench at
    // the tool (Jbar^T N^T = 0). The kinematic projector 1 - J^+ J does
    // not have that property: on the welded arms its damping torque
    // reached the target as a wrench ten times the commanded W (28 N m
    // against 2 N m right after a 10 deg/s capture) and set the slow,
    // posture-dependent detumble of the first sweep.
    const MatX M_arm = rd.M.block(6 + arm.first_joint, 6 + arm.first_joint, n, n);
    const Eigen::LDLT<MatX> arm_inertia(M_arm);
    const MatX Minv_JT = arm_inertia.solve(J.transpose());
    const Eigen::CompleteOrthogonalDecomposition<MatX> tool_inertia_inverse(J * Minv_JT);
    const MatX Lambda_arm = tool_inertia_inverse.pseudoInverse();
    const MatX Jbar = Minv_JT * Lambda_arm;
    // The tool's share of the target's commanded relative acceleration
    // (rigid transport to the grasp point, velocity products left to Q_N):
    // the arm's own operational-space inertia needs Lambda_a a_i on top of
    // f_i. Without it the arms' 25 kg links (about 300 kg m^2 reflected at
    // the target against its 133) soaked up two thirds of the wrench and
    // the detumble ran at ~0.15 1/s instead of k_w = 0.5 1/s.
    const Vec3 lever = points[i] - target.p_ICm;
    Vec6 a_tool;
    a_tool.tail<3>() = acceleration.tail<3>();
    a_tool.head<3>() = acceleration.head<3>() + acceleration.tail<3>().cross(lever);
    tau.segment(arm.first_joint, n) += J.transpose() * (f.segment<6>(6 * i) + Lambda_arm * a_tool);
    const MatX null_projector_T = MatX::Identity(n, n) - J.transpose() * Jbar.transpose();
    tau.segment(arm.first_joint, n) -=
        null_projector_T * (gains.self_motion_damping * u.segment(6 + arm.first_joint, n));
  }

  // 4. The base: the paper's law with the locked captured system's inertia.
  const Vec3 rpy = rollPitchYawFromRotation(rd.R_IL[0]);
  Vec3 e;
  for (int k = 0; k < 3; ++k) e[k] = wrappedAngleDifference(rpy_setpoint[k], rpy[k]);
  const Mat3 E = angularVelocityFromAngleRates(rpy);
  const Vec3 e_dot = -angleRatesFromAngularVelocity(rpy) * u.segment<3>(3);
  const Vec3 s = e_dot + gains.K.cwiseProduct(e);
  const Mat3 Mc = E.transpose() * I_lock * E;
  const Vec3 Tc = Mc * (gains.K.cwiseProduct(e_dot) + gains.Lambda.cwiseProduct(s));
  Vec3 T_B = E.transpose().fullPivLu().solve(Tc);
  command.attitude_error = e;

  // 5. Saturation by common factors.
  if (limits.joint_torque > 0.0 && robot.nj > 0) {
    const double peak = tau.cwiseAbs().maxCoeff();
    if (peak > limits.joint_torque) command.joint_scale = limits.joint_torque / peak;
  }
  for (int k = 0; k < 3; ++k)
    if (limits.base_torque[k] > 0.0 && std::abs(T_B[k]) > limits.base_torque[k])
      command.base_scale = std::min(command.base_scale, limits.base_torque[k] / std::abs(T_B[k]));
  tau *= command.joint_scale;
  T_B *= command.base_scale;
  command.grasp_wrenches = command.joint_scale * f;
  command.Q.segment<3>(3) = T_B;
  command.Q.segment(6, robot.nj) = tau;
  return command;
}

}  // namespace srw
