// srplan --view and srexec --view write the page beside their other
// outputs: the plan of the reference capture and its execution, with the
// handles' frames, and the tools on their grasps at the end.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"

namespace srw {
namespace {

namespace fs = std::filesystem;

nlohmann::json pageData(const std::string& file) {
  const std::string html = testing::readFile(file);
  const std::string open = "<script type=\"application/json\" id=\"srview-data\">";
  const std::size_t begin = html.find(open);
  if (begin == std::string::npos) return {};
  const std::size_t end = html.find("</script>", begin);
  return nlohmann::json::parse(html.substr(begin + open.size(), end - begin - open.size()));
}

TEST(ViewOptions, PlanAndExecutionOfTheReferenceCaptureHaveViews) {
  if (!fs::exists(SRW_APPS_DIR "/srplan") || !fs::exists(SRW_APPS_DIR "/srexec")) GTEST_SKIP() << "srplan/srexec not built";
  testing::TemporaryDirectory dir("view_options");
  const std::string target = SRW_DATA_DIR "/targets/capture_reference.yaml";
  const testing::CommandResult plan = testing::runCommand(
      SRW_APPS_DIR "/srplan",
      {target, "--robot", SRW_DATA_DIR "/robots/he2013.yaml", "--start", SRW_DATA_DIR "/states/paper_initial.yaml",
       "--output", dir.file("plan"), "--quiet", "--view"},
      dir.path());
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const testing::CommandResult run = testing::runCommand(
      SRW_APPS_DIR "/srexec", {dir.file("plan/execute.yaml"), "--output", dir.file("run"), "--quiet", "--view-target", target},
      dir.path());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const std::string page : {dir.file("plan/view.html"), dir.file("run/view.html")}) {
    SCOPED_TRACE(page);
    const nlohmann::json data = pageData(page);
    ASSERT_FALSE(data.is_null());
    EXPECT_EQ(data["frames"].size(), 6u);  // grasp and pre-grasp of three handles
    ASSERT_GE(data["frames_data"].size(), 2u);
    const nlohmann::json& last = data["frames_data"].back();
    ASSERT_EQ(last["tool_errors"].size(), 3u);
    for (const auto& error : last["tool_errors"]) EXPECT_LT(error[0].get<double>(), 2e-3) << error;
    const nlohmann::json& first = data["frames_data"].front();
    for (const auto& error : first["tool_errors"]) EXPECT_GT(error[0].get<double>(), 0.5) << error;
  }
}

}  // namespace
}  // namespace srw
