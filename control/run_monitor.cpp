#include "control/run_monitor.hpp"

#include <algorithm>
#include <cmath>

#include "control/control_coordinates.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"

namespace srw {
namespace {

// Strict sign changes, and sign changes across a dead band [-d, d].
struct SignCounter {
  int last_strict = 0, last_banded = 0;
  int strict = 0, banded = 0;
  void add(double value, double deadband) {
    const int sign = value > 0.0 ? 1 : (value < 0.0 ? -1 : 0);
    if (sign != 0) {
      if (last_strict != 0 && sign != last_strict) ++strict;
      last_strict = sign;
    }
    const int banded_sign = value > deadband ? 1 : (value < -deadband ? -1 : 0);
    if (banded_sign != 0) {
      if (last_banded != 0 && banded_sign != last_banded) ++banded;
      last_banded = banded_sign;
    }
  }
};

}  // namespace

// The running state of every figure; the summaries are filled as they go
// where a running value is the figure (peaks, integrals, V), the rest in finish().
class RunMonitor::Accumulators {
 public:
  Accumulators(const Model& model, const Scenario& scenario, const ClosedLoopStepper& stepper,
               const RunOptions& options)
      : model_(model),
        scenario_(scenario),
        bookkeeping_(model),
        n_(3 + model.nj),
        steps_(stepper.steps()),
        output_every_(stepper.outputEvery()),
        interval_(stepper.interval()),
        record_history_(options.record_history),
        conservation_checks_(options.conservation_checks),
        last_outside_(n_, -1),
        saturated_intervals_(n_, 0),
        signs_(n_),
        saturated_at_last_instant_(n_, 0) {
    const std::vector<std::string> coordinate_names = controlCoordinateNames(model);
    const std::vector<std::string> actuator_names = actuatorNames(model);
    tracking_.coordinates.resize(n_);
    torques_.actuators.resize(n_);
    for (int i = 0; i < n_; ++i) {
      tracking_.coordinates[i].name = coordinate_names[i];
      torques_.actuators[i].name = actuator_names[i];
      torques_.actuators[i].limit = scenario.controller.limits.torque[i];
    }
  }

  void observe(long k, const ClosedLoopStepper& loop) {
    trackingAndTorques(k, loop);
    lyapunov(k, loop);
    HistorySample sample;
    const bool record = record_history_ && (k % output_every_ == 0 || k == steps_);
    momentumAndEnergy(k, loop, record, sample);
    if (record) {
      sample.time = loop.time();
      sample.theta = loop.theta();
      sample.theta_dot = loop.thetaDot();
      sample.reference = loop.reference();
      sample.error = loop.error();
      sample.commanded = loop.commandedTorque();
      sample.applied = loop.appliedTorque();
      sample.V = loop.lyapunovValue();
      history_.push_back(std::move(sample));
    }
  }

  void finish(RunStatus status, long last_instant, SimulationResult& result) {
    const bool completed = status == RunStatus::Completed;
    // The intervals run so far (at least one, so that a run that stopped at
    // t = 0 gives fractions, not NaN).
    const long completed_intervals = std::max(1L, std::min(last_instant, steps_));
    // A run that ends at instant k < steps (a stop on request, a divergence)
    // never ran interval k: its saturation, counted when observed, is not
    // one of the completed intervals'.
    if (last_observed_instant_ == last_instant && last_instant < steps_) {
      for (int i = 0; i < n_; ++i) saturated_intervals_[i] -= saturated_at_last_instant_[i] ? 1 : 0;
      if (saturated_) --any_saturated_intervals_;
    }
    tracking_.max_final_error = 0.0;
    tracking_.settling_time = 0.0;
    for (int i = 0; i < n_; ++i) {
      CoordinateSummary& c = tracking_.coordinates[i];
      double& max_final = i < 3 ? tracking_.max_final_attitude_error : tracking_.max_final_joint_error;
      max_final = std::max(max_final, c.final_error);
      const bool settled = completed && last_outside_[i] < steps_;
      c.settling_time = settled ? static_cast<double>(last_outside_[i] + 1) * interval_ : kNotANumber;
      // A free base's attitude is not a control objective: it is reported only.
      if (controlled(i)) {
        tracking_.max_final_error = std::max(tracking_.max_final_error, c.final_error);
        tracking_.settling_time = settled && !std::isnan(tracking_.settling_time)
                                      ? std::max(tracking_.settling_time, c.settling_time)
                                      : kNotANumber;
      }
      ActuatorSummary& a = torques_.actuators[i];
      a.saturated_fraction =
          static_cast<double>(saturated_intervals_[i]) / static_cast<double>(completed_intervals);
      a.sign_changes = signs_[i].banded;
      a.sign_changes_raw = signs_[i].strict;
      torques_.sign_changes += a.sign_changes;
      if (a.peak_applied > a.limit) torques_.limits_respected = false;
    }
    tracking_.precision_time = completed && last_outside_precision_ < steps_
                                   ? static_cast<double>(last_outside_precision_ + 1) * interval_
                                   : kNotANumber;
    tracking_.converged = completed && tracking_.max_final_error < scenario_.analysis.precision;
    torques_.saturated_fraction =
        static_cast<double>(any_saturated_intervals_) / static_cast<double>(completed_intervals);
    lyapunov_.final_value = previous_V_;
    result.tracking = std::move(tracking_);
    result.torques = std::move(torques_);
    result.lyapunov = lyapunov_;
    result.momentum = momentum_;
    result.history = std::move(history_);
  }

 private:
  bool controlled(int i) const { return scenario_.controller.attitude_control || i >= 3; }

  void trackingAndTorques(long k, const ClosedLoopStepper& loop) {
    const AnalysisSettings& analysis = scenario_.analysis;
    const VecX& e = loop.error();
    const VecX& commanded = loop.commandedTorque();
    const VecX& applied = loop.appliedTorque();
    saturated_ = false;
    error_sum_ = 0.0;
    for (int i = 0; i < n_; ++i) {
      const double magnitude = std::abs(e[i]);
      CoordinateSummary& c = tracking_.coordinates[i];
      if (k == 0) c.initial_error = magnitude;
      c.peak_error = std::max(c.peak_error, magnitude);
      c.final_error = magnitude;
      if (magnitude > analysis.settling_band) last_outside_[i] = k;
      if (controlled(i)) {
        if (magnitude > analysis.precision) last_outside_precision_ = k;
        error_sum_ += magnitude;
      }
      ActuatorSummary& a = torques_.actuators[i];
      a.peak_commanded = std::max(a.peak_commanded, std::abs(commanded[i]));
      a.peak_applied = std::max(a.peak_applied, std::abs(applied[i]));
      const bool this_saturated = std::abs(commanded[i]) > a.limit;
      if (k < steps_ && this_saturated) ++saturated_intervals_[i];
      saturated_at_last_instant_[i] = this_saturated;
      saturated_ = saturated_ || this_saturated;
      signs_[i].add(applied[i], analysis.sign_change_deadband);
    }
    if (k < steps_ && saturated_) ++any_saturated_intervals_;
    last_observed_instant_ = k;
  }

  // V and the error integrals compare this instant with the previous one.
  void lyapunov(long k, const ClosedLoopStepper& loop) {
    const double V = loop.lyapunovValue();
    const double t = loop.time();
    if (k > 0) {
      tracking_.error_integral += 0.5 * (error_sum_ + previous_error_sum_) * interval_;
      tracking_.time_weighted_error_integral +=
          0.5 * (t * error_sum_ + (t - interval_) * previous_error_sum_) * interval_;
      const double increase = V - previous_V_;
      ++lyapunov_.steps;
      if (increase > 0.0) {
        ++lyapunov_.increasing_steps;
        if (!previous_saturated_) ++lyapunov_.increasing_unsaturated_steps;
        lyapunov_.max_increase = std::max(lyapunov_.max_increase, increase);
        if (previous_V_ > 0.0)
          lyapunov_.max_relative_increase = std::max(lyapunov_.max_relative_increase, increase / previous_V_);
      }
    } else {
      lyapunov_.initial_value = V;
    }
    previous_V_ = V;
    previous_error_sum_ = error_sum_;
    previous_saturated_ = saturated_;
  }

  void momentumAndEnergy(long k, const ClosedLoopStepper& loop, bool record, HistorySample& sample) {
    const bool full = loop.fullPlant();
    if (full && conservation_checks_) {
      const ConstVectorRef q = loop.q();
      const ConstVectorRef u = loop.u();
      const Momentum h_now = momentum(model_, bookkeeping_, q, u);
      const Vec3 J = loop.angularImpulse();
      if (k == 0) {
        P0_ = h_now.linear;
        L0_ = h_now.angular_about_com;
        momentum_.linear_initial = P0_;
        momentum_.angular_initial = L0_;
        momentum_.linear_drift = 0.0;
        momentum_.angular_balance_drift = 0.0;
      }
      momentum_.linear_drift = std::max(momentum_.linear_drift, (h_now.linear - P0_).norm());
      momentum_.angular_balance_drift =
          std::max(momentum_.angular_balance_drift, (h_now.angular_about_com - L0_ - J).norm());
      momentum_.angular_final = h_now.angular_about_com;
      if (record) {
        sample.linear_momentum = h_now.linear;
        sample.angular_momentum = h_now.angular_about_com;
        sample.angular_impulse = J;
        sample.base_position = q.head<3>();
        sample.kinetic_energy = kineticEnergy(model_, bookkeeping_, q, u);
      }
    } else if (record && !full) {
      sample.kinetic_energy = 0.5 * loop.thetaDot().dot(loop.controlMassMatrix() * loop.thetaDot());
    } else if (record) {
      sample.kinetic_energy = kNotANumber;  // full plant, bookkeeping off
      sample.base_position = loop.plantState().head<3>();
    }
  }

  const Model& model_;
  const Scenario& scenario_;
  Data bookkeeping_;
  const int n_;
  const long steps_, output_every_;
  const double interval_;
  const bool record_history_, conservation_checks_;

  TrackingSummary tracking_;
  TorqueSummary torques_;
  LyapunovSummary lyapunov_;
  MomentumSummary momentum_;
  std::vector<HistorySample> history_;

  std::vector<long> last_outside_;    // last instant outside the settling band, per coordinate
  long last_outside_precision_ = -1;  // ... any controlled coordinate above the precision
  std::vector<long> saturated_intervals_;
  std::vector<SignCounter> signs_;
  long any_saturated_intervals_ = 0;
  std::vector<char> saturated_at_last_instant_;  ///< per actuator, at the last observed instant
  long last_observed_instant_ = -1;
  bool saturated_ = false, previous_saturated_ = false;
  double error_sum_ = 0.0, previous_error_sum_ = 0.0, previous_V_ = 0.0;
  Vec3 P0_ = Vec3::Zero(), L0_ = Vec3::Zero();
};

RunMonitor::RunMonitor(const Model& model, const Scenario& scenario, const ClosedLoopStepper& stepper,
                       const RunOptions& options)
    : accumulators_(std::make_unique<Accumulators>(model, scenario, stepper, options)) {}

RunMonitor::~RunMonitor() = default;

void RunMonitor::observe(long k, const ClosedLoopStepper& stepper) { accumulators_->observe(k, stepper); }

void RunMonitor::finish(RunStatus status, long last_instant, SimulationResult& result) {
  accumulators_->finish(status, last_instant, result);
}

}  // namespace srw
