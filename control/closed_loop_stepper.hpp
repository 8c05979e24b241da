#pragma once
/// @file
/// One control period of the closed loop, as a stepper: the plant's state,
/// the controller (tracking law, command shaping, actuator limits) and the
/// sensor/actuator model, advanced instant by instant. simulate()
/// (simulation.hpp) is a loop over it with a RunMonitor (run_monitor.hpp)
/// watching; a caller that needs its own loop (a phase that waits for an
/// event, a campaign) composes the same two pieces.
///
/// One period, at t_k = k * interval():
///  control(k): read Theta, Theta_dot from the plant (plus the sensor noise),
///    recompute Mc every model-update interval, evaluate the law at t_k, map
///    Tc to actuator torques [T_B; tau] (T_B = E^-T Tc_att), apply the torque
///    and rate limits, then the actuator model (delay, scale) gives the torque
///    the plant receives;
///  advance(): integrate the plant over [t_k, t_k+1) with that torque held
///    (zero-order hold; RK4 sub-steps or one restarted Dormand-Prince run).
/// With a continuous law (period 0) control() still gives the bookkeeping
/// instant, and the law is also evaluated inside every right-hand side.
///
/// State: the full plant's is y = [q; u; J] with J = integral of R_IB T_B dt
/// (the external angular impulse, frame I); the control model's is
/// [Theta; Theta_dot]. Units SI, angles in rad.
#include <memory>
#include <string>

#include "control/simulation.hpp"

namespace srw {

/// How the plant's integration over one control interval ended.
struct AdvanceOutcome {
  RunStatus status = RunStatus::Completed;  ///< Completed: the plant reached t_k+1 with a finite state
  std::string message;                      ///< why not, with the time
};

class ClosedLoopStepper {
 public:
  /// Validates the scenario against the model (ScenarioError naming the
  /// setting) and puts the plant in its initial state. Model and scenario
  /// must outlive the stepper. One stepper per run: it is not thread-safe,
  /// two steppers on one Model are.
  ClosedLoopStepper(const Model& model, const Scenario& scenario);
  ~ClosedLoopStepper();
  ClosedLoopStepper(const ClosedLoopStepper&) = delete;
  ClosedLoopStepper& operator=(const ClosedLoopStepper&) = delete;

  /// With command shaping: builds the rest-to-rest command from the measured
  /// Theta(0) (a no-op otherwise). Call once, before the first control().
  /// Throws AttitudeSingularity when Theta(0) has no control coordinates.
  void start();
  /// The controller at instant k (t_k = k * interval()): measurement, model
  /// update when due, law, limits, actuator model. Throws AttitudeSingularity
  /// when the attitude reaches the Euler-angle singularity.
  void control(long k);
  /// The plant from t_k to t_k+1 under the torques of the last control();
  /// divergence and integrator failure are statuses (AttitudeSingularity, in
  /// a continuous law's right-hand side, is thrown).
  AdvanceOutcome advance();

  // The run's timing, fixed by the scenario.
  double interval() const;  ///< [s] between control instants (period, or the bookkeeping interval with period 0)
  long steps() const;       ///< control intervals in the duration: instants 0 .. steps()
  long outputEvery() const; ///< history sampling, in control intervals
  double time() const;      ///< t_k of the last control() [s]

  // At the last control instant (valid until the next control()/advance()).
  const VecX& theta() const;         ///< true control coordinates Theta (rpy of R_IB [rad], joints [rad])
  const VecX& thetaDot() const;      ///< true Theta_dot
  const VecX& reference() const;     ///< Theta_d the law tracks (the shaped command when shaping)
  /// The scenario's objective (set-point or trajectory; the set-point when
  /// shaping) minus the true Theta, attitude wrapped to (-pi, pi] [rad].
  const VecX& error() const;
  const VecX& commandedTorque() const;  ///< [T_B (B) [N m]; tau [N m]] the law asks for
  const VecX& appliedTorque() const;    ///< ... after the torque and rate limits (what the controller sends)
  double lyapunovValue() const;         ///< V = 1/2 s^T K s of the law
  const MatX& controlMassMatrix() const; ///< Mc in use (frozen between model updates)

  // The plant.
  bool fullPlant() const;
  const VecX& plantState() const;  ///< y as described above
  ConstVectorRef q() const;        ///< full plant: the robot's configuration
  ConstVectorRef u() const;        ///< full plant: the robot's speeds
  Vec3 angularImpulse() const;     ///< full plant: J [N m s], frame I

  /// The shaped command's duration [s] and its feed-forward's peak share of
  /// the torque limits (NaN when shaping is off).
  double commandDuration() const;
  double commandPeakTorqueFraction() const;

  // Work done so far.
  long rhsEvaluations() const;
  long integratorSteps() const;
  long rejectedSteps() const;  ///< Dormand-Prince only
  long controlUpdates() const;
  long modelUpdates() const;

 private:
  class Loop;
  std::unique_ptr<Loop> loop_;
};

}  // namespace srw
