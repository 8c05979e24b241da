// Campaign files: the shipped reference campaign loads with the dispersions
// it documents; bad files are refused with the file and the field; the
// distributions draw within their bounds with the right moments.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "campaign/campaign_file.hpp"
#include "tests/support/temporary_directory.hpp"

namespace srw {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;
const std::string kExecute = SRW_TEST_DATA_DIR "/campaign/short_execute.yaml";

TEST(CampaignFile, ReferenceCampaignHasItsDocumentedDispersions) {
  const Campaign c = loadCampaignFile(SRW_DATA_DIR "/campaigns/reference_capture.yaml");
  EXPECT_EQ(c.mode, CampaignMode::PlanAndExecute);
  ASSERT_TRUE(c.target.has_value());
  EXPECT_EQ(c.target->handles.size(), 3u);
  ASSERT_TRUE(c.dispersions.target_position && c.dispersions.target_attitude && c.dispersions.target_mass);
  EXPECT_DOUBLE_EQ(c.dispersions.target_position->sigma, 0.05);
  EXPECT_NEAR(c.dispersions.target_attitude->sigma, 2.0 * kDegree, 1e-15);
  EXPECT_DOUBLE_EQ(c.dispersions.target_mass->sigma, 0.1);
  EXPECT_DOUBLE_EQ(c.dispersions.angle_noise, 1e-4);
  // Default truncation: the mean -/+ 3 sigma.
  EXPECT_DOUBLE_EQ(c.dispersions.target_position->upper, 0.15);
  EXPECT_EQ(c.planner.threads, 1);
}

struct BadCase {
  std::string name, text, field;
};

const char* kHeader = "format: srw-campaign/1\nmode: execute_only\nsamples: 3\nbase: {scenario: SCENARIO}\n";

TEST(CampaignFile, BadFilesAreRefusedWithFileAndField) {
  const testing::TemporaryDirectory dir("srw_campaign_file");
  const std::string scenario = SRW_TEST_DATA_DIR "/control/short_paper.yaml";
  auto header = [&](const std::string& extra) {
    std::string h = kHeader;
    h.replace(h.find("SCENARIO"), 8, scenario);
    return h + extra;
  };
  const std::vector<BadCase> cases = {
      {"format", "format: srw-scenario/1\nsamples: 1\n", "format"},
      {"unknown_key", header("colour: red\n"), "colour"},
      {"mode", "format: srw-campaign/1\nmode: fly\nsamples: 1\nbase: {}\n", "mode"},
      {"samples", "format: srw-campaign/1\nmode: execute_only\nsamples: 0\nbase: {}\n", "samples"},
      {"missing_base", "format: srw-campaign/1\nmode: execute_only\nsamples: 2\n", "base"},
      {"distribution", header("dispersions: {start_attitude_deg: {distribution: cauchy, sigma: 1}}\n"),
       "dispersions.start_attitude_deg.distribution"},
      {"uniform_order", header("dispersions: {control_delay_s: {distribution: uniform, lower: 0.02, upper: 0.01}}\n"),
       "dispersions.control_delay_s.upper"},
      {"mean_outside",
       header("dispersions: {start_attitude_deg: {distribution: normal, sigma: 1, mean: 5, upper: 1}}\n"),
       "dispersions.start_attitude_deg"},
      {"negative_delay",
       header("dispersions: {control_delay_s: {distribution: uniform, lower: -0.01, upper: 0.01}}\n"),
       "dispersions.control_delay_s"},
      {"scale_below_minus_one",
       header("dispersions: {torque_scale_error: {distribution: uniform, lower: -1.5, upper: 0}}\n"),
       "dispersions.torque_scale_error"},
      {"target_in_execute_only", header("dispersions: {target_position_m: {distribution: normal, sigma: 0.1}}\n"),
       "dispersions.target_position_m"},
      {"noise_negative", header("dispersions: {angle_noise_rad: -1}\n"), "dispersions.angle_noise_rad"},
      {"settling_negative", header("criteria: {max_settling_time: -1}\n"), "criteria.max_settling_time"},
      {"sigma_not_number", header("dispersions: {start_attitude_deg: {distribution: normal, sigma: wide}}\n"),
       "dispersions.start_attitude_deg.sigma"},
  };
  for (const BadCase& c : cases) {
    const std::string file = dir.write(c.name + ".yaml", c.text);
    try {
      loadCampaignFile(file);
      ADD_FAILURE() << c.name << ": accepted";
    } catch (const InputError& error) {
      EXPECT_EQ(error.file(), file) << c.name << ": " << error.what();
      EXPECT_EQ(error.field(), c.field) << c.name << ": " << error.what();
    }
  }
}

TEST(Distribution, TruncatedNormalStaysInItsBoundsWithItsMoments) {
  std::mt19937_64 random(2024);
  Distribution d;
  d.kind = Distribution::Kind::Normal;
  d.mean = 1.0;
  d.sigma = 2.0;
  d.lower = -1.0;  // mean - sigma
  d.upper = 3.0;   // mean + sigma
  const int n = 20000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = d.sample(random);
    ASSERT_GE(x, d.lower);
    ASSERT_LE(x, d.upper);
    sum += x;
    sum2 += (x - 1.0) * (x - 1.0);
  }
  // Truncated to mean -/+ sigma: variance sigma^2 (1 - 2 phi(1) / (2 Phi(1) - 1)).
  const double phi1 = std::exp(-0.5) / std::sqrt(2.0 * 3.14159265358979323846);
  const double mass = std::erf(1.0 / std::sqrt(2.0));
  const double variance = 4.0 * (1.0 - 2.0 * phi1 / mass);
  EXPECT_NEAR(sum / n, 1.0, 5.0 * std::sqrt(variance / n));
  EXPECT_NEAR(sum2 / n, variance, 0.03 * variance);

  Distribution u;
  u.kind = Distribution::Kind::Uniform;
  u.lower = 2.0;
  u.upper = 5.0;
  double usum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = u.sample(random);
    ASSERT_GE(x, 2.0);
    ASSERT_LE(x, 5.0);
    usum += x;
  }
  EXPECT_NEAR(usum / n, 3.5, 5.0 * std::sqrt(0.75 / n));  // variance (b - a)^2 / 12
}

TEST(CampaignFile, ExecuteOnlyTestCampaignLoads) {
  const Campaign c = loadCampaignFile(kExecute);
  EXPECT_EQ(c.mode, CampaignMode::ExecuteOnly);
  ASSERT_TRUE(c.scenario.has_value());
  EXPECT_EQ(c.samples, 24);
  EXPECT_FALSE(c.target.has_value());
}

}  // namespace
}  // namespace srw
