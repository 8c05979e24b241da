// The view page's data, without a browser: decimation keeps the closest
// approaches, the data block survives hostile text, bad input is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "collision/clearance.hpp"
#include "tests/support/reference_robot.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"
#include "view/scene_view.hpp"

namespace srw {
namespace {

nlohmann::json pageData(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"srview-data\">";
  const std::size_t begin = html.find(open);
  EXPECT_NE(begin, std::string::npos);
  const std::size_t end = html.find("</script>", begin);
  return nlohmann::json::parse(html.substr(begin + open.size(), end - begin - open.size()));
}

TEST(Decimation, KeepsStrideEndsAndRequiredSamples) {
  const std::vector<int> kept = decimatedSamples(10000, 100, {4321, 9998, -5, 20000});
  ASSERT_FALSE(kept.empty());
  EXPECT_EQ(kept.front(), 0);
  EXPECT_EQ(kept.back(), 9999);
  EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
  EXPECT_TRUE(std::binary_search(kept.begin(), kept.end(), 4321));
  EXPECT_TRUE(std::binary_search(kept.begin(), kept.end(), 9998));
  EXPECT_LE(kept.size(), 100u + 3u);  // the stride's 100, the last, the two required
  EXPECT_TRUE(std::binary_search(kept.begin(), kept.end(), 100));  // stride 100
  EXPECT_EQ(decimatedSamples(5, 100, {}), (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_THROW(decimatedSamples(5, 1, {}), std::invalid_argument);
}

// A random walk of arm 1's joints: wherever its arm-arm clearance is
// smallest, that instant must be in the page even when only a few of the
// 400 instants are kept.
TEST(ViewPage, DecimationKeepsTheClosestApproach) {
  const Model& model = testing::referenceRobot();
  std::mt19937 random(14);
  std::normal_distribution<double> step(0.0, 0.03);
  ConfigurationSamples samples;
  VecX q = testing::stowedState().q;
  for (int k = 0; k < 400; ++k) {
    for (int j = 0; j < 7; ++j) q[7 + model.arms[0].first_joint + j] += step(random);
    samples.time.push_back(0.05 * k);
    samples.q.push_back(q);
  }
  const CollisionModel cm(model);
  CollisionData cd(cm);
  int closest = -1;
  double smallest = INFINITY;
  for (int k = 0; k < 400; ++k) {
    const double d = clearance(cm, cd, samples.q[k]).category(PairCategory::ArmArm).distance;
    if (d < smallest) smallest = d, closest = k;
  }
  ViewScene scene;
  scene.samples = samples;
  ViewOptions options;
  options.max_frames = 10;
  const ViewPage page = viewPage(model, scene, options);
  EXPECT_EQ(page.samples, 400);
  EXPECT_LE(page.frames, 10 + 1 + kPairCategoryCount + 1);
  const nlohmann::json data = pageData(page.html);
  ASSERT_EQ(static_cast<int>(data["frames_data"].size()), page.frames);
  bool found = false;
  for (const auto& f : data["frames_data"])
    if (std::abs(f["time"].get<double>() - samples.time[closest]) < 1e-12) {
      found = true;
      int arm_arm = -1;
      for (std::size_t c = 0; c < data["categories"].size(); ++c)
        if (data["categories"][c]["name"] == "arm-arm") arm_arm = static_cast<int>(c);
      ASSERT_GE(arm_arm, 0);
      EXPECT_NEAR(f["closest"][arm_arm]["distance"].get<double>(), smallest, 1e-5);
    }
  EXPECT_TRUE(found) << "the arm-arm closest approach at t = " << samples.time[closest] << " s was decimated away";
}

TEST(ViewPage, TitleCannotBreakOutOfTheDataBlock) {
  const Model& model = testing::referenceRobot();
  ViewScene scene;
  scene.title = "</script><script>alert(1)</script>";
  scene.samples.time = {0.0};
  scene.samples.q = {testing::stowedState().q};
  const ViewPage page = viewPage(model, scene);
  EXPECT_EQ(page.html.find("</script><script>alert(1)"), std::string::npos);  // inside the data: <\/script>
  EXPECT_EQ(pageData(page.html)["title"], scene.title);
}

TEST(ViewPage, RefusesAnEmptyHistoryAndWrongSizes) {
  const Model& model = testing::referenceRobot();
  ViewScene scene;
  EXPECT_THROW(viewPage(model, scene), std::invalid_argument);
  scene.samples.time = {0.0};
  scene.samples.q = {VecX::Zero(5)};
  EXPECT_THROW(viewPage(model, scene), std::invalid_argument);
}

TEST(SrviewCli, BadInputIsExitTwoAndWritesNothing) {
  testing::TemporaryDirectory dir("srview_cli");
  const std::string page = dir.file("page.html");
  const std::string robot = SRW_DATA_DIR "/robots/he2013.yaml";
  auto run = [&](const std::vector<std::string>& args) { return testing::runCommand(SRW_APPS_DIR "/srview", args, dir.path()); };
  auto missing = run({robot, "--trajectory", dir.file("absent.csv"), "--output", page});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("absent.csv"), std::string::npos) << missing.err;
  EXPECT_EQ(run({robot, "--output", page}).exit_code, 2);  // neither --trajectory nor --state
  const std::string bad_csv = dir.write("bad.csv", "time,arm1/link1\n0,0\n");
  auto incomplete = run({robot, "--trajectory", bad_csv, "--output", page});
  EXPECT_EQ(incomplete.exit_code, 2);
  EXPECT_NE(incomplete.err.find("bad.csv"), std::string::npos) << incomplete.err;
  EXPECT_FALSE(std::filesystem::exists(page));
  auto ok = run({robot, "--state", SRW_DATA_DIR "/states/paper_initial.yaml", "--output", page});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_TRUE(std::filesystem::exists(page));
}

}  // namespace
}  // namespace srw
