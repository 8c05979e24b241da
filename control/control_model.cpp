#include "control/control_model.hpp"

#include "control/control_coordinates.hpp"
#include "core/dynamics.hpp"
#include "core/free_floating.hpp"
#include "core/kinematics.hpp"
#include "core/rotation.hpp"

namespace srw {

void controlMassMatrix(const Model& model, Data& data, const ConstVectorRef& q, ControlModelKind kind, MatX& Mc) {
  if (kind == ControlModelKind::ZeroLinearMomentum) {
    baseEliminatedInertia(model, data, q, BaseElimination::Translation, Mc);
  } else {
    const int n = 3 + model.nj;
    Mc = massMatrix(model, data, q).bottomRightCorner(n, n);
  }
  const Mat3 E = angularVelocityFromAngleRates(rollPitchYawFromRotation(baseRotation(q)));
  // Mc <- B^T Mc B with B = blockdiag(E, 1).
  Mc.topRows<3>() = (E.transpose() * Mc.topRows<3>()).eval();
  Mc.leftCols<3>() = (Mc.leftCols<3>() * E).eval();
  Mc = (0.5 * (Mc + Mc.transpose())).eval();  // exact symmetry after round-off
}

const char* controlModelName(ControlModelKind kind) {
  return kind == ControlModelKind::Paper ? "paper" : "zero_linear_momentum";
}

}  // namespace srw
