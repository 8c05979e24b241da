#include "control/closed_loop_stepper.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <deque>
#include <optional>
#include <random>

#include "control/control_coordinates.hpp"
#include "core/dynamics.hpp"
#include "core/free_floating.hpp"
#include "core/kinematics.hpp"

namespace srw {
namespace {

// Counts of steps stay far inside `long` (validateScenario refuses more
// than kMaxControlIntervals): lround of 1e19 would be undefined, and the
// run silently one step long.
long roundedRatio(double value, double unit) {
  const double ratio = value / unit;
  if (!(ratio < 9e15)) throw std::invalid_argument("step count " + std::to_string(ratio) + " overflows");
  return std::max(1L, std::lround(ratio));
}

}  // namespace

// Everything one run works on: the plant state y, the controller and the
// sensor/actuator model; one per run (thread-safe use).
class ClosedLoopStepper::Loop {
 public:
  Loop(const Model& model, const Scenario& scenario)
      : model_(model),
        scenario_(scenario),
        data_(model),
        feedforward_data_(model),
        n_(3 + model.nj),
        full_(scenario.simulation.plant == PlantKind::FullNonlinear),
        continuous_(scenario.controller.period == 0.0) {
    theta_.resize(n_);
    theta_dot_.resize(n_);
    error_ = VecX::Zero(n_);
    commanded_ = VecX::Zero(n_);
    applied_ = VecX::Zero(n_);
    previous_applied_ = VecX::Zero(n_);
    Tc_applied_ = VecX::Zero(n_);
    Q_ = VecX::Zero(model.nv);
    q_scratch_ = neutralConfiguration(model);
    u_scratch_ = VecX::Zero(model.nv);
    feedforward_ = VecX::Zero(n_);
    const SensorActuatorModel& errors = scenario.controller.sensor_actuator;
    imperfect_ = errors.enabled();
    noise_.seed(errors.noise_seed);
    torque_scale_ = errors.torque_scale.size() == n_ ? errors.torque_scale : VecX::Ones(n_);
    delayed_.assign(static_cast<std::size_t>(std::max(0, errors.delay_periods)), VecX::Zero(n_));
    plant_torque_ = VecX::Zero(n_);
    interval_ = controlInterval(scenario);
    steps_ = roundedRatio(scenario.simulation.duration, interval_);
    update_every_ = roundedRatio(scenario.controller.model_update_interval, interval_);
    output_every_ = roundedRatio(scenario.simulation.output_interval, interval_);
    rk4_ = scenario.simulation.integrator == IntegratorKind::RungeKutta4;
    substeps_ = rk4_ ? roundedRatio(interval_, scenario.simulation.step) : 0;
    h_ = rk4_ ? interval_ / static_cast<double>(substeps_) : 0.0;
    adaptive_ = scenario.simulation.adaptive;
    y_ = initialState();
    f_ = rightHandSide();
    project_ = projection();
  }
  Loop(const Loop&) = delete;
  Loop& operator=(const Loop&) = delete;  // f_ and project_ hold `this`

  // Initial plant state: full = [q; u; J = 0], control model = [Theta; Theta_dot].
  VecX initialState() const {
    const RobotState& initial = scenario_.initial_state;
    if (full_) {
      VecX y = VecX::Zero(model_.nq + model_.nv + 3);
      y.head(model_.nq) = initial.q;
      y.segment(model_.nq, model_.nv) = initial.u;
      normalizeConfiguration(model_, y.head(model_.nq));
      return y;
    }
    VecX y(2 * n_);
    VecX theta(n_), theta_dot(n_);
    controlState(model_, initial.q, initial.u, theta, theta_dot);
    y << theta, theta_dot;
    return y;
  }

  void measure(const VecX& y) {
    if (full_) {
      controlState(model_, y.head(model_.nq), y.segment(model_.nq, model_.nv), theta_, theta_dot_);
    } else {
      theta_ = y.head(n_);
      theta_dot_ = y.tail(n_);
      // The control coordinates are the plant's own here: the singularity of
      // E still ends the run, as on the real plant.
      angleRatesFromAngularVelocity(theta_.head<3>());
    }
    sensed_theta_ = theta_;
    sensed_theta_dot_ = theta_dot_;
    const SensorActuatorModel& errors = scenario_.controller.sensor_actuator;
    if (errors.angle_noise > 0.0 || errors.rate_noise > 0.0) {
      // One draw per coordinate and instant, angles then rates, in a fixed
      // order: the sequence depends on the seed alone.
      for (int i = 0; i < n_; ++i) sensed_theta_[i] += errors.angle_noise * gaussian_(noise_);
      for (int i = 0; i < n_; ++i) sensed_theta_dot_[i] += errors.rate_noise * gaussian_(noise_);
    }
  }

  // Mc from the measured state (call after measure()).
  void updateModel(const VecX& y) {
    if (full_) {
      srw::controlMassMatrix(model_, data_, y.head(model_.nq), scenario_.controller.model_kind, Mc_);
    } else {
      plantStateFromControlState(model_, theta_, theta_dot_, Vec3::Zero(), Vec3::Zero(), q_scratch_, u_scratch_);
      srw::controlMassMatrix(model_, data_, q_scratch_, scenario_.controller.model_kind, Mc_);
      Mc_factor_.compute(Mc_);
    }
    if (!scenario_.controller.attitude_control) {
      // The law sees only the joints, with their inertia under a torque-free base.
      const int nj = model_.nj;
      law_matrix_.setZero(n_, n_);
      law_matrix_.bottomRightCorner(nj, nj) = eliminateLeadingCoordinates(Mc_, 3);
    }
    ++model_updates_;
  }

  // The law at the measured state, time t; the applied torque moves from
  // previous_applied_ at most by the rate bound over dt (dt = 0: none).
  void command(double t, double dt) {
    scenario_.reference.evaluate(t, reference_, reference_scratch_);
    if (shaped_) {
      objective_ = reference_.position;
      shaped_->evaluate(t, reference_);
    }
    reference_position_ = reference_.position;
    const bool inverse_dynamics = scenario_.controller.feedforward == FeedForward::InverseDynamics;
    if (inverse_dynamics) inverseDynamicsFeedForward();
    if (scenario_.controller.attitude_control) {
      evaluateTrackingLaw(scenario_.controller.gains, Mc_, sensed_theta_, sensed_theta_dot_, reference_, law_);
      if (inverse_dynamics) law_.Tc += feedforward_ - Mc_ * reference_.acceleration;
      error_ = law_.error;
      if (shaped_) {
        // Reported from the set-point: the manoeuvre is done when Theta is
        // there, not when it follows the command.
        for (int i = 0; i < 3; ++i) error_[i] = wrappedAngleDifference(objective_[i], theta_[i]);
        error_.tail(model_.nj) = objective_.tail(model_.nj) - theta_.tail(model_.nj);
      }
    } else {
      // Attitude errors hidden from the law (it cannot act on them), reported.
      for (int i = 0; i < 3; ++i) error_[i] = wrappedAngleDifference(reference_.position[i], theta_[i]);
      reference_.position.head<3>() = sensed_theta_.head<3>();
      reference_.rate.head<3>() = sensed_theta_dot_.head<3>();
      evaluateTrackingLaw(scenario_.controller.gains, law_matrix_, sensed_theta_, sensed_theta_dot_, reference_, law_);
      if (inverse_dynamics) law_.Tc += feedforward_ - law_matrix_ * reference_.acceleration;
      error_.tail(model_.nj) = law_.error.tail(model_.nj);
      law_.Tc.head<3>().setZero();
    }
    if (imperfect_) {
      // Reported errors are the true ones (the law saw the noisy ones).
      const VecX& goal = shaped_ ? objective_ : reference_position_;
      for (int i = 0; i < 3; ++i) error_[i] = wrappedAngleDifference(goal[i], theta_[i]);
      error_.tail(model_.nj) = goal.tail(model_.nj) - theta_.tail(model_.nj);
    }
    const Vec3 rpy = sensed_theta_.head<3>();  // the controller's own attitude estimate maps Tc to T_B
    actuatorTorquesFromControlTorque(rpy, law_.Tc, commanded_);
    const ActuatorLimits& limits = scenario_.controller.limits;
    if (dt > 0.0) {
      applyActuatorLimits(limits, commanded_, previous_applied_, dt, applied_);
    } else {
      for (int i = 0; i < n_; ++i) applied_[i] = std::clamp(commanded_[i], -limits.torque[i], limits.torque[i]);
    }
    plant_torque_ = applied_;
    if (imperfect_) {
      if (!delayed_.empty()) {
        delayed_.push_back(applied_);
        plant_torque_ = delayed_.front();
        delayed_.pop_front();
      }
      plant_torque_.array() *= torque_scale_.array();
    }
    // The control-model plant is driven in control coordinates at its true attitude.
    controlTorqueFromActuatorTorques(theta_.head<3>(), plant_torque_, Tc_applied_);
    Q_.tail(n_) = plant_torque_;
  }

  // The control torque the reference motion needs on the full plant,
  // Tc_ff = [E^T T_B; tau] at the reference state (zero linear momentum, no
  // force on the base), into feedforward_.
  void inverseDynamicsFeedForward() {
    const int nj = model_.nj;
    const Vec3 rpy = reference_.position.head<3>(), rpy_rate = reference_.rate.head<3>();
    plantStateFromControlState(model_, reference_.position, reference_.rate, Vec3::Zero(), Vec3::Zero(), q_scratch_,
                               u_scratch_);
    const VecX u = zeroLinearMomentumSpeeds(model_, feedforward_data_, q_scratch_, u_scratch_.tail(model_.nv - 3));
    VecX nu_dot(model_.nv - 3);
    nu_dot.head<3>() = angularVelocityFromAngleRates(rpy) * reference_.acceleration.head<3>() +
                       angularVelocityFromAngleRatesDerivative(rpy, rpy_rate) * rpy_rate;
    nu_dot.tail(nj) = reference_.acceleration.tail(nj);
    const VecX torques = zeroBaseForceInverseDynamics(model_, feedforward_data_, q_scratch_, u, nu_dot);
    controlTorqueFromActuatorTorques(rpy, torques, feedforward_);
  }

  OdeRightHandSide rightHandSide() {
    return [this](double t, const VecX& y, VecX& y_dot) {
      ++evaluations_;
      y_dot.resize(y.size());
      if (continuous_) {
        measure(y);
        command(t, 0.0);
      }
      if (full_) {
        const int nx = model_.nq + model_.nv;
        stateDerivative(model_, data_, y.head(nx), Q_, y_dot.head(nx));
        y_dot.tail<3>() = data_.R_IL[0] * plant_torque_.head<3>();  // d/dt J = R_IB T_B
      } else {
        y_dot.head(n_) = y.tail(n_);
        y_dot.tail(n_) = Mc_factor_.solve(Tc_applied_);
      }
    };
  }

  StateProjection projection() {
    if (!full_) return nullptr;
    return [this](VecX& y) { normalizeConfiguration(model_, y.head(model_.nq)); };
  }

  const Model& model_;
  const Scenario& scenario_;
  Data data_;
  Data feedforward_data_;  // the inverse dynamics of the reference
  const int n_;
  const bool full_, continuous_;
  MatX Mc_, law_matrix_;
  Eigen::LLT<MatX> Mc_factor_;
  TrackingReference reference_, reference_scratch_;
  TrackingLawOutput law_;
  std::optional<ShapedCommand> shaped_;  // the command the law tracks, when shaping is on
  VecX objective_;           // the set-point (set only when shaping)
  VecX reference_position_;  // Theta_d
  VecX error_;  // as reported: the law's e = Theta_d - Theta, or from the set-point (shaping), or with a free attitude
  VecX theta_, theta_dot_, commanded_, applied_, previous_applied_, Tc_applied_, Q_;
  VecX q_scratch_, u_scratch_;
  // The sensor and actuator model (SensorActuatorModel).
  bool imperfect_ = false;
  VecX sensed_theta_, sensed_theta_dot_;  // what the law reads
  std::mt19937_64 noise_;
  std::normal_distribution<double> gaussian_;
  VecX torque_scale_;
  std::deque<VecX> delayed_;  // torques computed, not yet at the plant (oldest first)
  VecX plant_torque_;         // what the plant receives over this interval
  VecX feedforward_;  // Tc_ff (FeedForward::InverseDynamics)
  // Timing, fixed by the scenario.
  double interval_ = 0.0, h_ = 0.0;  // control interval; RK4 step
  long steps_ = 0, update_every_ = 1, output_every_ = 1, substeps_ = 0;
  bool rk4_ = true;
  // The plant's state and its integration.
  VecX y_;
  long k_ = 0;
  double t_ = 0.0;
  OdeRightHandSide f_;
  StateProjection project_;
  RungeKutta4 runge_kutta_;
  AdaptiveOptions adaptive_;  // the initial step carries over from one interval to the next
  long evaluations_ = 0, model_updates_ = 0, integrator_steps_ = 0, rejected_steps_ = 0, control_updates_ = 0;
};


ClosedLoopStepper::ClosedLoopStepper(const Model& model, const Scenario& scenario) {
  validateScenario(model, scenario);
  loop_ = std::make_unique<Loop>(model, scenario);
}

ClosedLoopStepper::~ClosedLoopStepper() = default;

void ClosedLoopStepper::start() {
  Loop& loop = *loop_;
  if (!loop.scenario_.controller.shaping.enabled) return;
  loop.measure(loop.y_);
  TrackingReference target, scratch;
  loop.scenario_.reference.evaluate(0.0, target, scratch);
  loop.shaped_ = ShapedCommand::build(loop.model_, loop.data_, loop.scenario_.controller.model_kind, loop.theta_,
                                      target.position, loop.scenario_.controller.limits,
                                      loop.scenario_.controller.shaping);
}

void ClosedLoopStepper::control(long k) {
  Loop& loop = *loop_;
  loop.k_ = k;
  loop.t_ = static_cast<double>(k) * loop.interval_;
  loop.measure(loop.y_);
  if (k % loop.update_every_ == 0) loop.updateModel(loop.y_);
  loop.command(loop.t_, loop.continuous_ ? 0.0 : loop.interval_);
  ++loop.control_updates_;
}

AdvanceOutcome ClosedLoopStepper::advance() {
  // A state that blows up inside a step reaches core as a NaN quaternion or
  // an indefinite mass matrix, which throw: that is divergence, a status.
  Loop& loop = *loop_;
  const double t = loop.t_;
  AdvanceOutcome outcome;
  try {
    loop.previous_applied_ = loop.applied_;
    if (loop.rk4_) {
      for (long s = 0; s < loop.substeps_; ++s)
        loop.runge_kutta_.step(loop.f_, t + s * loop.h_, loop.y_, loop.h_, loop.project_);
      loop.integrator_steps_ += loop.substeps_;
    } else {
      DormandPrince dormand_prince(loop.adaptive_);
      const AdaptiveResult r = dormand_prince.integrate(loop.f_, t, t + loop.interval_, loop.y_, loop.project_);
      loop.integrator_steps_ += r.accepted_steps;
      loop.rejected_steps_ += r.rejected_steps;
      if (r.status != AdaptiveResult::Status::Success) {
        outcome.status = RunStatus::IntegratorFailed;
        const char* why = r.status == AdaptiveResult::Status::StepTooSmall ? "step too small" : "too many steps";
        outcome.message = "Dormand-Prince failed at t = " + std::to_string(t) + " s (" + why + ")";
        return outcome;
      }
      loop.adaptive_.initial_step = r.last_step;
    }
  } catch (const AttitudeSingularity&) {
    throw;
  } catch (const std::exception& error) {
    outcome.status = RunStatus::Diverged;
    outcome.message = "the state became non-finite during the step after t = " + std::to_string(t) + " s (" +
                      error.what() + ")";
    return outcome;
  }
  if (!loop.y_.allFinite()) {
    outcome.status = RunStatus::Diverged;
    outcome.message = "the state became non-finite after t = " + std::to_string(t) + " s";
  }
  return outcome;
}

double ClosedLoopStepper::interval() const { return loop_->interval_; }
long ClosedLoopStepper::steps() const { return loop_->steps_; }
long ClosedLoopStepper::outputEvery() const { return loop_->output_every_; }
double ClosedLoopStepper::time() const { return loop_->t_; }
const VecX& ClosedLoopStepper::theta() const { return loop_->theta_; }
const VecX& ClosedLoopStepper::thetaDot() const { return loop_->theta_dot_; }
const VecX& ClosedLoopStepper::reference() const { return loop_->reference_position_; }
const VecX& ClosedLoopStepper::error() const { return loop_->error_; }
const VecX& ClosedLoopStepper::commandedTorque() const { return loop_->commanded_; }
const VecX& ClosedLoopStepper::appliedTorque() const { return loop_->applied_; }
double ClosedLoopStepper::lyapunovValue() const { return loop_->law_.V; }
const MatX& ClosedLoopStepper::controlMassMatrix() const { return loop_->Mc_; }
bool ClosedLoopStepper::fullPlant() const { return loop_->full_; }
const VecX& ClosedLoopStepper::plantState() const { return loop_->y_; }
ConstVectorRef ClosedLoopStepper::q() const { return loop_->y_.head(loop_->model_.nq); }
ConstVectorRef ClosedLoopStepper::u() const { return loop_->y_.segment(loop_->model_.nq, loop_->model_.nv); }
Vec3 ClosedLoopStepper::angularImpulse() const { return loop_->y_.tail<3>(); }
double ClosedLoopStepper::commandDuration() const { return loop_->shaped_ ? loop_->shaped_->duration() : kNotANumber; }
double ClosedLoopStepper::commandPeakTorqueFraction() const {
  return loop_->shaped_ ? loop_->shaped_->peakTorqueFraction() : kNotANumber;
}
long ClosedLoopStepper::rhsEvaluations() const { return loop_->evaluations_; }
long ClosedLoopStepper::integratorSteps() const { return loop_->integrator_steps_; }
long ClosedLoopStepper::rejectedSteps() const { return loop_->rejected_steps_; }
long ClosedLoopStepper::controlUpdates() const { return loop_->control_updates_; }
long ClosedLoopStepper::modelUpdates() const { return loop_->model_updates_; }

}  // namespace srw
