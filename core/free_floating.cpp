#include "core/free_floating.hpp"

#include "core/dynamics.hpp"
#include "core/kinematics.hpp"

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

}  // namespace srw
