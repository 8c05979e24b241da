// Tuning files (srw-tuning/1) and the gain parameterisation: what a file
// says reaches the settings, bad settings are refused with the file and the
// field named, and the parameter vector maps onto the gains as documented.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "control/scenario.hpp"
#include "control/tuning/gain_parameters.hpp"
#include "control/tuning/tuning_objective.hpp"
#include "control/tuning/tuning_settings.hpp"
#include "core/input_error.hpp"
#include "core/kinematics.hpp"
#include "core/rotation.hpp"
#include "tests/support/temporary_directory.hpp"

namespace srw {
namespace {

const LoadedScenario& paper() {
  static const LoadedScenario loaded = loadScenarioFile(SRW_DATA_DIR "/scenarios/paper.yaml");
  return loaded;
}

class TuningFileTest : public ::testing::Test {
 protected:
  std::string write(const std::string& text) { return directory_.write("tuning.yaml", text); }

  // Loads `text`; expects an InputError naming this file and `field`.
  void expectRejected(const std::string& text, const std::string& field, const std::string& words) {
    const std::string path = write(text);
    try {
      loadTuningFile(paper().model, path);
      FAIL() << "accepted:\n" << text;
    } catch (const InputError& error) {
      EXPECT_EQ(error.file(), path);
      EXPECT_EQ(error.field(), field) << error.what();
      EXPECT_NE(std::string(error.what()).find(words), std::string::npos) << error.what();
    }
  }

  const testing::TemporaryDirectory directory_{"tuning_settings"};
};

TEST_F(TuningFileTest, ShippedTuningFilesLoad) {
  for (const char* name :
       {"paper_law.yaml", "paper_lambda.yaml", "paper_lambda_robust.yaml", "paper_quick.yaml", "paper_shaped.yaml"}) {
    SCOPED_TRACE(name);
    const TuningSettings s = loadTuningFile(paper().model, std::string(SRW_DATA_DIR "/tuning/") + name);
    EXPECT_NE(s.K, GainFreedom::Fixed);
  }
}

TEST_F(TuningFileTest, EveryKeyReachesTheSettings) {
  const TuningSettings s = loadTuningFile(paper().model, write(R"(
format: srw-tuning/1
parameters: {K: independent, Lambda: uniform}
bounds: {K: [0.25, 8], Lambda: [0.75, 12]}
objective: {settling_band: 2.0e-3, precision: 1.0e-8, evaluation_duration: 9.5, overshoot_limit: 0.4, chatter_limit: 3}
search: {global: GN_DIRECT_L, local: LN_COBYLA, global_fraction: 0.5, max_evaluations: 77, max_wall_time: 12.5, threads: 1, seed: 42}
robust:
  nominal: false
  initial_states:
    - {base: {attitude_rpy_deg: [1, -2, 0.5]}}
  dispersion: {count: 3, attitude_deg: 0.5, joints_deg: 1.5, seed: 9}
bound: {time_optimal: true, nodes: 24, max_wall_time: 7}
)"));
  EXPECT_EQ(s.K, GainFreedom::Independent);
  EXPECT_EQ(s.Lambda, GainFreedom::Uniform);
  EXPECT_EQ(s.K_lower, 0.25);
  EXPECT_EQ(s.K_upper, 8.0);
  EXPECT_EQ(s.Lambda_lower, 0.75);
  EXPECT_EQ(s.Lambda_upper, 12.0);
  EXPECT_EQ(*s.settling_band, 2e-3);
  EXPECT_EQ(*s.precision, 1e-8);
  EXPECT_EQ(*s.evaluation_duration, 9.5);
  EXPECT_EQ(s.overshoot_limit, 0.4);
  EXPECT_EQ(s.chatter_limit, 3);
  EXPECT_EQ(s.global_algorithm, "GN_DIRECT_L");
  EXPECT_EQ(s.local_algorithm, "LN_COBYLA");
  EXPECT_EQ(s.global_fraction, 0.5);
  EXPECT_EQ(s.max_evaluations, 77);
  EXPECT_EQ(s.max_wall_time, 12.5);
  EXPECT_EQ(s.threads, 1);
  EXPECT_EQ(s.seed, 42u);
  EXPECT_FALSE(s.include_nominal);
  ASSERT_EQ(s.initial_states.size(), 1u);
  const Vec3 rpy = rollPitchYawFromRotation(baseRotation(s.initial_states[0].q));
  EXPECT_NEAR(rpy[1], -2.0 * M_PI / 180.0, 1e-12);
  EXPECT_EQ(s.dispersion.count, 3);
  EXPECT_EQ(s.dispersion.attitude_deg, 0.5);
  EXPECT_EQ(s.dispersion.joints_deg, 1.5);
  EXPECT_EQ(s.dispersion.seed, 9u);
  EXPECT_TRUE(s.time_optimal_bound);
  EXPECT_EQ(s.bound_nodes, 24);
  EXPECT_EQ(s.bound_max_wall_time, 7.0);
}

TEST_F(TuningFileTest, AnEmptyMapGivesTheDefaults) {
  const TuningSettings s = loadTuningFile(paper().model, write("format: srw-tuning/1\n"));
  const TuningSettings d;
  EXPECT_EQ(s.K, GainFreedom::Grouped);
  EXPECT_EQ(s.Lambda, GainFreedom::Fixed);
  EXPECT_EQ(s.max_evaluations, d.max_evaluations);
  EXPECT_FALSE(s.evaluation_duration.has_value());
  EXPECT_FALSE(s.settling_band.has_value());
}

TEST_F(TuningFileTest, BadSettingsAreRefusedNamingTheField) {
  expectRejected("bounds: {K: [5, 1]}\n", "bounds.K", "lower bound must be below");
  expectRejected("bounds: {K: [2, 2]}\n", "bounds.K", "lower bound must be below");
  expectRejected("bounds: {K: [0, 1]}\n", "bounds.K", "positive");
  expectRejected("parameters: {Lambda: grouped}\nbounds: {Lambda: [-1, 3]}\n", "bounds.Lambda", "positive");
  expectRejected("search: {global: GN_NO_SUCH}\n", "search.global", "unknown algorithm 'GN_NO_SUCH'");
  expectRejected("search: {local: LD_MMA}\n", "search.local", "unknown algorithm 'LD_MMA'");
  expectRejected("search: {global: none, local: none}\n", "search", "both are 'none'");
  expectRejected("parameters: {K: fixed}\n", "parameters", "nothing to tune");
  expectRejected("parameters: {K: diagonal}\n", "parameters.K", "unknown value 'diagonal'");
  expectRejected("search: {max_evaluations: 0}\n", "search.max_evaluations", "at least 1");
  expectRejected("search: {threads: 0}\n", "search.threads", "[1, 64]");
  expectRejected("search: {global_fraction: 1.5}\n", "search.global_fraction", "[0, 1]");
  expectRejected("objective: {chatter_limit: -1}\n", "objective.chatter_limit", "negative");
  expectRejected("objective: {evaluation_duration: 0}\n", "objective.evaluation_duration", "positive");
  expectRejected("robust: {nominal: false}\n", "robust.nominal", "no initial condition");
  expectRejected("format: srw-tuning/2\n", "format", "unsupported format");
  expectRejected("serach: {seed: 1}\n", "serach", "");
  expectRejected("parameters: {shaping: free}\n", "parameters.shaping", "unknown value 'free'");
  expectRejected("parameters: {shaping: tuned}\nbounds: {torque_fraction: [0.5, 1.2]}\n", "bounds.torque_fraction",
                 "at most 1");
  expectRejected("parameters: {shaping: tuned}\nbounds: {torque_fraction: [0.9, 0.6]}\n", "bounds.torque_fraction",
                 "lower bound must be below");
}

TEST_F(TuningFileTest, TunedShapingAddsTheTorqueFractionAsOneLogParameter) {
  const TuningSettings s = loadTuningFile(
      paper().model, write("parameters: {K: uniform, shaping: tuned}\nbounds: {torque_fraction: [0.4, 0.9]}\n"));
  EXPECT_TRUE(s.tune_shaping);
  EXPECT_EQ(s.torque_fraction_lower, 0.4);
  EXPECT_EQ(s.torque_fraction_upper, 0.9);
  const int n = 3 + paper().model.nj;
  CommandShaping off;  // the scenario does not shape: the tuner switches it on, from the default fraction
  const GainParameterization p(paper().model, s, uniformGains(n, 1.5), off);
  ASSERT_EQ(p.size(), 2);
  EXPECT_EQ(p.parameters()[1].target, GainParameter::Target::TorqueFraction);
  EXPECT_TRUE(p.parameters()[1].coordinates.empty());
  const std::vector<double> x0 = p.initialPoint();
  EXPECT_NEAR(std::exp(x0[1]), off.torque_fraction, 1e-15);
  const std::vector<double> x = {std::log(3.0), std::log(0.55)};
  const CommandShaping shaping = p.shaping(x);
  EXPECT_TRUE(shaping.enabled);
  EXPECT_NEAR(shaping.torque_fraction, 0.55, 1e-15);
  // The fraction does not leak into the gains.
  EXPECT_LT((p.gains(x).K - 3.0 * MatX::Identity(n, n)).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_EQ(p.gains(x).Lambda, MatX::Identity(n, n));
  // A point just outside the box (NLopt's local methods may probe there)
  // still gives a fraction the executor accepts.
  EXPECT_EQ(p.shaping({0.0, 1e-12}).torque_fraction, 1.0);
}

TEST(GainParameters, GroupedSharesOneGainPerBaseAxisAndPerJointIndexOverTheArms) {
  const Model& model = paper().model;
  TuningSettings settings;
  settings.K = GainFreedom::Grouped;
  settings.Lambda = GainFreedom::Grouped;
  const GainParameterization p(model, settings, uniformGains(3 + model.nj, 1.5, 1.0));
  ASSERT_EQ(p.size(), 20);  // (3 axes + 7 joint indices) x (K, Lambda)
  for (int g = 0; g < 3; ++g) EXPECT_EQ(p.parameters()[g].coordinates, std::vector<int>{g});
  for (int j = 0; j < 7; ++j) {
    const GainParameter& group = p.parameters()[3 + j];
    EXPECT_EQ(group.name, "K.joint" + std::to_string(j + 1));
    ASSERT_EQ(group.coordinates.size(), model.arms.size());
    for (std::size_t a = 0; a < model.arms.size(); ++a) {
      const int coordinate = group.coordinates[a];
      EXPECT_EQ(model.joint_body[coordinate - 3], model.arms[a].bodies[j]) << group.name;
    }
    EXPECT_EQ(p.parameters()[13 + j].target, GainParameter::Target::Lambda);
  }
  // Every coordinate is in exactly one K group and one Lambda group.
  std::vector<int> count(3 + model.nj, 0);
  for (const GainParameter& group : p.parameters())
    for (int i : group.coordinates) ++count[i];
  for (int c : count) EXPECT_EQ(c, 2);
}

TEST(GainParameters, LogValuesLandOnTheDiagonalAndTheFixedMatrixStays) {
  const Model& model = paper().model;
  const int n = 3 + model.nj;
  TuningSettings settings;
  settings.K = GainFreedom::Independent;
  settings.Lambda = GainFreedom::Fixed;
  MatX lambda = MatX::Identity(n, n) * 2.0;
  lambda(0, 1) = lambda(1, 0) = 0.1;  // a full fixed Lambda is kept as it is
  const GainParameterization p(model, settings, TrackingGains{MatX::Identity(n, n) * 3.0, lambda});
  ASSERT_EQ(p.size(), n);
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = std::log(0.5 + 0.1 * i);
  const TrackingGains g = p.gains(x);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(g.K(i, i), 0.5 + 0.1 * i, 1e-12);
  EXPECT_EQ((g.K - MatX(g.K.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((g.Lambda - lambda).cwiseAbs().maxCoeff(), 0.0);
  // The start point is the scenario's gains (ln 3), inside the bounds.
  for (double v : p.initialPoint()) EXPECT_NEAR(v, std::log(3.0), 1e-12);
  for (double v : p.lowerBounds()) EXPECT_NEAR(v, std::log(settings.K_lower), 1e-12);
  for (double v : p.upperBounds()) EXPECT_NEAR(v, std::log(settings.K_upper), 1e-12);
}

TEST(GainParameters, AStartOutsideTheBoundsIsClampedAndUniformIsOneScalar) {
  const Model& model = paper().model;
  TuningSettings settings;
  settings.K = GainFreedom::Uniform;
  settings.K_lower = 2.0;
  settings.K_upper = 4.0;
  const GainParameterization p(model, settings, uniformGains(3 + model.nj, 1.5));
  ASSERT_EQ(p.size(), 1);
  EXPECT_EQ(static_cast<int>(p.parameters()[0].coordinates.size()), 3 + model.nj);
  EXPECT_NEAR(p.initialPoint()[0], std::log(2.0), 1e-12);
}

TEST(TuningCases, TheDispersionIsSeededAndWithinItsSpread) {
  const Model& model = paper().model;
  TuningSettings settings;
  settings.dispersion.count = 5;
  settings.dispersion.attitude_deg = 1.0;
  settings.dispersion.joints_deg = 2.0;
  settings.dispersion.seed = 3;
  const Scenario& scenario = paper().scenario;
  const std::vector<TuningCase> a = tuningCases(model, scenario, settings), b = tuningCases(model, scenario, settings);
  ASSERT_EQ(a.size(), 6u);
  EXPECT_EQ(a[0].name, "nominal");
  const Vec3 rpy0 = rollPitchYawFromRotation(baseRotation(scenario.initial_state.q));
  bool any_different = false;
  for (std::size_t c = 1; c < a.size(); ++c) {
    EXPECT_EQ(a[c].initial_state.q, b[c].initial_state.q);  // same seed, same cases
    const Vec3 rpy = rollPitchYawFromRotation(baseRotation(a[c].initial_state.q));
    EXPECT_LE((rpy - rpy0).cwiseAbs().maxCoeff(), 1.0 * M_PI / 180.0 + 1e-12);
    const VecX dq = a[c].initial_state.q.tail(model.nj) - scenario.initial_state.q.tail(model.nj);
    EXPECT_LE(dq.cwiseAbs().maxCoeff(), 2.0 * M_PI / 180.0 + 1e-12);
    any_different = any_different || dq.cwiseAbs().maxCoeff() > 1e-3;
    EXPECT_EQ(a[c].initial_state.u, scenario.initial_state.u);
  }
  EXPECT_TRUE(any_different);
}

}  // namespace
}  // namespace srw
