#include "control/control_model.hpp"

#include <Eigen/Cholesky>

#include "control/control_coordinates.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/rotation.hpp"

namespace srw {

void controlMassMatrix(const Model& model, Data& data, const ConstVectorRef& q, ControlModelKind kind, MatX& Mc) {
  const int n = 3 + model.nj;
  const MatX& M = massMatrix(model, data, q);
  Mc = M.bottomRightCorner(n, n);
  if (kind == ControlModelKind::ZeroLinearMomentum) {
    const Mat3 M_tt = M.topLeftCorner<3, 3>();
    const Eigen::Matrix<double, 3, Eigen::Dynamic> M_tr = M.topRightCorner(3, n);
    Mc.noalias() -= M_tr.transpose() * Eigen::LLT<Mat3>(M_tt).solve(M_tr);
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
