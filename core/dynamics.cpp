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
  const auto S_base = data.S.leftCols<6>();
  data.V[0].noalias() = S_base * u.head<6>();
  // The base centre of mass moves through the fixed point O: the spatial
  // acceleration gains -w x v_B (see the file comment of dynamics.hpp).
  data.A[0].head<3>() = data.V[0].head<3>().cross(data.V[0].tail<3>());
  data.A[0].tail<3>().setZero();
  if (u_dot) data.A[0].noalias() += S_base * u_dot->head<6>();

  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) {
      const Body& body = model.bodies[k];
      const int column = 6 + body.joint;
      const auto s = data.S.col(column);
      const double rate = u[column];
      data.V[k] = data.V[body.parent] + s * rate;
      data.A[k] = data.A[body.parent] + crossMotion(data.V[k], s * rate);
      if (u_dot) data.A[k] += s * (*u_dot)[column];
    }
    data.f[k] = apply(data.inertia[k], data.A[k]) +
                crossForce(data.V[k], apply(data.inertia[k], data.V[k]));
  }
  for (std::size_t k = n - 1; k > 0; --k) {
    const Body& body = model.bodies[k];
    out[6 + body.joint] = data.S.col(6 + body.joint).dot(data.f[k]);
    data.f[body.parent] += data.f[k];
  }
  out.head<6>().noalias() = S_base.transpose() * data.f[0];
}

void massMatrixFromKinematics(const Model& model, Data& data) {
  const std::size_t n = model.bodies.size();
  for (std::size_t k = 0; k < n; ++k) data.composite[k] = data.inertia[k];
  for (std::size_t k = n - 1; k > 0; --k) add(data.composite[model.bodies[k].parent], data.composite[k]);

  // Only the structurally non-zero entries are written; the arm-arm blocks
  // stay at the zeros Data's constructor put there.
  MatX& M = data.M;
  for (std::size_t k = 1; k < n; ++k) {
    const int i = 6 + model.bodies[k].joint;
    const Vec6 F = apply(data.composite[k], data.S.col(i));
    M(i, i) = data.S.col(i).dot(F);
    for (int a = model.bodies[k].parent; a != 0; a = model.bodies[a].parent) {
      const int j = 6 + model.bodies[a].joint;
      M(i, j) = M(j, i) = data.S.col(j).dot(F);
    }
    M.block<6, 1>(0, i).noalias() = data.S.leftCols<6>().transpose() * F;
    M.block<1, 6>(i, 0) = M.block<6, 1>(0, i).transpose();
  }
  for (int c = 0; c < 6; ++c) {
    const Vec6 F = apply(data.composite[0], data.S.col(c));
    M.block<6, 1>(0, c).noalias() = data.S.leftCols<6>().transpose() * F;
  }
  // Exact symmetry of the base block (round-off would otherwise differ).
  M.topLeftCorner<6, 6>() = (0.5 * (M.topLeftCorner<6, 6>() + M.topLeftCorner<6, 6>().transpose())).eval();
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
  const int n = model.nv;
  data.U = data.M;  // a plain copy beats copying only the non-zeros
  double* U = data.U.data();
  for (int k = n - 1; k >= 6; --k) {  // the arms' joints, last first
    double* __restrict Uk = U + k * n;
    if (!(Uk[k] > 0.0)) throw std::runtime_error("factorMassMatrix: mass matrix not positive definite");
    const double pivot = std::sqrt(Uk[k]);
    Uk[k] = pivot;
    const double inverse = 1.0 / pivot;
    const int chain = model.dof_chain_start[k];
    for (int r = chain; r < k; ++r) Uk[r] *= inverse;
    Eigen::Map<Vec6>(Uk) *= inverse;
    for (int i = chain; i < k; ++i) {  // ancestors within the arm
      double* __restrict Ui = U + i * n;
      const double factor = Uk[i];
      for (int r = chain; r <= i; ++r) Ui[r] -= factor * Uk[r];
      Eigen::Map<Vec6>(Ui) -= factor * Eigen::Map<const Vec6>(Uk);
    }
  }
  // Every joint's update of the base block is the rank-one term -U_bk U_bk^T;
  // nothing reads the base block before all joints are done, so the updates
  // are summed in one product.
  Eigen::Matrix<double, 6, 6> update = Eigen::Matrix<double, 6, 6>::Zero();
  for (int k = 6; k < n; ++k) {
    const Eigen::Map<const Vec6> U_bk(U + k * n);
    update.noalias() += U_bk * U_bk.transpose();
  }
  data.U.topLeftCorner<6, 6>() -= update;
  for (int k = 5; k >= 0; --k) {  // the base block: dense
    double* __restrict Uk = U + k * n;
    if (!(Uk[k] > 0.0)) throw std::runtime_error("factorMassMatrix: mass matrix not positive definite");
    const double pivot = std::sqrt(Uk[k]);
    Uk[k] = pivot;
    for (int r = 0; r < k; ++r) Uk[r] /= pivot;
    for (int i = 0; i < k; ++i) {
      double* __restrict Ui = U + i * n;
      for (int r = 0; r <= i; ++r) Ui[r] -= Uk[i] * Uk[r];
    }
  }
}

void solveMassMatrix(const Model& model, const Data& data, Eigen::Ref<VecX> b) {
  const int n = model.nv;
  const double* U = data.U.data();
  double* x = b.data();
  for (int k = n - 1; k >= 0; --k) {  // U y = b, from the last index up
    const double* Uk = U + k * n;
    x[k] /= Uk[k];
    const int chain = k >= 6 ? model.dof_chain_start[k] : k;
    for (int r = chain; r < k; ++r) x[r] -= x[k] * Uk[r];
    for (int r = 0; r < std::min(k, 6); ++r) x[r] -= x[k] * Uk[r];
  }
  for (int k = 0; k < n; ++k) {  // U^T x = y, from the first index down
    const double* Uk = U + k * n;
    const int chain = k >= 6 ? model.dof_chain_start[k] : k;
    double sum = 0.0;
    for (int r = chain; r < k; ++r) sum += Uk[r] * x[r];
    for (int r = 0; r < std::min(k, 6); ++r) sum += Uk[r] * x[r];
    x[k] = (x[k] - sum) / Uk[k];
  }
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
