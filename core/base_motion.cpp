#include "core/base_motion.hpp"

#include <Eigen/Cholesky>
#include <stdexcept>

#include "core/kinematics.hpp"
#include "core/rotation.hpp"

namespace srw {
namespace {

// Inertia of a point mass m at p about the origin: m (|p|^2 1 - p p^T).
Mat3 pointInertia(double m, const Vec3& p) { return m * (p.squaredNorm() * Mat3::Identity() - p * p.transpose()); }

}  // namespace

BaseMotionData::BaseMotionData(const Model& model) {
  std::size_t longest = 0;
  for (const Arm& a : model.arms) {
    ArmSums sums;
    sums.H.setZero(3, static_cast<int>(a.bodies.size()));
    sums.P.setZero(3, static_cast<int>(a.bodies.size()));
    arm.push_back(sums);
    longest = std::max(longest, a.bodies.size());
    for (std::size_t i = 0; i < a.bodies.size(); ++i) {
      const Body& body = model.bodies[a.bodies[i]];
      const int expected_parent = i == 0 ? 0 : a.bodies[i - 1];
      if (body.parent != expected_parent)
        throw std::invalid_argument("BaseMotionData: arm " + a.name + " is not a serial chain from the base");
    }
  }
  C.setZero(3, model.nj);
  A.setZero(3, model.nj);
  G.setZero(3, model.nj);
  R.resize(longest);
  origin.resize(longest);
  axis.resize(longest);
  p_cm.resize(longest);
  inertia.resize(longest);
}

void updateArm(const Model& model, BaseMotionData& data, int arm_index, const ConstVectorRef& joints) {
  const Arm& arm = model.arms[arm_index];
  const int n = static_cast<int>(arm.bodies.size());
  for (int i = 0; i < n; ++i) {
    const Body& body = model.bodies[arm.bodies[i]];
    const Mat3 R_P = i == 0 ? Mat3::Identity() : data.R[i - 1];
    const Vec3 p_P = i == 0 ? Vec3::Zero() : data.origin[i - 1];
    const Mat3 R_J = R_P * body.R_PJ;
    data.R[i] = R_J * Eigen::AngleAxisd(joints[body.joint], body.axis_L).toRotationMatrix();
    data.origin[i] = p_P + R_P * body.p_PJ;
    data.axis[i] = R_J * body.axis_L;
    data.p_cm[i] = data.origin[i] + data.R[i] * body.p_LCm;
    data.inertia[i] = data.R[i] * body.I_Cm_L * data.R[i].transpose();
  }
  // Suffix sums over the bodies outboard of (and including) each joint.
  BaseMotionData::ArmSums& sums = data.arm[arm_index];
  double mass = 0.0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();
  for (int i = n - 1; i >= 0; --i) {
    const Body& body = model.bodies[arm.bodies[i]];
    mass += body.mass;
    first += body.mass * data.p_cm[i];
    second += data.inertia[i] + pointInertia(body.mass, data.p_cm[i]);
    const Vec3& a = data.axis[i];
    const Vec3& o = data.origin[i];
    // A unit rate of joint i moves body k >= i with v_k = a x (p_k - o),
    // w_k = a: sum m p x v + I a = second a - first x (a x o).
    sums.H.col(i) = second * a - first.cross(a.cross(o));
    sums.P.col(i) = a.cross(first - mass * o);
  }
  sums.mass = mass;
  sums.first_moment = first;
  sums.second_moment = second;
}

void combine(const Model& model, BaseMotionData& data) {
  const Body& base = model.bodies[0];
  double mass = base.mass;
  Vec3 first = base.mass * base.p_LCm;
  Mat3 second = base.I_Cm_L + pointInertia(base.mass, base.p_LCm);
  for (const auto& sums : data.arm) {
    mass += sums.mass;
    first += sums.first_moment;
    second += sums.second_moment;
  }
  data.mass = mass;
  data.c_B = first / mass;
  data.I_B = second - pointInertia(mass, data.c_B);
  for (std::size_t a = 0; a < model.arms.size(); ++a) {
    const Arm& arm = model.arms[a];
    const auto& sums = data.arm[a];
    for (std::size_t i = 0; i < arm.bodies.size(); ++i) {
      const int joint = model.bodies[arm.bodies[i]].joint;
      data.C.col(joint) = sums.P.col(i) / mass;
      // About c instead of the base origin: L_c = L_origin - c x P.
      data.A.col(joint) = sums.H.col(i) - data.c_B.cross(sums.P.col(i));
    }
  }
  data.G = data.I_B.llt().solve(data.A);
}

void computeBaseMotion(const Model& model, BaseMotionData& data, const ConstVectorRef& joints) {
  for (std::size_t a = 0; a < model.arms.size(); ++a) updateArm(model, data, static_cast<int>(a), joints);
  combine(model, data);
}

Vec3 freeBaseAngularVelocity(const BaseMotionData& data, const ConstVectorRef& joint_rates) {
  return -(data.G * joint_rates);
}

Vec3 heldBaseAngularMomentum(const BaseMotionData& data, const ConstVectorRef& joint_rates) {
  return data.A * joint_rates;
}

VecX configurationWithCenterOfMass(const Model& model, BaseMotionData& data, const Mat3& R_IB, const Vec3& c_I,
                                   const ConstVectorRef& joints) {
  computeBaseMotion(model, data, joints);
  VecX q(model.nq);
  q.head<3>() = c_I - R_IB * data.c_B;
  q.segment<4>(3) = quaternionFromRotation(R_IB);
  q.tail(model.nj) = joints;
  return q;
}

Vec3 systemCenterOfMass(const Model& model, BaseMotionData& data, const ConstVectorRef& q) {
  computeBaseMotion(model, data, q.tail(model.nj));
  return q.head<3>() + baseRotation(q) * data.c_B;
}

void armChainKinematics(const Model& model, int arm_index, const ConstVectorRef& arm_joints, ArmChainKinematics& out) {
  const Arm& a = model.arms[arm_index];
  const int n = static_cast<int>(a.bodies.size());
  // Fixed-size scratch on the stack: this runs in the grasp search's inner
  // loop, where a heap allocation per call would cost more than the sums.
  constexpr int kLongest = 64;
  if (n > kLongest) throw std::invalid_argument("armChainKinematics: an arm has more than 64 joints");
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  Vec3 origin[kLongest], axis[kLongest], first_moment[kLongest];
  double mass[kLongest];
  for (int i = 0; i < n; ++i) {
    const Body& body = model.bodies[a.bodies[i]];
    const Mat3 R_J = body.R_PJ_is_identity ? R : Mat3(R * body.R_PJ);
    p = p + R * body.p_PJ;
    rotateAboutJoint(body, R_J, arm_joints[i], R, axis[i]);
    origin[i] = p;
    mass[i] = body.mass;
    first_moment[i] = body.mass * (p + R * body.p_LCm);
  }
  out.X_BT.setIdentity();
  out.X_BT.linear() = R;
  out.X_BT.translation() = p + R * a.p_LTool;
  out.J_BT.resize(6, n);
  out.J_S.resize(3, n);
  Vec3 suffix_moment = Vec3::Zero();
  double suffix_mass = 0.0;
  for (int i = n - 1; i >= 0; --i) {
    suffix_moment += first_moment[i];
    suffix_mass += mass[i];
    out.J_BT.col(i).head<3>() = axis[i].cross(out.X_BT.translation() - origin[i]);
    out.J_BT.col(i).tail<3>() = axis[i];
    out.J_S.col(i) = axis[i].cross(suffix_moment - suffix_mass * origin[i]);
  }
  out.S_B = suffix_moment;
}

Vec3 firstMomentWithoutArm(const Model& model, int arm, const ConstVectorRef& joints) {
  const Body& base = model.bodies[0];
  Vec3 S_rest = base.mass * base.p_LCm;
  ArmChainKinematics chain;
  for (std::size_t b = 0; b < model.arms.size(); ++b) {
    if (static_cast<int>(b) == arm) continue;
    const Arm& other = model.arms[b];
    armChainKinematics(model, static_cast<int>(b),
                       joints.segment(other.first_joint, static_cast<Eigen::Index>(other.bodies.size())), chain);
    S_rest += chain.S_B;
  }
  return S_rest;
}

void armToolWithRecoil(const Model& model, int arm, const Mat3& R_IB, const Vec3& c_I, const Vec3& S_rest,
                       const ConstVectorRef& arm_joints, ArmChainKinematics& chain, Eigen::Isometry3d& X_IT,
                       Matrix6X& J_IT) {
  armChainKinematics(model, arm, arm_joints, chain);
  const double m = model.total_mass;
  const Vec3 p_IB = c_I - R_IB * (S_rest + chain.S_B) / m;
  X_IT.setIdentity();
  X_IT.linear() = R_IB * chain.X_BT.linear();
  X_IT.translation() = p_IB + R_IB * chain.X_BT.translation();
  J_IT.resize(6, chain.J_BT.cols());
  J_IT.topRows<3>() = R_IB * (chain.J_BT.topRows<3>() - chain.J_S / m);
  J_IT.bottomRows<3>() = R_IB * chain.J_BT.bottomRows<3>();
}

}  // namespace srw
