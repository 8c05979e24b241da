#include "core/kinematics.hpp"

#include <stdexcept>

namespace srw {

Mat3 baseRotation(const ConstVectorRef& q) {
  const Eigen::Quaterniond quat(q[3], q[4], q[5], q[6]);
  const double norm = quat.norm();
  if (!(norm > 0.0)) throw std::invalid_argument("baseRotation: zero or NaN quaternion");
  return Eigen::Quaterniond(quat.coeffs() / norm).toRotationMatrix();
}

void forwardKinematics(const Model& model, Data& data, const ConstVectorRef& q) {
  const Mat3 R_IB = baseRotation(q);
  const Vec3 p_IO = q.head<3>();  // O: the base centre of mass, now

  data.R_IL[0] = R_IB;
  data.p_IL[0] = p_IO;
  data.p_ICm[0] = p_IO;
  data.S.leftCols<6>().setZero();
  data.S.block<3, 3>(0, 0).setIdentity();
  data.S.block<3, 3>(3, 3) = R_IB;

  const std::size_t n = model.bodies.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Body& body = model.bodies[k];
    if (k > 0) {
      const int parent = body.parent;
      const double angle = q[7 + body.joint];
      const Mat3 R_IJ = body.R_PJ_is_identity ? data.R_IL[parent] : Mat3(data.R_IL[parent] * body.R_PJ);
      data.R_IL[k] = R_IJ * Eigen::AngleAxisd(angle, body.axis_L).toRotationMatrix();
      data.p_IL[k] = data.p_IL[parent] + data.R_IL[parent] * body.p_PJ;
      data.axis_I[k] = R_IJ * body.axis_L;
      data.p_ICm[k] = data.p_IL[k] + data.R_IL[k] * body.p_LCm;
      const int column = 6 + body.joint;
      data.S.col(column).head<3>() = (data.p_IL[k] - p_IO).cross(data.axis_I[k]);
      data.S.col(column).tail<3>() = data.axis_I[k];
    }
    // Spatial inertia about O: h = m c, I_O = R I_cm R^T + m (|c|^2 1 - c c^T).
    const Vec3 c = data.p_ICm[k] - p_IO;
    Data::SpatialInertia& inertia = data.inertia[k];
    inertia.mass = body.mass;
    inertia.h = body.mass * c;
    inertia.I_O.noalias() = data.R_IL[k] * body.I_Cm_L * data.R_IL[k].transpose();
    inertia.I_O += body.mass * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
  }
}

Eigen::Isometry3d toolPose(const Model& model, const Data& data, int arm) {
  const Arm& a = model.arms.at(arm);
  const int last = a.bodies.back();
  Eigen::Isometry3d X_IT = Eigen::Isometry3d::Identity();
  X_IT.linear() = data.R_IL[last];
  X_IT.translation() = data.p_IL[last] + data.R_IL[last] * a.p_LTool;
  return X_IT;
}

MatX toolJacobian(const Model& model, const Data& data, int arm) {
  const Arm& a = model.arms.at(arm);
  const Vec3 p_OT = toolPose(model, data, arm).translation() - data.p_IL[0];
  MatX J = MatX::Zero(6, model.nv);
  auto fill = [&](int column) {
    const auto s = data.S.col(column);
    J.col(column).head<3>() = s.head<3>() + s.tail<3>().cross(p_OT);
    J.col(column).tail<3>() = s.tail<3>();
  };
  for (int c = 0; c < 6; ++c) fill(c);
  for (int body : a.bodies) fill(6 + model.bodies[body].joint);
  return J;
}

Vec3 centerOfMass(const Model& model, const Data& data) {
  Vec3 sum = Vec3::Zero();
  for (std::size_t k = 0; k < model.bodies.size(); ++k) sum += model.bodies[k].mass * data.p_ICm[k];
  return sum / model.total_mass;
}

void configurationRate(const Model& model, const ConstVectorRef& q, const ConstVectorRef& u, Eigen::Ref<VecX> q_dot) {
  q_dot.head<3>() = u.head<3>();
  const double w = q[3], x = q[4], y = q[5], z = q[6];
  const double wx = u[3], wy = u[4], wz = u[5];
  q_dot[3] = 0.5 * (-x * wx - y * wy - z * wz);
  q_dot[4] = 0.5 * (w * wx + y * wz - z * wy);
  q_dot[5] = 0.5 * (w * wy + z * wx - x * wz);
  q_dot[6] = 0.5 * (w * wz + x * wy - y * wx);
  q_dot.tail(model.nj) = u.tail(model.nj);
}

void normalizeConfiguration(const Model&, Eigen::Ref<VecX> q) {
  const double norm = q.segment<4>(3).norm();
  if (!(norm > 0.0)) throw std::invalid_argument("normalizeConfiguration: zero or NaN quaternion");
  q.segment<4>(3) /= norm;
}

VecX neutralConfiguration(const Model& model) {
  VecX q = VecX::Zero(model.nq);
  q[3] = 1.0;
  return q;
}

}  // namespace srw
