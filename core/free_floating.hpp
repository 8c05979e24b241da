#pragma once
/// @file
/// The free-floating robot as a first-order system for the integrators:
/// the state y = [q (nq); u (nv)] (orderings: model.hpp) and
///   y_dot = [configurationRate(q, u); forwardDynamics(q, u, Q)].
#include "core/integrators.hpp"
#include "core/model.hpp"

namespace srw {

/// y = [q; u] from its parts.
VecX stackState(const ConstVectorRef& q, const ConstVectorRef& u);

/// State derivative under the generalised force Q (model.hpp: [F_I, T_B, tau]).
void stateDerivative(const Model& model, Data& data, const ConstVectorRef& y, const ConstVectorRef& Q,
                     Eigen::Ref<VecX> y_dot);

/// Puts the base quaternion of y back on the unit sphere.
void projectState(const Model& model, VecX& y);

/// Right-hand side for the integrators with Q held by reference (a
/// zero-order hold: change Q between integration calls). The model, data
/// and Q must outlive the returned function.
OdeRightHandSide freeFloatingRightHandSide(const Model& model, Data& data, const VecX& Q);

/// Projection hook for the integrators (normalises the quaternion).
StateProjection freeFloatingProjection(const Model& model);

}  // namespace srw
