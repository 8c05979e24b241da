#include "core/free_body.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <stdexcept>

namespace srw {

void validateFreeBody(const FreeBody& body) {
  if (!(body.mass > 0.0) || !std::isfinite(body.mass))
    throw std::invalid_argument("FreeBody: mass must be finite and > 0");
  if (!body.p_TCm.allFinite() || !body.I_Cm_T.allFinite())
    throw std::invalid_argument("FreeBody: centre of mass and inertia must be finite");
  const double scale = body.I_Cm_T.cwiseAbs().maxCoeff();
  if (!((body.I_Cm_T - body.I_Cm_T.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * scale))
    throw std::invalid_argument("FreeBody: inertia must be symmetric");
  const Vec3 moments = Eigen::SelfAdjointEigenSolver<Mat3>(body.I_Cm_T).eigenvalues();
  if (!(moments[0] > 0.0))
    throw std::invalid_argument("FreeBody: inertia must be positive definite");
  if (!(moments[0] + moments[1] >= moments[2] * (1.0 - 1e-12)))
    throw std::invalid_argument("FreeBody: principal moments violate the triangle inequality");
}

Eigen::Isometry3d FreeBodyState::framePose(const FreeBody& body) const {
  Eigen::Isometry3d X_IT = Eigen::Isometry3d::Identity();
  X_IT.linear() = R_IT;
  X_IT.translation() = p_ICm - R_IT * body.p_TCm;
  return X_IT;
}

Vec3 angularMomentum(const FreeBody& body, const FreeBodyState& state) {
  return state.R_IT * (body.I_Cm_T * state.w_IT_T);
}

double kineticEnergy(const FreeBody& body, const FreeBodyState& state) {
  return 0.5 * body.mass * state.v_ICm.squaredNorm() + 0.5 * state.w_IT_T.dot(body.I_Cm_T * state.w_IT_T);
}

Mat3 rotationFromVector(const Vec3& v) {
  const double angle = v.norm();
  if (angle == 0.0) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

namespace {

// Rotation about principal axis k by `angle`.
Mat3 axisRotation(int k, double angle) { return Eigen::AngleAxisd(angle, Vec3::Unit(k)).toRotationMatrix(); }

// One Strang step of the axis splitting, in principal axes P: each term
// L_k^2 / (2 I_k) turns the body about e_k at the constant rate L_k / I_k.
void strangStep(const Vec3& moments, Mat3& R_IP, Vec3& L_P, double h) {
  auto flow = [&](int k, double dt) {
    const Mat3 rotation = axisRotation(k, dt * L_P[k] / moments[k]);
    R_IP = R_IP * rotation;
    L_P = rotation.transpose() * L_P;
  };
  flow(0, 0.5 * h);
  flow(1, 0.5 * h);
  flow(2, h);
  flow(1, 0.5 * h);
  flow(0, 0.5 * h);
}

}  // namespace

FreeMotionResult torqueFreeMotion(const FreeBody& body, const FreeBodyState& start, double duration,
                                  double max_split_step) {
  if (!(duration >= 0.0) || !std::isfinite(duration))
    throw std::invalid_argument("torqueFreeMotion: duration must be finite and >= 0");
  if (!start.p_ICm.allFinite() || !start.R_IT.allFinite() || !start.v_ICm.allFinite() ||
      !start.w_IT_T.allFinite())
    throw std::invalid_argument("torqueFreeMotion: state must be finite");
  FreeMotionResult result;
  FreeBodyState& out = result.state;
  out.p_ICm = start.p_ICm + duration * start.v_ICm;
  out.v_ICm = start.v_ICm;

  const Eigen::SelfAdjointEigenSolver<Mat3> eigen(body.I_Cm_T);
  const Vec3 moments = eigen.eigenvalues();  // ascending
  Mat3 R_TP = eigen.eigenvectors();
  if (R_TP.determinant() < 0.0) R_TP.col(2) *= -1.0;
  const double tolerance = 1e-12 * moments[2];
  int axis = -1;  // the symmetry axis in P when the body is axisymmetric
  if (moments[1] - moments[0] <= tolerance) axis = 2;
  else if (moments[2] - moments[1] <= tolerance) axis = 0;

  const Vec3 L_I = angularMomentum(body, start);
  if (axis >= 0) {
    // Regular precession, closed form (file comment).
    const double I_axial = moments[axis];
    const double I_transverse = axis == 2 ? 0.5 * (moments[0] + moments[1]) : 0.5 * (moments[1] + moments[2]);
    const Vec3 a_T = R_TP.col(axis);
    const double w_axial = start.w_IT_T.dot(a_T);
    const double precession = w_axial * (I_transverse - I_axial) / I_transverse;
    out.R_IT = rotationFromVector(L_I * (duration / I_transverse)) * start.R_IT *
               Eigen::AngleAxisd(precession * duration, a_T).toRotationMatrix();
    const Vec3 a_I = out.R_IT * a_T;
    const Vec3 w_I = L_I / I_transverse + precession * a_I;
    out.w_IT_T = out.R_IT.transpose() * w_I;
    result.exact = true;
    return result;
  }

  if (!(max_split_step > 0.0)) throw std::invalid_argument("torqueFreeMotion: max_split_step must be > 0");
  Mat3 R_IP = start.R_IT * R_TP;
  Vec3 L_P = R_IP.transpose() * L_I;
  const long steps = std::max(1L, static_cast<long>(std::ceil(duration / max_split_step)));
  const double h = duration / static_cast<double>(steps);
  const double cube_root = std::cbrt(2.0);
  const double c1 = 1.0 / (2.0 - cube_root), c0 = -cube_root / (2.0 - cube_root);  // Yoshida
  for (long i = 0; i < steps; ++i) {
    strangStep(moments, R_IP, L_P, c1 * h);
    strangStep(moments, R_IP, L_P, c0 * h);
    strangStep(moments, R_IP, L_P, c1 * h);
  }
  // Re-orthonormalise: thousands of products drift by rounding.
  const Eigen::JacobiSVD<Mat3> svd(R_IP, Eigen::ComputeFullU | Eigen::ComputeFullV);
  R_IP = svd.matrixU() * svd.matrixV().transpose();
  out.R_IT = R_IP * R_TP.transpose();
  out.w_IT_T = R_TP * L_P.cwiseQuotient(moments);
  result.exact = false;
  return result;
}

}  // namespace srw
