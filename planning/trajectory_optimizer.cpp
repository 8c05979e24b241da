#include "planning/trajectory_optimizer.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

namespace srw {
namespace {

using Ipopt::Index;
using Ipopt::Number;

const char* statusName(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return "solve succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "solved to acceptable level";
    case Ipopt::Infeasible_Problem_Detected: return "infeasible problem detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "search direction becomes too small";
    case Ipopt::Diverging_Iterates: return "diverging iterates";
    case Ipopt::User_Requested_Stop: return "user requested stop";
    case Ipopt::Feasible_Point_Found: return "feasible point found";
    case Ipopt::Maximum_Iterations_Exceeded: return "maximum iterations exceeded";
    case Ipopt::Restoration_Failed: return "restoration failed";
    case Ipopt::Error_In_Step_Computation: return "error in step computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "maximum CPU time exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "not enough degrees of freedom";
    case Ipopt::Invalid_Problem_Definition: return "invalid problem definition";
    case Ipopt::Invalid_Option: return "invalid option";
    case Ipopt::Invalid_Number_Detected: return "invalid number detected";
    default: return "internal error";
  }
}

class Adapter : public Ipopt::TNLP {
 public:
  Adapter(DifferentiableProblem& problem, const VecX& x_lower, const VecX& x_upper, const VecX& g_lower,
          const VecX& g_upper, const VecX& x0, const Deadline& deadline, const StallTest& stall)
      : stall_(stall),
        problem_(problem),
        x_lower_(x_lower),
        x_upper_(x_upper),
        g_lower_(g_lower),
        g_upper_(g_upper),
        x0_(x0),
        deadline_(deadline) {
    for (const auto& columns : problem.rowColumns()) nonzeros_ += static_cast<Index>(columns.size());
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = problem_.variableCount();
    m = problem_.constraintCount();
    nnz_jac_g = nonzeros_;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = x_lower_[i];
      x_u[i] = x_upper_[i];
    }
    for (Index i = 0; i < m; ++i) {
      g_l[i] = g_lower_[i];
      g_u[i] = g_upper_[i];
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    if (init_x)
      for (Index i = 0; i < n; ++i) x[i] = x0_[i];
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    values(n, x);
    obj_value = value_.cost;
    return std::isfinite(obj_value);
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    derivatives(n, x);
    for (Index i = 0; i < n; ++i) grad_f[i] = derivative_.cost_gradient[i];
    return true;
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    values(n, x);
    for (Index i = 0; i < m; ++i) g[i] = value_.g[i];
    return value_.g.allFinite();
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index, Index, Index* iRow, Index* jCol, Number* values) override {
    const auto& structure = problem_.rowColumns();
    if (!values) {
      Index k = 0;
      for (std::size_t r = 0; r < structure.size(); ++r)
        for (int c : structure[r]) {
          iRow[k] = static_cast<Index>(r);
          jCol[k] = c;
          ++k;
        }
      return true;
    }
    derivatives(n, x);
    Index k = 0;
    for (std::size_t r = 0; r < structure.size(); ++r)
      for (int c : structure[r]) values[k++] = derivative_.jacobian(static_cast<int>(r), c);
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    final_x_ = Eigen::Map<const VecX>(x, n);
    final_cost_ = obj_value;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number, Number, Number, Number,
                             Number, Index, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    // The last point evaluated is the iterate Ipopt accepted; only feasible
    // iterates count, so a stretch of infeasible ones is not a stall.
    const bool iterate_feasible =
        value_x_.size() > 0 &&
        maxViolation(value_x_, x_lower_, x_upper_, value_.g, g_lower_, g_upper_) <= feasibility_tolerance_;
    if (iterate_feasible && stall_.stalled(best_feasible_terms_)) {
      stalled_ = true;
      return false;
    }
    return !deadline_.expired();
  }

  VecX final_x_;
  double final_cost_ = 0.0;
  VecX best_feasible_x_;
  double best_feasible_cost_ = std::numeric_limits<double>::infinity();
  VecX best_feasible_terms_;  ///< its cost terms (empty before the first)
  double feasibility_tolerance_ = 0.0;
  int iterations_ = 0;
  StallTest stall_;
  bool stalled_ = false;
  int evaluations_ = 0, derivative_evaluations_ = 0;

 private:
  bool same(const VecX& cached, Index n, const Number* x) const {
    if (cached.size() != n) return false;
    for (Index i = 0; i < n; ++i)
      if (cached[i] != x[i]) return false;
    return true;
  }
  void values(Index n, const Number* x) {
    if (same(value_x_, n, x)) return;
    value_x_ = Eigen::Map<const VecX>(x, n);
    if (same(derivative_x_, n, x)) {
      value_ = derivative_;
      return;
    }
    problem_.evaluate(value_x_, value_, false);
    ++evaluations_;
    remember(value_x_, value_);
  }
  void derivatives(Index n, const Number* x) {
    if (same(derivative_x_, n, x)) return;
    derivative_x_ = Eigen::Map<const VecX>(x, n);
    problem_.evaluate(derivative_x_, derivative_, true);
    ++derivative_evaluations_;
    remember(derivative_x_, derivative_);
  }
  // The cheapest feasible point evaluated so far. With the clearance a
  // minimum over pairs (its gradient jumps when the closest pair changes)
  // Ipopt can pass through feasible iterates and end at its iteration limit
  // on an infeasible one; the point it passed is still a valid trajectory.
  void remember(const VecX& x, const ProblemEvaluation& e) {
    if (!std::isfinite(e.cost) || !(e.cost < best_feasible_cost_)) return;
    if (maxViolation(x, x_lower_, x_upper_, e.g, g_lower_, g_upper_) > feasibility_tolerance_) return;
    best_feasible_x_ = x;
    best_feasible_cost_ = e.cost;
    best_feasible_terms_ = e.cost_terms;
  }

  DifferentiableProblem& problem_;
  VecX x_lower_, x_upper_, g_lower_, g_upper_, x0_;
  Deadline deadline_;
  Index nonzeros_ = 0;
  VecX value_x_, derivative_x_;
  ProblemEvaluation value_, derivative_;
};

// MUMPS keeps state in Fortran module variables: one solve at a time.
std::mutex& ipoptMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

bool StallTest::stalled(const VecX& best_feasible_terms) {
  if (iterations_ <= 0) return false;
  history_.push_back(best_feasible_terms);
  if (static_cast<int>(history_.size()) <= iterations_) return false;
  const VecX& before = history_[history_.size() - 1 - static_cast<std::size_t>(iterations_)];
  if (before.size() == 0 || before.size() != best_feasible_terms.size()) return false;
  for (int k = 0; k < before.size(); ++k) {
    const double now = best_feasible_terms[k];
    if (now > term_floor_ && before[k] - now > improvement_ * std::abs(before[k])) return false;
  }
  return true;
}

double maxViolation(const VecX& x, const VecX& x_lower, const VecX& x_upper, const VecX& g, const VecX& g_lower,
                    const VecX& g_upper) {
  double worst = 0.0;
  for (int i = 0; i < x.size(); ++i) worst = std::max({worst, x_lower[i] - x[i], x[i] - x_upper[i]});
  for (int i = 0; i < g.size(); ++i) worst = std::max({worst, g_lower[i] - g[i], g[i] - g_upper[i]});
  return worst;
}

OptimizerResult optimize(DifferentiableProblem& problem, const VecX& x_lower, const VecX& x_upper,
                         const VecX& g_lower, const VecX& g_upper, const VecX& x0, const OptimizerOptions& options) {
  const std::lock_guard<std::mutex> one_solve_at_a_time(ipoptMutex());
  const auto start = std::chrono::steady_clock::now();
  Ipopt::SmartPtr<Adapter> adapter = new Adapter(problem, x_lower, x_upper, g_lower, g_upper, x0, options.deadline,
                                                StallTest(options.stall_iterations, options.stall_improvement,
                                                          options.stall_term_floor));
  adapter->feasibility_tolerance_ = 100.0 * options.constraint_tolerance;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetStringValue("linear_solver", "mumps");
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetIntegerValue("print_level", options.print_level);
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  app->Options()->SetNumericValue("tol", options.tolerance);
  app->Options()->SetNumericValue("acceptable_tol", options.acceptable_tolerance);
  app->Options()->SetIntegerValue("acceptable_iter", options.acceptable_iterations);
  app->Options()->SetIntegerValue("limited_memory_max_history", options.quasi_newton_history);
  app->Options()->SetNumericValue("acceptable_obj_change_tol", options.acceptable_objective_change);
  app->Options()->SetNumericValue("constr_viol_tol", options.constraint_tolerance);
  app->Options()->SetNumericValue("acceptable_constr_viol_tol", 10.0 * options.constraint_tolerance);
  app->Options()->SetNumericValue("max_cpu_time", std::max(std::min(options.max_time, options.deadline.remaining()), 0.01));
  OptimizerResult result;
  // "": no options file. Ipopt would otherwise read an ipopt.opt in the working
  // directory, and a stray one would change every plan made there.
  if (app->Initialize("") != Ipopt::Solve_Succeeded) {
    result.status = "Ipopt initialisation failed";
    result.x = x0;
    return result;
  }
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(adapter);
  result.status = statusName(status);
  result.iterations = adapter->iterations_;
  result.evaluations = adapter->evaluations_;
  result.derivative_evaluations = adapter->derivative_evaluations_;
  result.x = adapter->final_x_.size() == x0.size() ? adapter->final_x_ : x0;
  ProblemEvaluation e;
  problem.evaluate(result.x, e, false);
  result.cost = e.cost;
  result.max_violation = maxViolation(result.x, x_lower, x_upper, e.g, g_lower, g_upper);
  result.feasible = result.max_violation <= 100.0 * options.constraint_tolerance && std::isfinite(result.cost);
  // Short of a certified optimum, the cheapest feasible point Ipopt passed
  // is the better trajectory than a costlier or infeasible last iterate.
  const bool certified = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  const bool keep_best = adapter->best_feasible_x_.size() == x0.size() &&
                         (adapter->stalled_ || (!certified && (!result.feasible || adapter->best_feasible_cost_ < result.cost)));
  if (keep_best) {
    result.x = adapter->best_feasible_x_;
    problem.evaluate(result.x, e, false);
    result.cost = e.cost;
    result.max_violation = maxViolation(result.x, x_lower, x_upper, e.g, g_lower, g_upper);
    result.feasible = true;
    result.best_feasible_kept = true;
    if (adapter->stalled_) {
      result.stalled = true;
      result.status = "stalled: no cost term of the cheapest feasible point improved by more than " +
                      std::to_string(options.stall_improvement) + " (relative) in " +
                      std::to_string(options.stall_iterations) + " feasible iterates; that point kept";
    } else {
      result.status += " (the cheapest feasible point it passed kept)";
    }
  }
  result.converged = certified && result.feasible;
  result.time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace srw
