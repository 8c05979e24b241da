// The optimisation problem's derivatives: one generic central-difference
// check (checkDerivatives) over every cost and constraint term, in both base
// modes, at a perturbed point (not the optimum), including the structure the
// Jacobian declares; the terms it checks are the problem's registered term
// objects, all of them. The same check must catch a wrong derivative: a
// wrapper that corrupts one term is flagged. A term registered from outside
// (a toy cost and constraint) joins the sum, the layout and the check.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "collision/clearance.hpp"
#include "collision/target_file.hpp"
#include "core/base_motion.hpp"
#include "core/kinematics.hpp"
#include "core/robot_file.hpp"
#include "core/state_file.hpp"
#include "planning/capture_target.hpp"
#include "planning/trajectory_problem.hpp"

namespace srw {
namespace {

struct Fixture {
  Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  RobotState start = loadStateFile(model, SRW_DATA_DIR "/states/paper_initial.yaml");
  CaptureTarget target = loadCaptureTarget(model, SRW_DATA_DIR "/targets/capture_reference.yaml");
  CollisionModel full{model, {targetWorldObject(target.geometry)}};
  CollisionModel grasp = full.withAllowedPairs({{"arm1/link7", "target"}, {"arm2/link7", "target"}, {"arm3/link7", "target"}});

  TrajectoryProblemData data() {
    BaseMotionData base(model);
    TrajectoryProblemData d;
    d.model = &model;
    d.collision = &full;
    d.grasp_collision = &grasp;
    d.R_IB0 = baseRotation(start.q);
    d.c_I = systemCenterOfMass(model, base, start.q);
    d.start_joints = start.q.tail(model.nj);
    for (const Handle& h : target.handles) d.goals.push_back({h.arm, target.graspPose(h), target.preGraspPose(h)});
    d.bounds = {VecX::Constant(model.nj, -M_PI), VecX::Constant(model.nj, M_PI)};
    d.rate_limit = VecX::Constant(model.nj, 0.3);
    return d;
  }
};

bool x_is_joint(const TrajectoryProblem& problem, int i) {
  return i < (problem.settings().control_points - 5) * problem.data().model->nj;
}

VecX perturbedPoint(TrajectoryProblem& problem, const Model& model, unsigned seed) {
  // A reference that unfolds every arm, then noise on every variable.
  VecX goal(model.nj);
  for (int a = 0; a < 3; ++a) goal.segment(7 * a, 7) << 0.1, 0.8, -1.2, 0.2, 0.3, 0.4, 0.1;
  const WaypointPath reference({problem.data().start_joints, goal}, {problem.duration()});
  VecX x = problem.initialGuess(reference);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (int i = 0; i < x.size(); ++i) x[i] += noise(rng) * (x_is_joint(problem, i) ? 1.0 : 0.01);
  problem.normaliseCosts(x);
  return x;
}

class Derivatives : public ::testing::TestWithParam<BaseMode> {};

// A small problem: 10 control points over 20 s, 2 grid points per interval.
TrajectoryProblemSettings smallProblem(BaseMode mode) {
  TrajectoryProblemSettings settings;
  settings.base_mode = mode;
  settings.duration = 20.0;
  settings.control_points = 10;
  settings.subsamples = 2;
  settings.approach_intervals = 2;
  return settings;
}

TEST_P(Derivatives, EveryTermMatchesCentralDifferences) {
  Fixture f;
  TrajectoryProblemSettings settings = smallProblem(GetParam());
  // Refinement rows between grid points (the drift interpolated), before
  // and after the pre-grasp.
  settings.extra_clearance_times = {3.3, 7.1, 12.9, 18.7};
  TrajectoryProblem problem(f.data(), settings);
  const VecX x = perturbedPoint(problem, f.model, 3);
  const DerivativeCheck check = checkDerivatives(problem, x, 1e-6);
  // The terms checked are the registered term objects, in their order: a
  // term cannot be added without the check covering it.
  std::vector<std::string> registered;
  for (const auto& term : problem.costTerms()) registered.push_back(term->name());
  for (const auto& term : problem.constraintTerms()) registered.push_back(term->name());
  std::vector<std::string> listed, checked;
  for (const auto& term : problem.terms()) listed.push_back(term.name);
  for (const auto& term : check.terms) checked.push_back(term.name);
  EXPECT_EQ(listed, registered);
  EXPECT_EQ(checked, registered);
  // And the built-in ones are these (costs first, then the constraint rows in order).
  const std::vector<std::string> expected =
      GetParam() == BaseMode::Free
          ? std::vector<std::string>{"smoothness", "final_drift", "base_rate", "drift_defects", "clearance", "grasp",
                                     "pregrasp", "approach", "rate_limits", "clearance_refined"}
          : std::vector<std::string>{"smoothness", "base_torque", "clearance", "grasp", "pregrasp", "approach",
                                     "rate_limits", "clearance_refined"};
  EXPECT_EQ(registered, expected);
  for (const auto& term : check.terms) {
    EXPECT_GT(term.scale, 0.0) << term.name << " has no sensitivity at all: the check would prove nothing";
    EXPECT_LT(term.max_abs_error, 1e-6 * std::max(1.0, term.scale))
        << term.name << " row " << term.row << " col " << term.column;
    EXPECT_FALSE(term.outside_structure) << term.name;
  }
}

// A term registered from outside: a quadratic cost on one control point,
// w |P_i - r|^2 (gradient 2 w (P_i - r) in that point's columns), and a
// linear constraint on two (P_{i+1} - P_i within +-1 rad).
class ToyCost : public CostTerm {
 public:
  ToyCost(const TrajectoryTranscription& t, int point, VecX reference)
      : CostTerm("toy_cost"), t_(t), point_(point), reference_(std::move(reference)) {}
  double weight() const override { return 2.0; }
  bool normalised() const override { return false; }
  double value(const TrajectoryCache& cache, Eigen::RowVectorXd* gradient) const override {
    const VecX e = cache.P.row(point_).transpose() - reference_;
    if (gradient) gradient->segment(t_.block(point_) * t_.nj, t_.nj) = 2.0 * e.transpose();
    return e.squaredNorm();
  }

 private:
  const TrajectoryTranscription& t_;
  int point_;
  VecX reference_;
};

class ToyConstraint : public ConstraintTerm {
 public:
  ToyConstraint(const TrajectoryTranscription& t, int point) : ConstraintTerm("toy_rows"), t_(t), point_(point) {}
  int rows() const override { return t_.nj; }
  void bounds(Eigen::Ref<VecX> lower, Eigen::Ref<VecX> upper) const override {
    lower.setConstant(-1.0);
    upper.setConstant(1.0);
  }
  std::vector<std::vector<int>> rowColumns() const override {
    std::vector<std::vector<int>> columns;
    for (int k = 0; k < t_.nj; ++k) columns.push_back({t_.block(point_) * t_.nj + k, t_.block(point_ + 1) * t_.nj + k});
    return columns;
  }
  void evaluate(const TrajectoryCache& cache, const ConstraintRows& out) const override {
    out.g() = (cache.P.row(point_ + 1) - cache.P.row(point_)).transpose();
    if (!cache.derivatives) return;
    for (int k = 0; k < t_.nj; ++k) {
      out.jacobian()(k, t_.block(point_) * t_.nj + k) = -1.0;
      out.jacobian()(k, t_.block(point_ + 1) * t_.nj + k) = 1.0;
    }
  }

 private:
  const TrajectoryTranscription& t_;
  int point_;
};

TEST_P(Derivatives, ATermRegisteredFromOutsideJoinsTheSumTheLayoutAndTheCheck) {
  Fixture f;
  const TrajectoryProblemSettings settings = smallProblem(GetParam());
  TrajectoryProblem plain(f.data(), settings);
  TrajectoryProblem extended(f.data(), settings);
  const int point = 4, nj = f.model.nj;
  const VecX reference = VecX::Constant(nj, 0.1);
  extended.addCost(std::make_unique<ToyCost>(extended.transcription(), point, reference));
  extended.addConstraint(std::make_unique<ToyConstraint>(extended.transcription(), point));
  const VecX x = perturbedPoint(plain, f.model, 6);
  extended.normaliseCosts(x);

  // Layout: the cost after the built-in costs, the rows after the existing
  // rows; every existing row keeps its place, bounds and structure.
  const int costs = static_cast<int>(plain.costTerms().size());
  const int ng = plain.constraintCount();
  ASSERT_EQ(extended.constraintCount(), ng + nj);
  ASSERT_EQ(extended.terms().size(), plain.terms().size() + 2);
  for (std::size_t k = 0, e = 0; k < plain.terms().size(); ++k, ++e) {
    if (static_cast<int>(k) == costs) ++e;  // the toy cost
    EXPECT_EQ(extended.terms()[e].name, plain.terms()[k].name);
    EXPECT_EQ(extended.terms()[e].index, plain.terms()[k].index);
    EXPECT_EQ(extended.terms()[e].rows, plain.terms()[k].rows);
  }
  const auto& toy_cost = extended.terms()[costs];
  EXPECT_EQ(toy_cost.name, "toy_cost");
  EXPECT_TRUE(toy_cost.cost);
  EXPECT_EQ(toy_cost.index, costs);
  const auto& toy_rows = extended.terms().back();
  EXPECT_EQ(toy_rows.name, "toy_rows");
  EXPECT_EQ(toy_rows.index, ng);
  EXPECT_EQ(toy_rows.rows, nj);
  EXPECT_TRUE(extended.constraintLower().head(ng) == plain.constraintLower());
  EXPECT_TRUE(extended.constraintUpper().head(ng) == plain.constraintUpper());
  EXPECT_TRUE(extended.constraintLower().tail(nj) == VecX::Constant(nj, -1.0));
  EXPECT_TRUE(extended.constraintUpper().tail(nj) == VecX::Constant(nj, 1.0));
  for (int r = 0; r < ng; ++r) EXPECT_EQ(extended.rowColumns()[r], plain.rowColumns()[r]) << r;

  // Values and derivatives: the built-in terms' unchanged (same bits), the
  // toy's in closed form, the sum and the gradient including it.
  ProblemEvaluation a, b;
  plain.evaluate(x, a, true);
  extended.evaluate(x, b, true);
  EXPECT_TRUE(b.cost_terms.head(costs) == a.cost_terms);
  EXPECT_TRUE(b.g.head(ng) == a.g);
  EXPECT_TRUE(b.jacobian.topRows(ng) == a.jacobian);
  const MatX P = plain.controlPoints(x);
  const VecX e = P.row(point).transpose() - reference;
  EXPECT_DOUBLE_EQ(b.cost_terms[costs], 2.0 * e.squaredNorm());
  EXPECT_NEAR(b.cost, a.cost + 2.0 * e.squaredNorm(), 1e-12 * b.cost);
  VecX toy_gradient = VecX::Zero(x.size());
  toy_gradient.segment(plain.transcription().block(point) * nj, nj) = 4.0 * e;
  EXPECT_TRUE(b.cost_term_gradients.row(costs).transpose() == toy_gradient);
  EXPECT_LT((b.cost_gradient - a.cost_gradient - toy_gradient).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(b.g.tail(nj) == (P.row(point + 1) - P.row(point)).transpose());

  // The check covers both, and is not vacuous for them.
  const DerivativeCheck check = checkDerivatives(extended, x, 1e-6);
  int seen = 0;
  for (const auto& term : check.terms) {
    if (term.name != "toy_cost" && term.name != "toy_rows") continue;
    ++seen;
    EXPECT_GT(term.scale, 0.0) << term.name;
    EXPECT_LT(term.max_abs_error, 1e-6 * std::max(1.0, term.scale)) << term.name;
    EXPECT_FALSE(term.outside_structure) << term.name;
  }
  EXPECT_EQ(seen, 2);
}

INSTANTIATE_TEST_SUITE_P(BaseModes, Derivatives, ::testing::Values(BaseMode::Free, BaseMode::Held),
                         [](const ::testing::TestParamInfo<BaseMode>& info) { return std::string(baseModeName(info.param)); });

// The grid points are evaluated on several threads, each with its own
// workspace, and the per-point contributions summed in order: the values and
// derivatives are the same bits for any thread count.
TEST_P(Derivatives, EvaluationDoesNotDependOnTheThreadCount) {
  Fixture f;
  TrajectoryProblemSettings settings = smallProblem(GetParam());
  settings.extra_clearance_times = {5.5, 17.25};
  TrajectoryProblem serial(f.data(), settings);
  const VecX x = perturbedPoint(serial, f.model, 5);
  ProblemEvaluation one;
  serial.evaluate(x, one, true);
  for (int threads : {2, 3}) {
    settings.threads = threads;
    TrajectoryProblem parallel(f.data(), settings);
    parallel.normaliseCosts(x);
    serial.normaliseCosts(x);
    serial.evaluate(x, one, true);
    ProblemEvaluation many;
    parallel.evaluate(x, many, true);
    EXPECT_EQ(one.cost, many.cost) << threads;
    EXPECT_TRUE(one.g == many.g) << threads;
    EXPECT_TRUE(one.cost_gradient == many.cost_gradient) << threads;
    EXPECT_TRUE(one.jacobian == many.jacobian) << threads;
  }
}

// The check is not vacuous: a problem whose clearance Jacobian is off by 1 %
// is caught, and only that term.
class Corrupted : public DifferentiableProblem {
 public:
  explicit Corrupted(TrajectoryProblem& inner) : inner_(inner) {}
  int variableCount() const override { return inner_.variableCount(); }
  int constraintCount() const override { return inner_.constraintCount(); }
  const std::vector<Term>& terms() const override { return inner_.terms(); }
  const std::vector<std::vector<int>>& rowColumns() const override { return inner_.rowColumns(); }
  void evaluate(const VecX& x, ProblemEvaluation& out, bool derivatives) override {
    inner_.evaluate(x, out, derivatives);
    if (derivatives) {
      for (const Term& t : terms())
        if (t.name == "clearance") out.jacobian.middleRows(t.index, t.rows) *= 1.01;
    }
  }

 private:
  TrajectoryProblem& inner_;
};

TEST(DerivativeCheck, FlagsAWrongDerivative) {
  Fixture f;
  TrajectoryProblemSettings settings;
  settings.base_mode = BaseMode::Held;
  settings.duration = 20.0;
  settings.control_points = 9;
  settings.subsamples = 1;
  settings.approach_intervals = 2;
  TrajectoryProblem problem(f.data(), settings);
  const VecX x = perturbedPoint(problem, f.model, 4);
  Corrupted corrupted(problem);
  const DerivativeCheck check = checkDerivatives(corrupted, x, 1e-6);
  for (const auto& t : check.terms) {
    if (t.name == "clearance")
      EXPECT_GT(t.max_abs_error, 1e-5);
    else
      EXPECT_LT(t.max_abs_error, 1e-6 * std::max(1.0, t.scale)) << t.name;
  }
}

// relaxClearanceBounds with a reference: from the pre-grasp's grid point on
// (where the goal and the approach pin the posture) each row's bound is at
// most that category's clearance at the reference's joints, computed here
// with the collision library directly; before it, the point's own value.
// The margin (0.5 m) puts every row below it, the floor (0) never binds.
TEST(RelaxedClearanceBounds, FromThePreGraspOnAdmitTheReferencePostures) {
  Fixture f;
  TrajectoryProblemSettings settings = smallProblem(BaseMode::Held);
  settings.margin = 0.5;
  TrajectoryProblem problem(f.data(), settings);
  const VecX x = perturbedPoint(problem, f.model, 5);
  VecX other_end(f.model.nj);
  for (int a = 0; a < 3; ++a) other_end.segment(7 * a, 7) << -0.2, 1.1, -1.6, 0.1, 0.6, -0.3, 0.2;
  const WaypointPath reference({problem.data().start_joints, other_end}, {problem.duration()});

  ProblemEvaluation at_x;
  problem.evaluate(x, at_x, false);
  const auto term = std::find_if(problem.terms().begin(), problem.terms().end(),
                                 [](const auto& t) { return t.name == "clearance"; });
  ASSERT_NE(term, problem.terms().end());
  problem.relaxClearanceBounds(x, 0.0, &reference);

  const TrajectoryTranscription& t = problem.transcription();
  const int categories = static_cast<int>(t.categories.size());
  BaseMotionData base(f.model);
  CollisionData full(f.full), grasp(f.grasp);
  int closer_at_reference = 0;
  for (int r = 0; r < term->rows; ++r) {
    const int j = r / categories + 1, row = term->index + r;
    const double lower = problem.constraintLower()[row];
    if (j < t.pre_index) {
      EXPECT_DOUBLE_EQ(lower, std::min(settings.margin, at_x.g[row])) << "grid point " << j;
      continue;
    }
    const VecX q = configurationWithCenterOfMass(f.model, base, problem.data().R_IB0, problem.data().c_I,
                                                 reference.position(problem.duration() * j / t.grid));
    const ClearanceResult result = clearance(j > t.pre_index ? f.grasp : f.full, j > t.pre_index ? grasp : full, q);
    const PairDistance& pair = result.category(t.categories[r % categories]);
    if (pair.pair < 0) continue;
    EXPECT_LE(lower, pair.distance + 1e-9) << "grid point " << j;
    EXPECT_LE(lower, at_x.g[row]) << "grid point " << j;
    closer_at_reference += pair.distance < at_x.g[row] - 1e-3;
  }
  EXPECT_GT(closer_at_reference, 0) << "the reference is nowhere closer than x: the test proves nothing";
}

// The rows at the extra instants are relaxed too: each bound is the margin
// where x clears it, else x's own value but never below the floor. The floor
// is put at the median of the values below the margin, so that both
// branches are taken.
TEST(RelaxedClearanceBounds, ExtraInstantsTakeTheirValueAtTheFloorOrAbove) {
  Fixture f;
  TrajectoryProblemSettings settings = smallProblem(BaseMode::Free);
  settings.margin = 0.5;
  settings.extra_clearance_times = {1.3, 3.3, 7.1, 9.4, 12.9, 15.2, 18.7};
  TrajectoryProblem problem(f.data(), settings);
  const VecX x = perturbedPoint(problem, f.model, 6);
  ProblemEvaluation at_x;
  problem.evaluate(x, at_x, false);
  const auto term = std::find_if(problem.terms().begin(), problem.terms().end(),
                                 [](const auto& t) { return t.name == "clearance_refined"; });
  ASSERT_NE(term, problem.terms().end());
  const VecX values = at_x.g.segment(term->index, term->rows);
  std::vector<double> below_margin;
  for (double g : values)
    if (g < settings.margin) below_margin.push_back(g);
  ASSERT_GE(below_margin.size(), 2u);
  std::sort(below_margin.begin(), below_margin.end());
  const double floor = 0.5 * (below_margin[below_margin.size() / 2 - 1] + below_margin[below_margin.size() / 2]);
  problem.relaxClearanceBounds(x, floor);

  int at_floor = 0, at_value = 0;
  for (int r = 0; r < term->rows; ++r) {
    const double g = values[r], lower = problem.constraintLower()[term->index + r];
    const double expected = g >= settings.margin ? settings.margin : std::max(floor, g);
    EXPECT_DOUBLE_EQ(lower, expected) << "row " << r << ", clearance at x " << g;
    at_floor += g < floor;
    at_value += g >= floor && g < settings.margin;
  }
  EXPECT_GT(at_floor, 0);
  EXPECT_GT(at_value, 0);
}

}  // namespace
}  // namespace srw
