#include "core/kinematics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace srw {

void rotateAboutJoint(const Body& body, const Mat3& R_IJ, double angle, Mat3& R_IL, Vec3& axis_I) {
  const double c = std::cos(angle), s = std::sin(angle);
  if (body.axis_coordinate >= 0) {
    // Rotation about a coordinate axis e_a turns only the other two
    // columns: e_i -> c e_i + s e_j, e_j -> -s e_i + c e_j, (a, i, j) cyclic.
    const int a = body.axis_coordinate, i = (a + 1) % 3, j = (a + 2) % 3;
    const double signed_s = body.axis_sign * s;
    R_IL.col(i) = c * R_IJ.col(i) + signed_s * R_IJ.col(j);
    R_IL.col(j) = c * R_IJ.col(j) - signed_s * R_IJ.col(i);
    R_IL.col(a) = R_IJ.col(a);
    axis_I = body.axis_sign * R_IJ.col(a);
  } else {
    // Rodrigues: Rot(a, q) = c 1 + s [a]x + (1 - c) a a^T.
    const Vec3& axis = body.axis_L;
    Mat3 cross;
    cross << 0, -axis.z(), axis.y(), axis.z(), 0, -axis.x(), -axis.y(), axis.x(), 0;
    const Mat3 rotation = c * Mat3::Identity() + s * cross + (1.0 - c) * axis * axis.transpose();
    R_IL.noalias() = R_IJ * rotation;
    axis_I.noalias() = R_IJ * axis;
  }
}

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
    Mat3& R_IL = data.R_IL[k];
    if (k > 0) {
      const int parent = body.parent;
      const double angle = q[7 + body.joint];
      const Mat3 R_IJ = body.R_PJ_is_identity ? data.R_IL[parent] : Mat3(data.R_IL[parent] * body.R_PJ);
      rotateAboutJoint(body, R_IJ, angle, R_IL, data.axis_I[k]);
      data.p_IL[k] = data.p_IL[parent] + data.R_IL[parent] * body.p_PJ;
      data.p_ICm[k] = data.p_IL[k] + R_IL * body.p_LCm;
      const int column = 6 + body.joint;
      data.S.col(column).head<3>() = (data.p_IL[k] - p_IO).cross(data.axis_I[k]);
      data.S.col(column).tail<3>() = data.axis_I[k];
    }
    // Spatial inertia about O: h = m c, I_O = R I_cm R^T + m (|c|^2 1 - c c^T);
    // only the six distinct entries of the symmetric products are formed.
    const Vec3 c = data.p_ICm[k] - p_IO;
    Data::SpatialInertia& inertia = data.inertia[k];
    inertia.mass = body.mass;
    inertia.h = body.mass * c;
    Mat3 RI;
    RI.noalias() = R_IL * body.I_Cm_L;
    const double m = body.mass, cc = c.squaredNorm();
    Mat3& I = inertia.I_O;
    for (int col = 0; col < 3; ++col)
      for (int row = col; row < 3; ++row)
        I(row, col) = RI.row(row).dot(R_IL.row(col)) + m * ((row == col ? cc : 0.0) - c[row] * c[col]);
    I(0, 1) = I(1, 0);
    I(0, 2) = I(2, 0);
    I(1, 2) = I(2, 1);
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

Eigen::Matrix<double, 3, Eigen::Dynamic> pointJacobian(const Model& model, const Data& data, int body,
                                                       const Vec3& p_I) {
  if (body < 0 || body >= static_cast<int>(model.bodies.size()))
    throw std::out_of_range("pointJacobian: no body " + std::to_string(body));
  Eigen::Matrix<double, 3, Eigen::Dynamic> J = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, model.nv);
  const Vec3 r = p_I - data.p_IL[0];
  auto fill = [&](int column) {
    J.col(column) = data.S.col(column).head<3>() + data.S.col(column).tail<3>().cross(r);
  };
  for (int c = 0; c < 6; ++c) fill(c);
  for (int b = body; b > 0; b = model.bodies[b].parent) fill(6 + model.bodies[b].joint);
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
