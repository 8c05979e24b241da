// srcampaign end to end on a short execute-only campaign (seconds): the
// records are the same with 1 and 2 threads and under `mpirun -np 2` (when
// the build has MPI); `--sample i` reproduces record i; a campaign killed
// at a random moment, or cut mid-record, and resumed gives the summary of
// an uninterrupted run; bad files exit 2 naming file and field, nothing
// written.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"

namespace srw {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kApp = SRW_APPS_DIR "/srcampaign";
const std::string kExecute = SRW_TEST_DATA_DIR "/campaign/short_execute.yaml";

testing::CommandResult run(const std::vector<std::string>& arguments) {
  const testing::TemporaryDirectory scratch("srcampaign_log");
  return testing::runCommand(kApp, arguments, scratch.path());
}

// Records by sample index, without the wall times (the machine's).
std::map<int, std::string> records(const std::string& dir) {
  std::map<int, std::string> out;
  std::ifstream in(dir + "/records.jsonl");
  for (std::string line; std::getline(in, line);) {
    json r = json::parse(line);
    r.erase("wall_time_s");
    out[r["sample"].get<int>()] = r.dump();
  }
  return out;
}

json summary(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  json s = json::parse(in);
  s.erase("timing");
  return s;
}

double reference_seconds = 0.0;  // the wall time of the uninterrupted run

// One uninterrupted reference run, shared by the tests.
const std::string& referenceRun() {
  static const testing::TemporaryDirectory dir("srcampaign_reference");
  static const std::string out = [] {
    const std::string o = dir.file("threads1");
    const auto start = std::chrono::steady_clock::now();
    const testing::CommandResult r = run({kExecute, "--output", o, "--threads", "1", "--quiet"});
    reference_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return o;
  }();
  return out;
}

TEST(SrcampaignCli, ReferenceRunHasEveryRecordAndASummary) {
  const std::string& dir = referenceRun();
  const auto r = records(dir);
  ASSERT_EQ(r.size(), 24u);
  for (int i = 0; i < 24; ++i) EXPECT_EQ(r.count(i), 1u) << i;
  const json s = summary(dir);
  EXPECT_EQ(s["completed"], 24);
  EXPECT_EQ(s["success"]["count"].get<int>() + s["outcomes"]["failure"].get<int>() + s["outcomes"]["error"].get<int>() +
                s["outcomes"]["timed_out"].get<int>(),
            24);
  EXPECT_TRUE(fs::exists(dir + "/summary.md"));
  EXPECT_TRUE(fs::exists(dir + "/samples.csv"));
}

TEST(SrcampaignCli, TwoThreadsGiveTheSameRecordsAndSummary) {
  const testing::TemporaryDirectory dir("srcampaign_threads");
  const std::string out = dir.file("threads2");
  const testing::CommandResult r = run({kExecute, "--output", out, "--threads", "2", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(records(out), records(referenceRun()));
  EXPECT_EQ(summary(out), summary(referenceRun()));
}

TEST(SrcampaignCli, TwoWorkerProcessesGiveTheSameRecordsAndSummary) {
  const testing::TemporaryDirectory dir("srcampaign_processes");
  const std::string out = dir.file("processes2");
  const testing::CommandResult r = run({kExecute, "--output", out, "--processes", "2", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(records(out), records(referenceRun()));
  EXPECT_EQ(summary(out), summary(referenceRun()));
}

TEST(SrcampaignCli, MpiTwoRanksGiveTheSameRecordsAndSummary) {
#ifndef SRW_MPIEXEC
  GTEST_SKIP() << "built without MPI";
#else
  const testing::TemporaryDirectory dir("srcampaign_mpi");
  const std::string out = dir.file("mpi2");
  // As CI runs: as root, on a machine with fewer cores than ranks perhaps.
  // A hung job (an MPI that never finalises) fails the test instead of CI.
  std::string environment = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ";
#ifdef SRW_SANITIZED_BUILD
  // Open MPI 4.1 leaves ~20 kB allocated at MPI_Finalize, mostly from its
  // MCA plugins, which it unloads before LeakSanitizer reports: their frames
  // are "<unknown module>", so no suppression can match them. The ranks
  // therefore run without leak detection (ASan's and UBSan's other checks
  // stay on); srcampaign's own code is leak-checked by the thread and
  // process runs above, which share every line but the MPI transport.
  environment += "ASAN_OPTIONS=detect_leaks=0 ";
#endif
  const std::string command = environment + "timeout 300 " + testing::shellQuoted(SRW_MPIEXEC) +
                              " -np 2 --oversubscribe " + testing::shellQuoted(kApp);
  const testing::CommandResult r =
      testing::runCommand("sh", {"-c", command + " \"$@\"", "sh", kExecute, "--output", out, "--threads", "1", "--quiet"},
                          dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(records(out), records(referenceRun()));
  EXPECT_EQ(summary(out), summary(referenceRun()));
#endif
}

TEST(SrcampaignCli, SampleAloneReproducesItsRecord) {
  const testing::TemporaryDirectory dir("srcampaign_sample");
  const std::string out = dir.file("sample4");
  const testing::CommandResult r = run({kExecute, "--sample", "4", "--output", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(out + "/record.json");
  json record = json::parse(in);
  record.erase("wall_time_s");
  EXPECT_EQ(record.dump(), records(referenceRun()).at(4));
  // srexec's outputs of the run.
  EXPECT_TRUE(fs::exists(out + "/history.csv"));
  EXPECT_TRUE(fs::exists(out + "/summary.json"));
}

TEST(SrcampaignCli, CutMidRecordThenResumedGivesTheSameSummary) {
  const testing::TemporaryDirectory dir("srcampaign_cut");
  const std::string out = dir.file("cut");
  fs::create_directories(out);
  // Two complete records and half of a third, as a process killed while
  // writing leaves them.
  std::ifstream in(referenceRun() + "/records.jsonl");
  std::string a, b, c;
  std::getline(in, a);
  std::getline(in, b);
  std::getline(in, c);
  std::ofstream(out + "/records.jsonl") << a << "\n" << b << "\n" << c.substr(0, c.size() / 2);
  fs::copy_file(referenceRun() + "/campaign.yaml", out + "/campaign.yaml");
  const testing::CommandResult r = run({kExecute, "--output", out, "--resume", "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("2 samples done, 22 to run"), std::string::npos) << r.err;
  EXPECT_EQ(records(out), records(referenceRun()));
  EXPECT_EQ(summary(out), summary(referenceRun()));
}

TEST(SrcampaignCli, KilledAtARandomMomentThenResumedGivesTheSameSummary) {
  const testing::TemporaryDirectory dir("srcampaign_kill");
  const std::string out = dir.file("killed");
  referenceRun();
  // A moment inside a complete run's time on this machine (fixed limits
  // would let a fast machine finish first).
  std::mt19937_64 random(20261221);
  const double moment = std::uniform_real_distribution<double>(0.1, 0.9)(random) * reference_seconds;
  const testing::CommandResult killed = testing::runCommand(
      "timeout", {"-s", "KILL", std::to_string(moment), kApp, kExecute, "--output", out, "--threads", "1", "--quiet"},
      dir.path());
  const testing::CommandResult resumed = run({kExecute, "--output", out, "--resume", "--threads", "2", "--quiet"});
  ASSERT_EQ(resumed.exit_code, 0) << "killed after " << moment << " s (exit " << killed.exit_code << "): " << resumed.err;
  EXPECT_EQ(records(out), records(referenceRun()));
  EXPECT_EQ(summary(out), summary(referenceRun()));
}

// The planning modes: two samples of the reference campaign planned and
// executed by two worker processes; --sample 1 alone gives record 1 bit for
// bit (the planner, the executor with its noise, the verification).
TEST(SrcampaignCli, PlannedSamplesInProcessesEqualTheSampleAlone) {
  const testing::TemporaryDirectory dir("srcampaign_plan");
  const std::string campaign = SRW_DATA_DIR "/campaigns/reference_capture.yaml";
  const std::string out = dir.file("plan"), one = dir.file("one");
  const testing::CommandResult r = run({campaign, "--samples", "2", "--output", out, "--processes", "2", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto planned = records(out);
  ASSERT_EQ(planned.size(), 2u);
  const json record = json::parse(planned.at(1));
  EXPECT_EQ(record["plan"]["status"], "success") << record.dump(2);
  EXPECT_EQ(record["execution"]["status"], "completed") << record.dump(2);
  const testing::CommandResult s = run({campaign, "--sample", "1", "--output", one, "--quiet"});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  std::ifstream in(one + "/record.json");
  json alone = json::parse(in);
  alone.erase("wall_time_s");
  EXPECT_EQ(alone.dump(), planned.at(1));
  EXPECT_TRUE(fs::exists(one + "/trajectory.csv"));
  EXPECT_TRUE(fs::exists(one + "/plan_report.json"));
}

TEST(SrcampaignCli, ARunWithRecordsIsNotOverwrittenWithoutResume) {
  const testing::CommandResult r = run({kExecute, "--output", referenceRun(), "--quiet"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
}

TEST(SrcampaignCli, BadCampaignExitsTwoNamingFileAndField) {
  const testing::TemporaryDirectory dir("srcampaign_bad");
  const std::string file = dir.write("bad.yaml", "format: srw-campaign/1\nmode: execute_only\nsamples: -4\nbase: {}\n");
  const std::string out = dir.file("never");
  const testing::CommandResult r = run({file, "--output", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("samples"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace srw
