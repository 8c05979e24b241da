#include "core/free_floating.hpp"

#include "core/dynamics.hpp"
#include "core/kinematics.hpp"

#include <Eigen/Cholesky>
#include <stdexcept>

namespace srw {

VecX stackState(const ConstVectorRef& q, const ConstVectorRef& u) {
  VecX y(q.size() + u.size());
  y << q, u;
  return y;
}

void stateDerivative(const Model& model, Data& data, const ConstVectorRef& y, const ConstVectorRef& Q,
                     Eigen::Ref<VecX> y_dot) {
  const auto q = y.head(model.nq);
  const auto u = y.tail(model.nv);
  configurationRate(model, q, u, y_dot.head(model.nq));
  y_dot.tail(model.nv) = forwardDynamics(model, data, q, u, Q);
}

void projectState(const Model& model, VecX& y) { normalizeConfiguration(model, y.head(model.nq)); }

OdeRightHandSide freeFloatingRightHandSide(const Model& model, Data& data, const VecX& Q) {
  return [&model, &data, &Q](double, const VecX& y, VecX& y_dot) {
    y_dot.resize(y.size());
    stateDerivative(model, data, y, Q, y_dot);
  };
}

StateProjection freeFloatingProjection(const Model& model) {
  return [&model](VecX& y) { projectState(model, y); };
}

Vec3 systemCenterOfMass(const Model& model, Data& data, const ConstVectorRef& q) {
  forwardKinematics(model, data, q);
  return centerOfMass(model, data);
}

Eigen::Matrix<double, 6, Eigen::Dynamic> baseReactionMap(const Model& model, Data& data, const ConstVectorRef& q) {
  const MatX& M = massMatrix(model, data, q);
  return -M.topLeftCorner<6, 6>().llt().solve(M.topRightCorner(6, model.nj));
}

VecX zeroMomentumSpeeds(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& joint_rates) {
  if (joint_rates.size() != model.nj) throw std::invalid_argument("zeroMomentumSpeeds: joint_rates must have size nj");
  const MatX& M = massMatrix(model, data, q);
  VecX u(model.nv);
  u.tail(model.nj) = joint_rates;
  // One solve against the rates' right-hand side, not the map times them.
  u.head<6>() = -M.topLeftCorner<6, 6>().llt().solve(M.topRightCorner(6, model.nj) * joint_rates);
  return u;
}

VecX zeroLinearMomentumSpeeds(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& nu) {
  if (nu.size() != model.nv - 3) throw std::invalid_argument("zeroLinearMomentumSpeeds: nu must have size nv - 3");
  VecX u = VecX::Zero(model.nv);
  u.tail(model.nv - 3) = nu;
  u.head<3>() = -momentum(model, data, q, u).linear / model.total_mass;
  return u;
}

VecX zeroBaseForceInverseDynamics(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& u,
                                  const ConstVectorRef& nu_dot) {
  if (u.size() != model.nv || nu_dot.size() != model.nv - 3)
    throw std::invalid_argument("zeroBaseForceInverseDynamics: u must have size nv and nu_dot nv - 3");
  VecX u_dot = VecX::Zero(model.nv);
  u_dot.tail(model.nv - 3) = nu_dot;
  // With v_dot = 0 the force rows are M_tr nu_dot + Q_N,t.
  const Vec3 force_at_rest = inverseDynamics(model, data, q, u, u_dot).head<3>();
  u_dot.head<3>() = -force_at_rest / model.total_mass;
  return inverseDynamics(model, data, q, u, u_dot).tail(model.nv - 3);
}

VecX zeroBaseWrenchInverseDynamics(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& u,
                                   const ConstVectorRef& joint_accelerations) {
  if (u.size() != model.nv || joint_accelerations.size() != model.nj)
    throw std::invalid_argument("zeroBaseWrenchInverseDynamics: u must have size nv and joint_accelerations nj");
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> M_bb(massMatrix(model, data, q).topLeftCorner<6, 6>());
  VecX u_dot = VecX::Zero(model.nv);
  u_dot.tail(model.nj) = joint_accelerations;
  // With u_b_dot = 0 the base rows are M_bj q_ddot + Q_N,b.
  const Vec6 wrench_at_rest = inverseDynamics(model, data, q, u, u_dot).head<6>();
  u_dot.head<6>() = -M_bb.solve(wrench_at_rest);
  return inverseDynamics(model, data, q, u, u_dot).tail(model.nj);
}

MatX eliminateLeadingCoordinates(const MatX& S, int eliminated) {
  const int n = static_cast<int>(S.rows());
  if (S.cols() != n || eliminated < 0 || eliminated > n)
    throw std::invalid_argument("eliminateLeadingCoordinates: S must be square with at least `eliminated` rows");
  const int kept = n - eliminated;
  const Eigen::LLT<MatX> S_11(S.topLeftCorner(eliminated, eliminated));
  if (S_11.info() != Eigen::Success)
    throw std::runtime_error("eliminateLeadingCoordinates: the eliminated block is not positive definite");
  MatX reduced = S.bottomRightCorner(kept, kept);
  reduced.noalias() -= S.bottomLeftCorner(kept, eliminated) * S_11.solve(S.topRightCorner(eliminated, kept));
  return 0.5 * (reduced + reduced.transpose());
}

void baseEliminatedInertia(const Model& model, Data& data, const ConstVectorRef& q, BaseElimination eliminated,
                           MatX& inertia) {
  const MatX& M = massMatrix(model, data, q);
  if (eliminated == BaseElimination::Base) {
    inertia = eliminateLeadingCoordinates(M, 6);
    return;
  }
  // M_tt = m 1 exactly (massMatrix writes it so): no factorisation needed.
  const int n = model.nv - 3;
  const Eigen::Matrix<double, 3, Eigen::Dynamic> M_tr = M.topRightCorner(3, n);
  inertia = M.bottomRightCorner(n, n);
  inertia.noalias() -= M_tr.transpose() * M_tr / M(0, 0);
  inertia = (0.5 * (inertia + inertia.transpose())).eval();
}

}  // namespace srw
