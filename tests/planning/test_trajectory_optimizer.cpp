// The Ipopt driver (trajectory_optimizer.hpp) on problems whose answer is
// known in closed form, and its stall test on cost sequences worked by hand.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "planning/trajectory_optimizer.hpp"
#include "tests/support/temporary_directory.hpp"

namespace srw {
namespace {

// minimise (x0 - 1)^2 + (x1 - 2)^2  s.t.  x0 + x1 <= 2:
// the projection of (1, 2) onto the half-plane, x* = (0.5, 1.5), f* = 0.5.
class ProjectionOntoHalfPlane : public DifferentiableProblem {
 public:
  int variableCount() const override { return 2; }
  int constraintCount() const override { return 1; }
  const std::vector<Term>& terms() const override { return terms_; }
  const std::vector<std::vector<int>>& rowColumns() const override { return columns_; }
  void evaluate(const VecX& x, ProblemEvaluation& out, bool derivatives) override {
    const Eigen::Vector2d d(x[0] - 1.0, x[1] - 2.0);
    out.cost = d.squaredNorm();
    out.cost_terms = VecX::Constant(1, out.cost);
    out.g = VecX::Constant(1, x[0] + x[1]);
    if (derivatives) {
      out.cost_gradient = 2.0 * d;
      out.cost_term_gradients = out.cost_gradient.transpose();
      out.jacobian = MatX::Ones(1, 2);
    }
  }

 private:
  std::vector<Term> terms_{{"distance", true, 0, 1}, {"half_plane", false, 0, 1}};
  std::vector<std::vector<int>> columns_{{0, 1}};
};

OptimizerResult solve(const OptimizerOptions& options) {
  ProjectionOntoHalfPlane problem;
  const VecX lower = VecX::Constant(2, -10.0), upper = VecX::Constant(2, 10.0);
  return optimize(problem, lower, upper, VecX::Constant(1, -1e19), VecX::Constant(1, 2.0), VecX::Zero(2), options);
}

TEST(TrajectoryOptimizer, FindsTheClosedFormOptimum) {
  OptimizerOptions options;
  options.stall_iterations = 0;
  const OptimizerResult result = solve(options);
  EXPECT_TRUE(result.converged) << result.status;
  EXPECT_NEAR(result.x[0], 0.5, 1e-6);
  EXPECT_NEAR(result.x[1], 1.5, 1e-6);
  EXPECT_NEAR(result.cost, 0.5, 1e-6);
  EXPECT_FALSE(result.stalled);
}

// A stray ipopt.opt in the working directory (Ipopt's default options file)
// must not change the solve: here it would stop Ipopt after one iteration.
TEST(TrajectoryOptimizer, IgnoresAnIpoptOptionsFileInTheWorkingDirectory) {
  const std::filesystem::path previous = std::filesystem::current_path();
  const testing::TemporaryDirectory dir("optimizer_options_file");
  dir.write("ipopt.opt", "max_iter 1\n");
  std::filesystem::current_path(dir.path());
  OptimizerOptions options;
  options.stall_iterations = 0;
  const OptimizerResult result = solve(options);
  std::filesystem::current_path(previous);
  EXPECT_TRUE(result.converged) << result.status;
  EXPECT_GT(result.iterations, 1);
  EXPECT_NEAR(result.x[0], 0.5, 1e-6);
}

// A stall test that is met at once (any improvement is "small") stops the
// solve at the first iteration after a feasible point, and keeps that point.
TEST(TrajectoryOptimizer, AStallStopKeepsTheCheapestFeasiblePoint) {
  OptimizerOptions options;
  options.stall_iterations = 1;
  options.stall_improvement = 1e9;
  const OptimizerResult result = solve(options);
  EXPECT_TRUE(result.stalled) << result.status;
  EXPECT_TRUE(result.feasible);
  EXPECT_TRUE(result.best_feasible_kept);
  EXPECT_FALSE(result.converged);
  EXPECT_LE(result.x[0] + result.x[1], 2.0 + 1e-5);
  const double cost = (result.x[0] - 1.0) * (result.x[0] - 1.0) + (result.x[1] - 2.0) * (result.x[1] - 2.0);
  EXPECT_DOUBLE_EQ(result.cost, cost);
  OptimizerOptions full;
  full.stall_iterations = 0;
  EXPECT_LT(result.iterations, solve(full).iterations);
}

VecX terms(std::initializer_list<double> values) {
  VecX v(static_cast<int>(values.size()));
  int k = 0;
  for (double value : values) v[k++] = value;
  return v;
}

// Window 3, 10 %: the cheapest feasible cost over iterations
//   none none 10 9 8 7.9 7.8 7.75
// has improved from 10 to 7.9 (21 %) at the sixth, from 9 to 7.8 (13 %) at
// the seventh, and from 8 to 7.75 (3.1 %) at the eighth: stalled there.
TEST(StallTest, StopsWhenTheFeasibleCostImprovedLessThanTheFractionOverTheWindow) {
  StallTest test(3, 0.1, 1e-6);
  const VecX none;
  const std::vector<VecX> costs{none, none, terms({10.0}), terms({9.0}), terms({8.0}), terms({7.9}), terms({7.8}),
                                terms({7.75})};
  for (std::size_t k = 0; k + 1 < costs.size(); ++k) EXPECT_FALSE(test.stalled(costs[k])) << k;
  EXPECT_TRUE(test.stalled(costs.back()));
}

// The sum 1 + 1e-2 -> 1 + 1e-4 has stalled (1 %), but the small term fell
// 100x: not stalled until it too has settled or fallen below the floor.
TEST(StallTest, EveryTermMustHaveSettledNotOnlyTheirSum) {
  StallTest test(1, 0.05, 1e-6);
  EXPECT_FALSE(test.stalled(terms({1.0, 1e-2})));
  EXPECT_FALSE(test.stalled(terms({1.0, 1e-4})));
  EXPECT_TRUE(test.stalled(terms({1.0, 0.99e-4})));
  StallTest floored(1, 0.05, 1e-6);
  EXPECT_FALSE(floored.stalled(terms({1.0, 1e-2})));
  EXPECT_TRUE(floored.stalled(terms({1.0, 1e-7})));
}

TEST(StallTest, NeverStopsBeforeAFeasiblePointOrWhenDisabled) {
  const VecX none;
  StallTest before_feasible(2, 0.5, 1e-6);
  for (int k = 0; k < 10; ++k) EXPECT_FALSE(before_feasible.stalled(none));
  StallTest disabled(0, 0.5, 1e-6);
  for (int k = 0; k < 10; ++k) EXPECT_FALSE(disabled.stalled(terms({1.0})));
  // A window reaching back before the first feasible point does not count.
  StallTest window(2, 0.5, 1e-6);
  EXPECT_FALSE(window.stalled(none));
  EXPECT_FALSE(window.stalled(terms({1.0})));
  EXPECT_FALSE(window.stalled(terms({1.0})));
  EXPECT_TRUE(window.stalled(terms({1.0})));
}

}  // namespace
}  // namespace srw
