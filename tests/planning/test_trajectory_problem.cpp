// The optimisation problem's derivatives: one generic central-difference
// check (checkDerivatives) over every cost and constraint term, in both base
// modes, at a perturbed point (not the optimum), including the structure the
// Jacobian declares. The same check must catch a wrong derivative: a wrapper
// that corrupts one term is flagged.
#include <gtest/gtest.h>

#include <random>

#include "collision/target_file.hpp"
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
  std::vector<std::string> expected = {"smoothness", "clearance", "clearance_refined", "grasp",
                                       "pregrasp",   "approach",  "rate_limits"};
  if (GetParam() == BaseMode::Free) {
    expected.insert(expected.end(), {"final_drift", "base_rate", "drift_defects"});
  } else {
    expected.push_back("base_torque");
  }
  for (const std::string& name : expected) {
    const auto it = std::find_if(check.terms.begin(), check.terms.end(), [&](const auto& t) { return t.name == name; });
    ASSERT_NE(it, check.terms.end()) << name;
    EXPECT_GT(it->scale, 0.0) << name << " has no sensitivity at all: the check would prove nothing";
    EXPECT_LT(it->max_abs_error, 1e-6 * std::max(1.0, it->scale)) << name << " row " << it->row << " col " << it->column;
    EXPECT_FALSE(it->outside_structure) << name;
  }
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

}  // namespace
}  // namespace srw
