#pragma once
/// @file
/// What a closed-loop run is judged by, accumulated one control instant at a
/// time while a ClosedLoopStepper (closed_loop_stepper.hpp) runs: tracking
/// (initial/peak/final errors, settling, precision, error integrals), torques
/// (peaks, saturation, sign changes), the Lyapunov function V between
/// instants, the momentum bookkeeping of the full plant and the recorded
/// history. It reads the stepper and never changes it, so the same run with
/// or without a monitor is the same run.
///
/// Definitions (t_k = k * interval, N = steps):
/// - settling time of coordinate i: (k_i + 1) * interval with k_i the last
///   instant at which |e_i| > settling band; NaN if k_i = N or the run did not
///   complete. The run's is the max over the controlled coordinates.
/// - precision time: the same with the precision and every controlled
///   coordinate at once.
/// - saturated fraction: the intervals started with |commanded_i| > limit_i,
///   over the intervals run.
/// - sign changes: of the applied torque, strict and across the dead band.
/// - V steps: V_k+1 - V_k over consecutive instants (an increase with no
///   actuator saturated at t_k contradicts the proof on the control model).
/// - momentum (full plant): max_k |P(t_k) - P(0)| and max_k |L(t_k) - L(0) - J(t_k)|,
///   L about the system centre of mass, frame I, J the external angular impulse.
#include <memory>
#include <vector>

#include "control/closed_loop_stepper.hpp"
#include "control/simulation.hpp"

namespace srw {

class RunMonitor {
 public:
  /// `options` chooses the history (record_history) and the momentum
  /// bookkeeping (conservation_checks). The stepper is only read for its
  /// timing here; it and the model must outlive the monitor.
  RunMonitor(const Model& model, const Scenario& scenario, const ClosedLoopStepper& stepper,
             const RunOptions& options);
  ~RunMonitor();
  RunMonitor(const RunMonitor&) = delete;
  RunMonitor& operator=(const RunMonitor&) = delete;

  /// Records control instant k, right after stepper.control(k).
  void observe(long k, const ClosedLoopStepper& stepper);

  /// The summaries of a run that ended with `status` at instant
  /// `last_instant` (the last k reached, observed or where the run failed),
  /// moved into `result` (tracking, torques, lyapunov, momentum, history).
  void finish(RunStatus status, long last_instant, SimulationResult& result);

 private:
  class Accumulators;
  std::unique_ptr<Accumulators> accumulators_;
};

}  // namespace srw
