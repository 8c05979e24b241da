#include "control/tuning/time_optimal.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <chrono>
#include <cmath>
#include <limits>

#include "control/control_coordinates.hpp"
#include "control/control_model.hpp"
#include "control/tuning/settling_bound.hpp"
#include "core/dynamics.hpp"
#include "core/free_floating.hpp"

namespace srw {
namespace {

using Ipopt::Index;
using Ipopt::Number;
using Clock = std::chrono::steady_clock;

constexpr double kIpoptInfinity = 1e19;  // Ipopt's default nlp_upper_bound_inf
constexpr double kDifferenceStep = 1e-6; // [rad] for the torque map's derivative

const char* applicationStatusName(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return "solve_succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "solved_to_acceptable_level";
    case Ipopt::Infeasible_Problem_Detected: return "infeasible_problem_detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "search_direction_becomes_too_small";
    case Ipopt::Diverging_Iterates: return "diverging_iterates";
    case Ipopt::User_Requested_Stop: return "stopped_at_wall_time_limit";
    case Ipopt::Feasible_Point_Found: return "feasible_point_found";
    case Ipopt::Maximum_Iterations_Exceeded: return "maximum_iterations_exceeded";
    case Ipopt::Restoration_Failed: return "restoration_failed";
    case Ipopt::Error_In_Step_Computation: return "error_in_step_computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "maximum_cpu_time_exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "not_enough_degrees_of_freedom";
    case Ipopt::Invalid_Problem_Definition: return "invalid_problem_definition";
    case Ipopt::Invalid_Option: return "invalid_option";
    case Ipopt::Invalid_Number_Detected: return "invalid_number_detected";
    default: return "ipopt_failure";
  }
}

// The actuator torques [T_B; tau] (size n = 3 + nj) a node needs, from its
// control coordinates X = Theta, rates V and accelerations A.
class ForceMap {
 public:
  ForceMap(const Model& model, TimeOptimalModel kind)
      : model_(model), kind_(kind), data_(model), n_(3 + model.nj), q_(model.nq), u_(model.nv), nu_dot_(n_) {}

  int coordinates() const { return n_; }
  int rows() const { return n_; }

  void evaluate(const ConstVectorRef& X, const ConstVectorRef& V, const ConstVectorRef& A, Eigen::Ref<VecX> out) {
    if (kind_ == TimeOptimalModel::ControlModel) {
      // T = B^-T Mc(Theta) Theta_dd (the velocity terms neglected).
      plantStateFromControlState(model_, X, VecX::Zero(n_), Vec3::Zero(), Vec3::Zero(), q_, u_);
      controlMassMatrix(model_, data_, q_, ControlModelKind::ZeroLinearMomentum, Mc_);
      out.noalias() = Mc_ * A;
      const Mat3 E_inverse_transpose = angleRatesFromAngularVelocity(X.head<3>()).transpose();
      out.head<3>() = (E_inverse_transpose * out.head<3>()).eval();
      return;
    }
    // Exact inverse dynamics of the free-floating plant with no force on the
    // base (core's zeroBaseForceInverseDynamics). Base position and velocity
    // do not enter the forces (Galilean invariance): the base sits at the
    // origin at rest.
    plantStateFromControlState(model_, X, V, Vec3::Zero(), Vec3::Zero(), q_, u_);
    nu_dot_.head<3>() = angularVelocityFromAngleRates(X.head<3>()) * A.head<3>() +
                        angularVelocityFromAngleRatesDerivative(X.head<3>(), V.head<3>()) * V.head<3>();
    nu_dot_.tail(model_.nj) = A.tail(model_.nj);
    out = zeroBaseForceInverseDynamics(model_, data_, q_, u_, nu_dot_);
    residual_force_ = data_.tau.head<3>().norm();  // the last inverse dynamics' base force
  }

  double residualForce() const { return residual_force_; }  ///< |F_I| of the last evaluation [N]

 private:
  const Model& model_;
  const TimeOptimalModel kind_;
  Data data_;
  const int n_;
  VecX q_, u_, nu_dot_;
  MatX Mc_;
  double residual_force_ = 0.0;
};

class TimeOptimalProblem : public Ipopt::TNLP {
 public:
  TimeOptimalProblem(const Model& model, TimeOptimalModel kind, const VecX& start, const VecX& target,
                     const VecX& limits, double band, int nodes, double initial_time, double max_wall_time)
      : map_(model, kind), n_(3 + model.nj), m_(map_.coordinates()), rows_(map_.rows()), N_(nodes), start_(start),
        target_(target), limits_(limits), band_(band), initial_time_(initial_time), max_wall_time_(max_wall_time) {
    force_.assign(2 * N_, VecX::Zero(rows_));
    jacobian_.assign(2 * N_, MatX::Zero(rows_, 3 * m_));
    clock_start_ = Clock::now();
  }

  // Variables: X_0..N, V_0..N, A_0..N-1 (m each), t_f.
  int position(int k, int i) const { return k * m_ + i; }
  int velocity(int k, int i) const { return (N_ + 1) * m_ + k * m_ + i; }
  int acceleration(int k, int i) const { return 2 * (N_ + 1) * m_ + k * m_ + i; }
  int finalTime() const { return 2 * (N_ + 1) * m_ + N_ * m_; }
  int variables() const { return finalTime() + 1; }
  // Constraints: position and velocity steps (N m each), then the forces of
  // interval k at its start (side 0) and end (side 1): rows_ each.
  int forceRow(int side, int k, int i) const { return 2 * N_ * m_ + (side * N_ + k) * rows_ + i; }
  int constraints() const { return 2 * N_ * m_ + 2 * N_ * rows_; }

  // Row scale: actuator torques relative to their limits.
  double scale(int i) const { return std::isfinite(limits_[i]) && limits_[i] > 0.0 ? limits_[i] : 1.0; }
  double limit(int i) const { return limits_[i]; }
  int actuators() const { return n_; }
  int nodes() const { return N_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = variables();
    m = constraints();
    nnz_jac_g = N_ * m_ * 5 + N_ * m_ * 4 + 2 * N_ * rows_ * 3 * m_;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    for (Index j = 0; j < n; ++j) {
      x_l[j] = -kIpoptInfinity;
      x_u[j] = kIpoptInfinity;
    }
    for (int k = 0; k <= N_; ++k) {  // keep clear of the roll-pitch-yaw singularity
      x_l[position(k, 1)] = -1.3;
      x_u[position(k, 1)] = 1.3;
    }
    for (int i = 0; i < m_; ++i) {
      x_l[position(0, i)] = x_u[position(0, i)] = start_[i];
      x_l[velocity(0, i)] = x_u[velocity(0, i)] = 0.0;
    }
    for (int i = 0; i < n_; ++i) {
      x_l[velocity(N_, i)] = x_u[velocity(N_, i)] = 0.0;
      x_l[position(N_, i)] = target_[i] - band_;
      x_u[position(N_, i)] = target_[i] + band_;
    }
    x_l[finalTime()] = 1e-3;
    x_u[finalTime()] = 1e4;
    for (Index r = 0; r < 2 * N_ * m_; ++r) g_l[r] = g_u[r] = 0.0;
    for (int side = 0; side < 2; ++side)
      for (int k = 0; k < N_; ++k)
        for (int i = 0; i < rows_; ++i) {
          const Index r = forceRow(side, k, i);
          const bool bounded = std::isfinite(limits_[i]);
          g_l[r] = bounded ? -limits_[i] / scale(i) : -kIpoptInfinity;
          g_u[r] = bounded ? limits_[i] / scale(i) : kIpoptInfinity;
        }
    return true;
  }

  // Straight line, bang-bang in every control coordinate (exactly
  // rest-to-rest for an even N; the dynamics hold, the torque limits need not).
  bool get_starting_point(Index, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    if (!init_x) return false;
    const double T = initial_time_, h = T / N_;
    VecX delta = VecX::Zero(m_);
    delta.head(n_) = target_.head(n_) - start_.head(n_);
    VecX X = start_, V = VecX::Zero(m_);
    for (int k = 0; k <= N_; ++k) {
      for (int i = 0; i < m_; ++i) {
        x[position(k, i)] = X[i];
        x[velocity(k, i)] = V[i];
      }
      if (k == N_) break;
      const VecX a = (2 * k < N_ ? 4.0 : -4.0) * delta / (T * T);
      for (int i = 0; i < m_; ++i) x[acceleration(k, i)] = a[i];
      X += h * V + 0.5 * h * h * a;
      V += h * a;
    }
    x[finalTime()] = T;
    return true;
  }

  // new_x is true only for the first evaluation of any function at a new
  // point: every eval_* must drop the cached forces then.
  bool eval_f(Index, const Number* x, bool new_x, Number& value) override {
    if (new_x) forces_valid_ = jacobian_valid_ = false;
    value = x[finalTime()];
    return true;
  }

  bool eval_grad_f(Index n, const Number*, bool new_x, Number* grad) override {
    if (new_x) forces_valid_ = jacobian_valid_ = false;
    for (Index j = 0; j < n; ++j) grad[j] = 0.0;
    grad[finalTime()] = 1.0;
    return true;
  }

  bool eval_g(Index, const Number* x, bool new_x, Index, Number* g) override {
    if (new_x) forces_valid_ = jacobian_valid_ = false;
    updateForces(x);
    const double T = x[finalTime()], h = T / N_;
    for (int k = 0; k < N_; ++k)
      for (int i = 0; i < m_; ++i) {
        g[k * m_ + i] =
            x[position(k + 1, i)] - x[position(k, i)] - h * x[velocity(k, i)] - 0.5 * h * h * x[acceleration(k, i)];
        g[N_ * m_ + k * m_ + i] = x[velocity(k + 1, i)] - x[velocity(k, i)] - h * x[acceleration(k, i)];
      }
    for (int side = 0; side < 2; ++side)
      for (int k = 0; k < N_; ++k)
        for (int i = 0; i < rows_; ++i) g[forceRow(side, k, i)] = force_[side * N_ + k][i] / scale(i);
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool new_x, Index, Index, Index* row, Index* column, Number* values) override {
    Index e = 0;
    if (!values) {
      for (int k = 0; k < N_; ++k)
        for (int i = 0; i < m_; ++i)
          for (int c : {position(k + 1, i), position(k, i), velocity(k, i), acceleration(k, i), finalTime()}) {
            row[e] = k * m_ + i;
            column[e++] = c;
          }
      for (int k = 0; k < N_; ++k)
        for (int i = 0; i < m_; ++i)
          for (int c : {velocity(k + 1, i), velocity(k, i), acceleration(k, i), finalTime()}) {
            row[e] = N_ * m_ + k * m_ + i;
            column[e++] = c;
          }
      for (int side = 0; side < 2; ++side)
        for (int k = 0; k < N_; ++k)
          for (int i = 0; i < rows_; ++i)
            for (int j = 0; j < 3 * m_; ++j) {
              row[e] = forceRow(side, k, i);
              column[e++] = inputIndex(side, k, j);
            }
      return true;
    }
    if (new_x) forces_valid_ = jacobian_valid_ = false;
    updateJacobian(x);
    const double T = x[finalTime()], h = T / N_;
    for (int k = 0; k < N_; ++k)
      for (int i = 0; i < m_; ++i) {
        values[e++] = 1.0;
        values[e++] = -1.0;
        values[e++] = -h;
        values[e++] = -0.5 * h * h;
        values[e++] = -x[velocity(k, i)] / N_ - T * x[acceleration(k, i)] / (double(N_) * N_);
      }
    for (int k = 0; k < N_; ++k)
      for (int i = 0; i < m_; ++i) {
        values[e++] = 1.0;
        values[e++] = -1.0;
        values[e++] = -h;
        values[e++] = -x[acceleration(k, i)] / N_;
      }
    for (int side = 0; side < 2; ++side)
      for (int k = 0; k < N_; ++k) {
        const MatX& J = jacobian_[side * N_ + k];
        for (int i = 0; i < rows_; ++i)
          for (int j = 0; j < 3 * m_; ++j) values[e++] = J(i, j) / scale(i);
      }
    return true;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index iteration, Number, Number, Number, Number, Number, Number,
                             Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iteration;
    return std::chrono::duration<double>(Clock::now() - clock_start_).count() < max_wall_time_;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index m,
                         const Number* g, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    solution_.assign(x, x + n);
    constraint_values_.assign(g, g + m);
  }

  const std::vector<double>& solution() const { return solution_; }
  const std::vector<double>& constraintValues() const { return constraint_values_; }
  int iterations() const { return iterations_; }

 private:
  // Interval k's forces at side 0 use (X_k, V_k, A_k), at side 1 (X_k+1,
  // V_k+1, A_k); input j of the 3 m: X, then V, then A.
  int inputIndex(int side, int k, int j) const {
    if (j < m_) return position(k + side, j);
    if (j < 2 * m_) return velocity(k + side, j - m_);
    return acceleration(k, j - 2 * m_);
  }

  void inputs(const Number* x, int side, int k, VecX& input) const {
    input.resize(3 * m_);
    for (int j = 0; j < 3 * m_; ++j) input[j] = x[inputIndex(side, k, j)];
  }

  void evaluate(const VecX& input, Eigen::Ref<VecX> out) {
    map_.evaluate(input.head(m_), input.segment(m_, m_), input.tail(m_), out);
  }

  void updateForces(const Number* x) {
    if (forces_valid_) return;
    VecX input;
    for (int side = 0; side < 2; ++side)
      for (int k = 0; k < N_; ++k) {
        inputs(x, side, k, input);
        evaluate(input, force_[side * N_ + k]);
      }
    forces_valid_ = true;
  }

  void updateJacobian(const Number* x) {
    if (jacobian_valid_) return;
    updateForces(x);
    VecX input, shifted(rows_);
    for (int side = 0; side < 2; ++side)
      for (int k = 0; k < N_; ++k) {
        inputs(x, side, k, input);
        const VecX& base = force_[side * N_ + k];
        for (int j = 0; j < 3 * m_; ++j) {
          const double saved = input[j];
          const double step = kDifferenceStep * std::max(1.0, std::abs(saved));
          input[j] = saved + step;
          evaluate(input, shifted);
          input[j] = saved;
          jacobian_[side * N_ + k].col(j) = (shifted - base) / step;
        }
      }
    jacobian_valid_ = true;
  }

  ForceMap map_;
  const int n_, m_, rows_, N_;
  const VecX start_, target_, limits_;
  const double band_, initial_time_, max_wall_time_;
  std::vector<VecX> force_;
  std::vector<MatX> jacobian_;
  bool forces_valid_ = false, jacobian_valid_ = false;
  Clock::time_point clock_start_;
  int iterations_ = 0;
  std::vector<double> solution_, constraint_values_;
};

}  // namespace

TimeOptimalResult timeOptimalManeuver(const Model& model, const Scenario& scenario, const TimeOptimalOptions& options) {
  TimeOptimalResult result;
  const Clock::time_point start = Clock::now();
  if (scenario.reference.isTrajectory()) {
    result.status = "not attempted: the reference is a trajectory";
    return result;
  }
  if (scenario.initial_state.u.cwiseAbs().maxCoeff() > 1e-12) {
    result.status = "not attempted: the initial state is not at rest";
    return result;
  }
  const VecX& limits = scenario.controller.limits.torque;
  if (!limits.allFinite()) {
    result.status = "not attempted: an actuator has no torque limit (the minimum time is zero)";
    return result;
  }
  const int n = 3 + model.nj;
  VecX theta0(n);
  controlCoordinates(model, scenario.initial_state.q, theta0);
  TrackingReference reference, scratch;
  scenario.reference.evaluate(0.0, reference, scratch);
  VecX target = reference.position;
  for (int i = 0; i < 3; ++i) target[i] = theta0[i] + wrappedAngleDifference(reference.position[i], theta0[i]);

  double initial_time = options.initial_time;
  if (!(initial_time > 0.0)) {
    const SettlingBound bound = perAxisSettlingBound(model, scenario);
    initial_time = std::max(1.0, 1.3 * bound.time);
    if (!std::isfinite(initial_time)) {
      result.status = "not attempted: the per-axis bound is infinite (a coordinate cannot be moved)";
      return result;
    }
  }
  const int nodes = options.nodes + options.nodes % 2;  // even: the start is exactly rest-to-rest
  const VecX start_point = theta0, target_point = target;
  Ipopt::SmartPtr<TimeOptimalProblem> problem =
      new TimeOptimalProblem(model, options.model, start_point, target_point, limits, scenario.analysis.settling_band,
                             nodes, initial_time, options.max_wall_time);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", options.print ? 5 : 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetNumericValue("tol", options.tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", options.tolerance);
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  if (options.print) app->Options()->SetStringValue("print_timing_statistics", "yes");
  result.attempted = true;
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    result.status = "ipopt failed to initialise";
    return result;
  }
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(problem);
  result.status = applicationStatusName(status);
  result.solved = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  result.iterations = problem->iterations();
  const std::vector<double>& x = problem->solution();
  if (!x.empty()) {
    result.time = x[problem->finalTime()];
    const std::vector<double>& g = problem->constraintValues();
    const int m = n;
    for (int r = 0; r < 2 * nodes * m; ++r) result.dynamics_violation = std::max(result.dynamics_violation, std::abs(g[r]));
    for (int side = 0; side < 2; ++side)
      for (int k = 0; k < nodes; ++k)
        for (int i = 0; i < m; ++i) {
          const double value = g[problem->forceRow(side, k, i)] * problem->scale(i);
          if (problem->limit(i) > 0.0)
            result.torque_violation = std::max(result.torque_violation, std::abs(value) / problem->limit(i) - 1.0);
        }
    result.model = options.model;
    for (int k = 0; k <= nodes; ++k) {
      result.positions.push_back(Eigen::Map<const VecX>(x.data() + problem->position(k, 0), m));
      result.rates.push_back(Eigen::Map<const VecX>(x.data() + problem->velocity(k, 0), m));
      if (k < nodes) result.accelerations.push_back(Eigen::Map<const VecX>(x.data() + problem->acceleration(k, 0), m));
    }
    for (int k = 0; k <= nodes; ++k) {
      result.times.push_back(result.time * k / nodes);
      result.theta.push_back(Eigen::Map<const VecX>(x.data() + problem->position(k, 0), n));
      // Interval k at its start; the last node: the last interval at its end.
      VecX torque(n);
      for (int i = 0; i < n; ++i)
        torque[i] = g[k < nodes ? problem->forceRow(0, k, i) : problem->forceRow(1, nodes - 1, i)] * problem->scale(i);
      result.torque.push_back(torque);
    }
  }
  result.wall_time = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

TimeOptimalCheck checkTimeOptimal(const Model& model, const Scenario& scenario, const TimeOptimalResult& result,
                                  int samples) {
  TimeOptimalCheck check;
  if (result.accelerations.empty()) return check;
  ForceMap map(model, result.model);
  const int n = 3 + model.nj;
  const VecX& limits = scenario.controller.limits.torque;
  const int N = static_cast<int>(result.accelerations.size());
  const double h = result.time / N;
  VecX force(map.rows());
  for (int k = 0; k < N; ++k)
    for (int s = 0; s <= samples; ++s) {
      const double tau = h * s / samples;
      const VecX& A = result.accelerations[k];
      const VecX X = result.positions[k] + tau * result.rates[k] + 0.5 * tau * tau * A;
      const VecX V = result.rates[k] + tau * A;
      map.evaluate(X, V, A, force);
      for (int i = 0; i < n; ++i)
        if (limits[i] > 0.0) check.max_torque_ratio = std::max(check.max_torque_ratio, std::abs(force[i]) / limits[i]);
      check.max_base_force = std::max(check.max_base_force, map.residualForce());
    }
  return check;
}

}  // namespace srw
