// One sample of a campaign: its numbers depend on (seed, index) alone; a
// rerun is bit-identical; the outcomes that are not a success land in the
// record with their reason: a plan that fails (an unreachable target), an
// executed motion that is not clear, and a sample that throws.
#include <gtest/gtest.h>

#include "campaign/campaign_sample.hpp"
#include "tests/support/wall_time.hpp"

namespace srw {
namespace {

const std::string kExecute = SRW_TEST_DATA_DIR "/campaign/short_execute.yaml";
const std::string kUnreachable = SRW_TEST_DATA_DIR "/campaign/unreachable_plan.yaml";

nlohmann::json withoutWallTime(nlohmann::json record) {
  record.erase("wall_time_s");
  return record;
}

TEST(SampleSeed, DependsOnSeedAndIndexAlone) {
  EXPECT_EQ(sampleSeed(7, 3), sampleSeed(7, 3));
  EXPECT_NE(sampleSeed(7, 3), sampleSeed(7, 4));
  EXPECT_NE(sampleSeed(7, 3), sampleSeed(8, 3));
  EXPECT_NE(sampleSeed(0, 1), sampleSeed(1, 0));
}

TEST(DrawSample, IsAFunctionOfTheIndexWithinTheBounds) {
  const Campaign campaign = loadCampaignFile(kExecute);
  const SampleDraw a = drawSample(campaign, 2), b = drawSample(campaign, 2), c = drawSample(campaign, 3);
  EXPECT_EQ(a.joint_angle_offsets, b.joint_angle_offsets);
  EXPECT_EQ(a.sensor_actuator.noise_seed, b.sensor_actuator.noise_seed);
  EXPECT_NE(a.joint_angle_offsets, c.joint_angle_offsets);
  const double bound = 0.2 * 3.14159265358979323846 / 180.0;
  EXPECT_LE(a.joint_angle_offsets.cwiseAbs().maxCoeff(), bound);
  ASSERT_EQ(a.sensor_actuator.torque_scale.size(), 3 + campaign.model.nj);
  EXPECT_LE((a.sensor_actuator.torque_scale.array() - 1.0).abs().maxCoeff(), 0.05);
  // 0 .. 15 ms rounded to 5 ms periods.
  EXPECT_GE(a.sensor_actuator.delay_periods, 0);
  EXPECT_LE(a.sensor_actuator.delay_periods, 3);
  EXPECT_EQ(a.sensor_actuator.delay_periods, static_cast<int>(std::lround(a.control_delay / 0.005)));
}

TEST(RunSample, RerunIsBitIdenticalAndDiffersBetweenSamples) {
  const Campaign campaign = loadCampaignFile(kExecute);
  const nlohmann::json a = runSample(campaign, 1), b = runSample(campaign, 1), c = runSample(campaign, 2);
  EXPECT_EQ(withoutWallTime(a).dump(), withoutWallTime(b).dump());
  EXPECT_NE(a["figures"].dump(), c["figures"].dump());
  EXPECT_EQ(a["sample"], 1);
  EXPECT_EQ(a["seed"].get<std::uint64_t>(), sampleSeed(campaign.seed, 1));
  EXPECT_EQ(a["execution"]["status"], "completed");
  // The campaign sets no settling criterion (1 s of the paper's manoeuvre
  // does not settle): limits, peak torque and self-clearance are judged.
  EXPECT_EQ(a["outcome"], "success") << a.dump(2);
}

TEST(RunSample, ExecutedMotionNotClearIsAFailureWithItsReason) {
  Campaign campaign = loadCampaignFile(kExecute);
  campaign.criteria.margin = 0.5;  // the stowed arms are closer than this to the base
  const nlohmann::json r = runSample(campaign, 0);
  EXPECT_EQ(r["outcome"], "failure");
  EXPECT_NE(std::find(r["failed"].begin(), r["failed"].end(), "clearance"), r["failed"].end()) << r.dump(2);
  EXPECT_NE(r["reason"].get<std::string>().find("clearance"), std::string::npos);
}

TEST(RunSample, ASampleThatThrowsIsRecordedWithTheReason) {
  Campaign campaign = loadCampaignFile(kExecute);
  // Past the file's validation: a torque scale that turns an actuator
  // around, which the executor refuses (it throws inside the sample).
  campaign.dispersions.torque_scale_error->lower = -3.0;
  campaign.dispersions.torque_scale_error->upper = -2.0;
  const nlohmann::json r = runSample(campaign, 0);
  EXPECT_EQ(r["outcome"], "error");
  EXPECT_NE(r["reason"].get<std::string>().find("torque_scale"), std::string::npos) << r.dump(2);
  EXPECT_EQ(r["sample"], 0);
}

TEST(RunSample, OverItsTimeBudgetIsRecordedAsTimedOut) {
  Campaign campaign = loadCampaignFile(kExecute);
  campaign.sample_time_budget = 1e-9;
  const nlohmann::json r = runSample(campaign, 0);
  EXPECT_EQ(r["outcome"], "timed_out");
  EXPECT_NE(r["reason"].get<std::string>().find("time budget"), std::string::npos) << r.dump(2);
}

TEST(RunSample, APlanThatFailsIsRecordedWithThePlannerStatus) {
  Campaign campaign = loadCampaignFile(kUnreachable);
  campaign.planner.time_budget = testing::wallTimeBudget(campaign.planner.time_budget);
  const nlohmann::json r = runSample(campaign, 0);
  EXPECT_EQ(r["outcome"], "failure");
  EXPECT_EQ(r["plan"]["status"], "unreachable") << r.dump(2);
  EXPECT_EQ(r["failed"], nlohmann::json::array({"plan"}));
  EXPECT_FALSE(r.contains("execution"));
}

}  // namespace
}  // namespace srw
