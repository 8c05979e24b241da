// Issue 11, defect 3: SIGINT or SIGTERM at any moment ends every app
// cleanly. Each app is killed at seeded random moments over its run; after
// each kill: the exit code is 130 (SIGINT) or 143 (SIGTERM), or 0/1 when
// the run finished first; nothing of the run is left beside the output
// (no *.partial.*, *.old.*, *.tmp.*); and the existing output directory is
// either intact (its sentinel file unchanged) or, when the run finished,
// the complete new output.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/output_file.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"

extern char** environ;

namespace srw {
namespace {

namespace fs = std::filesystem;

struct Kill {
  int signal_number;
  double delay;  // [s] after the start
};

struct Outcome {
  bool exited = false;
  int exit_code = -1;
  int term_signal = 0;
};

// Starts `command` with its output discarded; 0 when it cannot be started.
pid_t spawnQuietly(const std::vector<std::string>& command) {
  std::vector<char*> argv;
  for (const std::string& word : command) argv.push_back(const_cast<char*>(word.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return spawned == 0 ? pid : 0;
}

Outcome runAndKill(const std::vector<std::string>& command, const Kill& kill) {
  const pid_t pid = spawnQuietly(command);
  Outcome outcome;
  if (pid == 0) return outcome;
  std::this_thread::sleep_for(std::chrono::duration<double>(kill.delay));
  ::kill(pid, kill.signal_number);
  int status = 0;
  waitpid(pid, &status, 0);
  outcome.exited = WIFEXITED(status);
  outcome.exit_code = outcome.exited ? WEXITSTATUS(status) : -1;
  outcome.term_signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  return outcome;
}

// Wall time of one complete run of `command` [s].
double completeRunTime(const std::vector<std::string>& command) {
  const auto began = std::chrono::steady_clock::now();
  const pid_t pid = spawnQuietly(command);
  if (pid == 0) return 0.0;
  int status = 0;
  waitpid(pid, &status, 0);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
}

// Wall time from spawning the app to its exit after parsing `--help` [s]:
// the start-up (loading the executable and its libraries, static
// initialisers) before main can install the signal thread. A signal in that
// window ends any program by the default action, so the kills are placed
// after it. The start-up is 0.1 s in Release on an idle machine but 0.3-0.6 s
// under AddressSanitizer on a loaded one (measured, `make sanitize`); the
// worst of three runs is taken.
double startUpTime(const std::string& executable) {
  double worst = 0.0;
  for (int i = 0; i < 3; ++i) worst = std::max(worst, completeRunTime({executable, "--help"}));
  return worst;
}

// The output of an earlier run: the workbench's marker and a sentinel.
void makeEarlierOutput(const fs::path& dir) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / kOutputMarker) << "earlier run\n";
  std::ofstream(dir / "sentinel.txt") << "earlier output\n";
}

std::vector<std::string> leftovers(const fs::path& parent) {
  std::vector<std::string> found;
  for (const auto& entry : fs::directory_iterator(parent)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".partial.") != std::string::npos || name.find(".old.") != std::string::npos ||
        name.find(".tmp.") != std::string::npos)
      found.push_back(name);
  }
  return found;
}

// Kills `command` (its output directory `output`) `count` times at seeded
// moments in [S, max(S, min(max_delay, 0.8 T))], S twice the start-up time
// (at least 0.1 s) and T the wall time of a complete run, both measured
// first (so the kills land inside the run, after main has started, on a fast
// machine and a slow one alike), alternating SIGINT and SIGTERM; returns how
// many kills arrived while the app was still running. A kill that finds the
// run finished (its runs vary with the load of the other test beside it)
// is checked as such, and drawn again, up to three times, from the window's
// earlier half.
int killBattery(const std::vector<std::string>& command, const fs::path& output, const std::string& new_file,
                unsigned seed, int count, double max_delay) {
  makeEarlierOutput(output);
  const double earliest = std::max(0.1, 2.0 * startUpTime(command[0]));
  const double complete = completeRunTime(command);
  std::mt19937 random(seed);
  double latest = std::max(earliest + 0.01, std::min(max_delay, 0.8 * complete));
  int interrupted = 0;
  for (int i = 0; i < count; ++i) {
    for (int attempt = 0; attempt < 4; ++attempt) {
      makeEarlierOutput(output);
      const Kill kill{i % 2 == 0 ? SIGINT : SIGTERM, std::uniform_real_distribution<double>(earliest, latest)(random)};
      const Outcome outcome = runAndKill(command, kill);
      SCOPED_TRACE(command[0] + " killed by signal " + std::to_string(kill.signal_number) + " at " +
                   std::to_string(kill.delay) + " s");
      EXPECT_TRUE(outcome.exited) << "died of signal " << outcome.term_signal;
      EXPECT_TRUE(leftovers(output.parent_path()).empty()) << leftovers(output.parent_path()).front();
      if (outcome.exit_code == 128 + kill.signal_number) {
        ++interrupted;
        EXPECT_EQ(testing::readFile(output / "sentinel.txt"), "earlier output\n") << "the earlier output was touched";
        EXPECT_FALSE(fs::exists(output / new_file));
        break;
      }
      // Finished before the signal: the complete new output replaced the old.
      EXPECT_TRUE(outcome.exit_code == 0 || outcome.exit_code == 1) << "exit " << outcome.exit_code;
      EXPECT_TRUE(fs::exists(output / new_file));
      EXPECT_FALSE(fs::exists(output / "sentinel.txt"));
      latest = std::max(earliest + 0.01, earliest + 0.5 * (latest - earliest));
    }
  }
  return interrupted;
}

const std::string kApps = SRW_APPS_DIR;
const std::string kData = SRW_DATA_DIR;

TEST(Signals, SrexecKilledAnywhereLeavesNothingAndTheOldOutputIntact) {
  const testing::TemporaryDirectory dir("signals_srexec");
  const fs::path out = fs::path(dir.path()) / "out";
  const int interrupted = killBattery({kApps + "/srexec", kData + "/scenarios/paper.yaml", "--output", out.string(),
                                       "--quiet"},
                                      out, "summary.json", 11, 6, 2.0);
  EXPECT_GE(interrupted, 3);
}

TEST(Signals, SrmodelDriftKilledAnywhereLeavesNothing) {
  const testing::TemporaryDirectory dir("signals_srmodel");
  const fs::path out = fs::path(dir.path()) / "out";
  const int interrupted = killBattery({kApps + "/srmodel", kData + "/robots/he2013.yaml", "--state",
                                       kData + "/states/paper_initial.yaml", "--drift", "60", "--output",
                                       out.string(), "--quiet"},
                                      out, "drift.csv", 12, 4, 1.5);
  EXPECT_GE(interrupted, 2);
}

TEST(Signals, SrtuneKilledAnywhereLeavesNothing) {
  const testing::TemporaryDirectory dir("signals_srtune");
  const fs::path out = fs::path(dir.path()) / "out";
  const fs::path tuning = fs::path(dir.path()) / "quick.yaml";
  std::ofstream(tuning) << "format: srw-tuning/1\nparameters: {K: grouped, Lambda: grouped}\n"
                           "bounds: {K: [0.5, 10], Lambda: [0.5, 20]}\n"
                           "search: {global: none, local: LN_BOBYQA, max_evaluations: 6, max_wall_time: 3, "
                           "threads: 2, seed: 1}\nbound: {time_optimal: false}\n";
  const int interrupted = killBattery({kApps + "/srtune", kData + "/scenarios/paper.yaml", "--tuning",
                                       tuning.string(), "--output", out.string(), "--quiet"},
                                      out, "report.json", 13, 4, 3.0);
  EXPECT_GE(interrupted, 2);
}

TEST(Signals, SrplanKilledAnywhereLeavesNothing) {
  const testing::TemporaryDirectory dir("signals_srplan");
  const fs::path out = fs::path(dir.path()) / "out";
  const int interrupted = killBattery({kApps + "/srplan", kData + "/targets/capture_reference.yaml", "--robot",
                                       kData + "/robots/he2013.yaml", "--start", kData + "/states/paper_initial.yaml",
                                       "--output", out.string(), "--quiet", "--time-budget", "3"},
                                      out, "report.json", 14, 4, 2.5);
  EXPECT_GE(interrupted, 2);
}

}  // namespace
}  // namespace srw
