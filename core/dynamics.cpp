#include "core/dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/kinematics.hpp"

namespace srw {
namespace {

using SpatialInertia = Data::SpatialInertia;

// I V for V = [v; w] about O: [m v + w x h; h x v + I_O w].
inline Vec6 apply(const SpatialInertia& I, const Vec6& V) {
  const auto v = V.head<3>();
  const auto w = V.tail<3>();
  Vec6 out;
  out.head<3>() = I.mass * v + w.cross(I.h);
  out.tail<3>() = I.h.cross(v) + I.I_O * w;
  return out;
}

// Motion cross motion: V x X = [w x x_v + v x x_w; w x x_w].
inline Vec6 crossMotion(const Vec6& V, const Vec6& X) {
  Vec6 out;
  out.head<3>() = V.tail<3>().cross(X.head<3>()) + V.head<3>().cross(X.tail<3>());
  out.tail<3>() = V.tail<3>().cross(X.tail<3>());
  return out;
}

// Motion cross force: V x* F = [w x f; v x f + w x n].
inline Vec6 crossForce(const Vec6& V, const Vec6& F) {
  Vec6 out;
  out.head<3>() = V.tail<3>().cross(F.head<3>());
  out.tail<3>() = V.head<3>().cross(F.head<3>()) + V.tail<3>().cross(F.tail<3>());
  return out;
}

inline void add(SpatialInertia& into, const SpatialInertia& from) {
  into.mass += from.mass;
  into.h += from.h;
  into.I_O += from.I_O;
}

// Newton-Euler recursion on a model whose kinematics are current. With
// u_dot == nullptr the accelerations are zero (the Q_N evaluation).
void newtonEuler(const Model& model, Data& data, const ConstVectorRef& u, const ConstVectorRef* u_dot, VecX& out) {
  const std::size_t n = model.bodies.size();
  const Mat3& R_IB = data.R_IL[0];  // S_base = diag(1, R_IB)
  data.V[0].head<3>() = u.head<3>();
  data.V[0].tail<3>().noalias() = R_IB * u.segment<3>(3);
  // The base centre of mass moves through the fixed point O: the spatial
  // acceleration gains -w x v_B (see the file comment of dynamics.hpp).
  data.A[0].head<3>() = data.V[0].head<3>().cross(data.V[0].tail<3>());
  data.A[0].tail<3>().setZero();
  if (u_dot) {
    data.A[0].head<3>() += u_dot->head<3>();
    data.A[0].tail<3>().noalias() += R_IB * u_dot->segment<3>(3);
  }

  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) {
      const Body& body = model.bodies[k];
      const int column = 6 + body.joint;
      const Vec6 s_rate = data.S.col(column) * u[column];
      data.V[k] = data.V[body.parent] + s_rate;
      data.A[k] = data.A[body.parent] + crossMotion(data.V[k], s_rate);
      if (u_dot) data.A[k] += data.S.col(column) * (*u_dot)[column];
    }
    data.f[k] = apply(data.inertia[k], data.A[k]) +
                crossForce(data.V[k], apply(data.inertia[k], data.V[k]));
  }
  for (std::size_t k = n - 1; k > 0; --k) {
    const Body& body = model.bodies[k];
    out[6 + body.joint] = data.S.col(6 + body.joint).dot(data.f[k]);
    data.f[body.parent] += data.f[k];
  }
  out.head<3>() = data.f[0].head<3>();
  out.segment<3>(3).noalias() = R_IB.transpose() * data.f[0].tail<3>();
}

void massMatrixFromKinematics(const Model& model, Data& data) {
  const std::size_t n = model.bodies.size();
  for (std::size_t k = 0; k < n; ++k) data.composite[k] = data.inertia[k];
  for (std::size_t k = n - 1; k > 0; --k) add(data.composite[model.bodies[k].parent], data.composite[k]);

  // The base speeds' subspace is S_base = diag(1, R_IB): S_base^T F is
  // [F_linear; R_IB^T F_angular], not a dense 6 x 6 product.
  const Mat3& R_IB = data.R_IL[0];
  MatX& M = data.M;
  for (std::size_t k = 1; k < n; ++k) {
    const int i = 6 + model.bodies[k].joint;
    const Vec6 F = apply(data.composite[k], data.S.col(i));
    M(i, i) = data.S.col(i).dot(F);
    for (int a = model.bodies[k].parent; a != 0; a = model.bodies[a].parent) {
      const int j = 6 + model.bodies[a].joint;
      M(i, j) = M(j, i) = data.S.col(j).dot(F);
    }
    M.block<3, 1>(0, i) = F.head<3>();
    M.block<3, 1>(3, i).noalias() = R_IB.transpose() * F.tail<3>();
    M.block<1, 6>(i, 0) = M.block<6, 1>(0, i).transpose();
  }
  // Base block of the whole robot's composite inertia (m, h, I_O):
  //   [[m 1, -[h]x R_IB], [R_IB^T [h]x, R_IB^T I_O R_IB]].
  const SpatialInertia& total = data.composite[0];
  Mat3 h_cross;
  h_cross << 0, -total.h.z(), total.h.y(), total.h.z(), 0, -total.h.x(), -total.h.y(), total.h.x(), 0;
  const Mat3 coupling = -h_cross * R_IB;
  Mat3 rotational;
  rotational.noalias() = R_IB.transpose() * (total.I_O * R_IB);
  M.topLeftCorner<3, 3>() = total.mass * Mat3::Identity();
  M.block<3, 3>(0, 3) = coupling;
  M.block<3, 3>(3, 0) = coupling.transpose();
  M.block<3, 3>(3, 3) = 0.5 * (rotational + rotational.transpose());
}

}  // namespace

const MatX& massMatrix(const Model& model, Data& data, const ConstVectorRef& q) {
  forwardKinematics(model, data, q);
  massMatrixFromKinematics(model, data);
  return data.M;
}

const VecX& nonlinearEffects(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& u) {
  forwardKinematics(model, data, q);
  newtonEuler(model, data, u, nullptr, data.Q_N);
  return data.Q_N;
}

const VecX& inverseDynamics(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& u,
                            const ConstVectorRef& u_dot) {
  forwardKinematics(model, data, q);
  newtonEuler(model, data, u, &u_dot, data.tau);
  return data.tau;
}

// Both routines below touch only the structurally non-zero entries of the
// factor: column k holds rows [chain, k] of its arm and [0, 6) of the base
// (the ancestors of k). Raw column pointers keep the short loops free of
// Eigen's dynamic-segment overhead, which dominated at these lengths.
void factorMassMatrix(const Model& model, Data& data) {
  // Square-root-free (U D U^T): no square roots, and 1 / D is kept so that
  // the solves multiply instead of divide.
  const int n = model.nv;
  data.U = data.M;
  double* U = data.U.data();
  double* D_inverse = data.D_inverse.data();
  for (int k = n - 1; k >= 6; --k) {  // the arms' joints, last first
    double* __restrict Uk = U + k * n;
    if (!(Uk[k] > 0.0)) throw std::runtime_error("factorMassMatrix: mass matrix not positive definite");
    const double inverse = 1.0 / Uk[k];
    D_inverse[k] = inverse;
    const int chain = model.dof_chain_start[k];
    for (int i = chain; i < k; ++i) {  // ancestors within the arm
      double* __restrict Ui = U + i * n;
      const double factor = Uk[i] * inverse;
      for (int r = chain; r <= i; ++r) Ui[r] -= factor * Uk[r];
      Eigen::Map<Vec6>(Ui) -= factor * Eigen::Map<const Vec6>(Uk);
    }
    // Every joint's update of the base block is the rank-one term
    // -U_bk U_bk^T / D_k; nothing reads the base block before all joints are
    // done, so the updates are summed in one pass below.
    for (int r = chain; r < k; ++r) Uk[r] *= inverse;
  }
  Eigen::Matrix<double, 6, 6> update = Eigen::Matrix<double, 6, 6>::Zero();
  for (int k = 6; k < n; ++k) {
    Eigen::Map<Vec6> U_bk(U + k * n);
    update.noalias() += (U_bk * D_inverse[k]) * U_bk.transpose();
    U_bk *= D_inverse[k];
  }
  data.U.topLeftCorner<6, 6>() -= update;
  for (int k = 5; k >= 0; --k) {  // the base block: dense
    double* __restrict Uk = U + k * n;
    if (!(Uk[k] > 0.0)) throw std::runtime_error("factorMassMatrix: mass matrix not positive definite");
    const double inverse = 1.0 / Uk[k];
    D_inverse[k] = inverse;
    for (int i = 0; i < k; ++i) {
      double* __restrict Ui = U + i * n;
      const double factor = Uk[i] * inverse;
      for (int r = 0; r <= i; ++r) Ui[r] -= factor * Uk[r];
    }
    for (int r = 0; r < k; ++r) Uk[r] *= inverse;
  }
}

void solveUnitUpper(const Model& model, const Data& data, Eigen::Ref<VecX> b) {
  const int n = model.nv;
  const double* U = data.U.data();
  double* x = b.data();
  for (int k = n - 1; k >= 6; --k) {  // U y = b (unit diagonal), from the last index up
    const double xk = x[k];
    if (xk == 0.0) continue;  // right-hand sides confined to one arm stay so
    const double* Uk = U + k * n;
    for (int r = model.dof_chain_start[k]; r < k; ++r) x[r] -= xk * Uk[r];
    Eigen::Map<Vec6>(x) -= xk * Eigen::Map<const Vec6>(Uk);
  }
  for (int k = 5; k >= 0; --k)
    for (int r = 0; r < k; ++r) x[r] -= x[k] * U[k * n + r];
}

void solveUnitUpperTransposed(const Model& model, const Data& data, Eigen::Ref<VecX> b) {
  const int n = model.nv;
  const double* U = data.U.data();
  double* x = b.data();
  for (int k = 0; k < 6; ++k)  // U^T x = z, from the first index down
    for (int r = 0; r < k; ++r) x[k] -= U[k * n + r] * x[r];
  for (int k = 6; k < n; ++k) {
    const double* Uk = U + k * n;
    double sum = Eigen::Map<const Vec6>(Uk).dot(Eigen::Map<const Vec6>(x));
    for (int r = model.dof_chain_start[k]; r < k; ++r) sum += Uk[r] * x[r];
    x[k] -= sum;
  }
}

void solveMassMatrix(const Model& model, const Data& data, Eigen::Ref<VecX> b) {
  solveUnitUpper(model, data, b);
  b.array() *= data.D_inverse.array();
  solveUnitUpperTransposed(model, data, b);
}

const VecX& forwardDynamics(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& u,
                            const ConstVectorRef& Q) {
  forwardKinematics(model, data, q);
  massMatrixFromKinematics(model, data);
  newtonEuler(model, data, u, nullptr, data.Q_N);
  factorMassMatrix(model, data);
  data.u_dot = Q - data.Q_N;
  solveMassMatrix(model, data, data.u_dot);
  return data.u_dot;
}

double kineticEnergy(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& u) {
  forwardKinematics(model, data, q);
  double twice = 0.0;
  Vec6 V = data.S.leftCols<6>() * u.head<6>();
  data.V[0] = V;
  for (std::size_t k = 0; k < model.bodies.size(); ++k) {
    if (k > 0) {
      const Body& body = model.bodies[k];
      data.V[k] = data.V[body.parent] + data.S.col(6 + body.joint) * u[6 + body.joint];
    }
    twice += data.V[k].dot(apply(data.inertia[k], data.V[k]));
  }
  return 0.5 * twice;
}

Momentum momentum(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& u) {
  forwardKinematics(model, data, q);
  Vec6 h_O = Vec6::Zero();
  data.V[0] = data.S.leftCols<6>() * u.head<6>();
  for (std::size_t k = 0; k < model.bodies.size(); ++k) {
    if (k > 0) {
      const Body& body = model.bodies[k];
      data.V[k] = data.V[body.parent] + data.S.col(6 + body.joint) * u[6 + body.joint];
    }
    h_O += apply(data.inertia[k], data.V[k]);
  }
  Momentum result;
  result.com = centerOfMass(model, data);
  result.linear = h_O.head<3>();
  result.angular_about_com = h_O.tail<3>() - (result.com - data.p_IL[0]).cross(result.linear);
  return result;
}

}  // namespace srw
