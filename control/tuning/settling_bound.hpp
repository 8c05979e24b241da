#pragma once
/// @file
/// How fast the torque limits let the manoeuvre settle: per control
/// coordinate, the time to supply the generalised momentum the manoeuvre
/// needs, for a rest-to-rest set-point manoeuvre. (time_optimal.hpp
/// transcribes the coupled minimum-time problem; README.md discusses both.)
///
/// The argument. In Mc Theta_dd = Tc with a constant Mc, take row i: the
/// generalised momentum p_i = (Mc Theta_dot)_i changes only through the
/// generalised force of its own coordinate, p_i_dot = Tc_i. Integrating twice
/// over [0, T] from rest,
///
///   D_i := (Mc Delta_Theta)_i = integral_0^T (T - t) Tc_i(t) dt,
///
/// and the largest right-hand side under |Tc_i| <= Tc_i,max with the
/// coordinate at rest at T (integral of Tc_i = 0) is Tc_i,max T^2 / 4
/// (bang-bang, switching at T/2). Hence T >= 2 sqrt(|D_i| / Tc_i,max). The
/// other actuators cannot help: their torques reach coordinate i's
/// acceleration through the off-diagonal terms of Mc^-1 (instantaneously far
/// more than its own torque: for the base pitch of the reference robot the
/// 21 joints' reactions give 20 times the acceleration of the 100 N m base
/// torque), but they cannot change p_i; all the coupling contributes is the
/// fixed term sum_j!=i Mc_ij Delta_Theta_j, set by where the other
/// coordinates start and end. For the same reason the "decoupled" inertia
/// 1/(Mc^-1)_ii (the inertia a lone torque sees when the other coordinates
/// are free) gives no bound: the other coordinates are driven too.
///
/// The matrix is the zero-linear-momentum one (ControlModelKind::
/// ZeroLinearMomentum, base translation eliminated), whatever the
/// controller uses: the plant has no force on the base, so this is the
/// inertia its actuators move (the paper's Mc, translation locked, would
/// overstate it). Mc changes along the way: D_i is taken as the line integral
/// of row i along the straight path from the initial to the target
/// coordinates, D_i = integral Mc_i,:(Theta) dTheta (`samples` points,
/// trapezoidal rule).
///
/// What it is. For the base attitude, row i is the angular momentum balance
/// dL/dt = R_IB T_B of the plant (joint torques are internal; small attitude
/// angles), exact: a bound for every manoeuvre whose path has this D (the
/// tracking law's does, within a few percent: tests check the balance and
/// the path's D on full-plant runs with `pathIntegral`). A manoeuvre that
/// loops the arms can change the attitude at zero momentum (free-floating
/// nonholonomy), so not for every conceivable one. For a joint it is an
/// estimate, not a bound: a joint is not a cyclic coordinate (its momentum
/// also changes by 1/2 Theta_dot^T (dMc/dTheta_i) Theta_dot, which the
/// control model neglects) and D depends on the path; a time-optimal
/// manoeuvre of a small test robot beats its shoulder's figure by 13 %.
///
/// Settling to a band b rather than to the target: the coordinates need only
/// reach the band, and may enter it moving and stop inside. The distance is
/// reduced by D_b,i = sum_j |Mc_ij| b (any end point in the band), and the
/// final momentum may be up to sqrt(2 Tc_i,max 2 D_b,i) (stopped within the
/// band's width): the time is the double integrator's minimum time over
/// |D_i| - D_b,i ending at that momentum. Generalised force bound: joints
/// their own limit; attitude angles Tc_att = E^T T_B, so Tc_i,max =
/// sum_k |E_ki| T_B,k,max (largest over the path).
#include <string>
#include <vector>

#include "control/simulation.hpp"
#include "core/model.hpp"

namespace srw {

struct AxisSettlingBound {
  std::string name;           ///< control coordinate
  double distance = 0.0;      ///< |Delta_Theta_i| [rad]
  double momentum_distance = 0.0;  ///< D_i [kg m^2 rad] (joint units: N m s^2)
  double effective_inertia = 0.0;  ///< D_i / Delta_Theta_i [kg m^2] (NaN when Delta_Theta_i = 0)
  double force_limit = 0.0;   ///< Tc_i,max [N m]
  double time = 0.0;          ///< lower bound [s]
};

struct SettlingBound {
  bool available = false;
  std::string reason;  ///< why not (trajectory reference, not at rest)
  std::vector<AxisSettlingBound> axes;
  double time = 0.0;       ///< max over all axes, the joints' estimates included [s]
  int limiting_axis = -1;
  double base_time = 0.0;  ///< max over the base axes: the angular momentum bound [s]
};

/// The per-axis bound for a scenario's set-point manoeuvre from its initial
/// state (at rest) to the set-point, with the scenario's torque limits and
/// settling band.
SettlingBound perAxisSettlingBound(const Model& model, const Scenario& scenario, int samples = 64);

/// D = integral of Mc(Theta) dTheta along a polyline of control coordinates
/// (trapezoidal rule), size 3 + nj.
VecX pathIntegral(const Model& model, ControlModelKind kind, const std::vector<VecX>& path);

/// The double integrator's minimum time [s] to cover `distance` from rest
/// with |force| <= force_limit (unit mass), ending with momentum at most
/// `final_momentum` (0: at rest): 2 sqrt(distance / force_limit) at rest.
double doubleIntegratorTime(double distance, double force_limit, double final_momentum = 0.0);

}  // namespace srw
