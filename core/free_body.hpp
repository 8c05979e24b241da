#pragma once
/// @file
/// A free rigid body in torque-free motion (the capture target before the
/// grasp), and the quantities the momentum bookkeeping needs.
///
/// Frames and state. `T` is the body's own frame (the target frame of the
/// target file); `Cm` its centre of mass, at `p_TCm` in T. The state is
///   p_ICm (m, in I), R_IT, v_ICm (m/s, in I), w_IT_T (rad/s, in T),
/// the same split as the robot base (model.hpp): linear velocity of the
/// centre of mass in I, angular velocity in the body's own axes.
///
/// Torque-free motion. The centre of mass moves uniformly; the angular
/// momentum L_I = R_IT I_T w_T is constant and the kinetic energy too. For
/// an axially symmetric body (two principal moments equal, which includes a
/// cube or a sphere) the motion is the closed-form regular precession
///   R_IT(t) = Rot(L_hat, |L| t / I_t) R_IT(0) Rot(a_T, w_a t (I_t - I_a) / I_t),
/// with a_T the symmetry axis, I_a its moment, I_t the transverse moment and
/// w_a = w . a_T (constant). It is exact to rounding at any t. A body with
/// three distinct moments has the Jacobi elliptic solution, which is not
/// implemented: it is advanced by the splitting of the free rigid body's
/// Hamiltonian into its three axis terms (each an exact rotation about a
/// principal axis; McLachlan 1993, Reich 1994) composed to fourth order
/// (Yoshida) with steps of at most `max_split_step`. That scheme keeps the
/// angular momentum in I exact to rounding and the energy to O(h^4) without
/// drift; the result says which of the two was used.
#include "core/model.hpp"

namespace srw {

/// Mass properties of a free rigid body.
struct FreeBody {
  double mass = 0.0;                ///< [kg]
  Vec3 p_TCm = Vec3::Zero();        ///< centre of mass in T [m]
  Mat3 I_Cm_T = Mat3::Identity();   ///< inertia about the centre of mass, T axes [kg m^2]
};

/// Throws std::invalid_argument unless mass > 0 and the inertia is finite,
/// symmetric and positive definite with the triangle inequalities.
void validateFreeBody(const FreeBody& body);

struct FreeBodyState {
  Vec3 p_ICm = Vec3::Zero();       ///< [m]
  Mat3 R_IT = Mat3::Identity();
  Vec3 v_ICm = Vec3::Zero();       ///< [m/s]
  Vec3 w_IT_T = Vec3::Zero();      ///< [rad/s], T components

  /// Pose of the body frame T in I (origin of T, not the centre of mass).
  Eigen::Isometry3d framePose(const FreeBody& body) const;
};

/// Angular momentum about the centre of mass, in I [kg m^2/s].
Vec3 angularMomentum(const FreeBody& body, const FreeBodyState& state);
/// 1/2 m |v|^2 + 1/2 w . I w [J].
double kineticEnergy(const FreeBody& body, const FreeBodyState& state);

struct FreeMotionResult {
  FreeBodyState state;
  bool exact = true;  ///< closed form (axisymmetric) or the splitting scheme (triaxial)
};

/// Torque-free motion: the state `duration` seconds after `start` (see the
/// file comment for the method). `max_split_step` [s] bounds the splitting
/// step of a triaxial body; it is ignored for an axisymmetric one. Throws
/// std::invalid_argument for a non-finite state or duration < 0.
FreeMotionResult torqueFreeMotion(const FreeBody& body, const FreeBodyState& start, double duration,
                                  double max_split_step = 1e-3);

/// Rotation by the angle |v| about v/|v| (identity for v = 0).
Mat3 rotationFromVector(const Vec3& v);

}  // namespace srw
