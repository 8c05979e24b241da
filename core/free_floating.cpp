#include "core/free_floating.hpp"

#include "core/dynamics.hpp"
#include "core/kinematics.hpp"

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

}  // namespace srw
