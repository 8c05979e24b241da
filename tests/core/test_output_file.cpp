// core/output_file: staged output directories (marker, replacement only of
// the workbench's own output, nothing left on failure), the output-path
// checks the apps run before any work, the non-finite guards, and the one
// CSV table reader (core/csv_table.hpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/csv_table.hpp"
#include "core/input_error.hpp"
#include "core/output_file.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"

namespace srw {
namespace {

namespace fs = std::filesystem;

TEST(StagedDirectory, CommitsWithTheMarkerAndReplacesOnlyAfterCompletion) {
  const testing::TemporaryDirectory dir("staged");
  const std::string out = (fs::path(dir.path()) / "out").string();
  {
    StagedDirectory staged(out);
    writeFileAtomically(staged.file("a.txt"), "first\n");
    EXPECT_FALSE(fs::exists(out));  // nothing visible before the commit
    staged.commit(OutputCommit::part_of_the_run);  // the other would stay set for the process
  }
  EXPECT_TRUE(fs::exists(fs::path(out) / kOutputMarker));
  EXPECT_EQ(testing::readFile(fs::path(out) / "a.txt"), "first\n");
  {
    StagedDirectory staged(out);
    writeFileAtomically(staged.file("b.txt"), "second\n");
    // Abandoned (an exception, say): the earlier output stays as it was.
  }
  EXPECT_EQ(testing::readFile(fs::path(out) / "a.txt"), "first\n");
  EXPECT_FALSE(fs::exists(fs::path(out) / "b.txt"));
  for (const auto& entry : fs::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().filename(), "out") << "left behind: " << entry.path();
}

// What the apps' signal thread sees (apps/support/app_main.hpp). Each case
// runs in a child process: abandoning blocks every later commit for good.
TEST(StagedDirectory, ASignalAbandonsWhatIsPendingUntilTheRunsResultIsInPlace) {
  const testing::TemporaryDirectory dir("staged_signal");
  const std::string sample = (fs::path(dir.path()) / "sample").string();
  const std::string result = (fs::path(dir.path()) / "result").string();
  // A run that goes on after a commit: the next staging is removed, the
  // committed piece kept, and the signal ends the run.
  EXPECT_EXIT(
      {
        ::alarm(10);  // a lock left held would hang the child: end it instead
        StagedDirectory piece(sample);
        writeFileAtomically(piece.file("a.txt"), "piece\n");
        piece.commit(OutputCommit::part_of_the_run);
        StagedDirectory next(result);
        writeFileAtomically(next.file("b.txt"), "next\n");
        const bool abandoned = abandonPendingOutputs();
        const bool staging_gone = !fs::exists(next.path());
        const bool piece_kept = testing::readFile(fs::path(sample) / "a.txt") == "piece\n";
        std::_Exit(abandoned && staging_gone && piece_kept ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
  EXPECT_FALSE(fs::exists(result));
  // Once the result is in place there is nothing to abandon, and nothing
  // is blocked: the run finishes as it would have.
  EXPECT_EXIT(
      {
        ::alarm(10);  // a lock left held would hang the child: end it instead
        StagedDirectory out(result);
        writeFileAtomically(out.file("b.txt"), "result\n");
        out.commit(OutputCommit::completes_the_run);
        if (abandonPendingOutputs()) std::_Exit(2);  // and every later write would block
        writeFileAtomically(result + "/late.txt", "not blocked\n");
        std::_Exit(testing::readFile(fs::path(result) / "b.txt") == "result\n" ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
  EXPECT_EQ(testing::readFile(fs::path(result) / "late.txt"), "not blocked\n");
}

// Result files outside a staged directory (srmodel's exports, srview's
// page): checked first, then moved into place together.
TEST(ResultFiles, AreWrittenTogetherOrNotAtAll) {
  const testing::TemporaryDirectory dir("result_files");
  const std::string a = dir.file("robot.urdf"), b = dir.file("robot.srdf");
  std::ofstream(a) << "earlier\n";
  // One bad file (JSON must go through the guarded writer): neither written.
  EXPECT_THROW(writeFilesAtomically({{a, "new a\n"}, {dir.file("c.json"), "{}"}}, OutputCommit::part_of_the_run),
               std::logic_error);
  EXPECT_EQ(testing::readFile(a), "earlier\n");
  // The same file named for two outputs (through another spelling): bad input.
  EXPECT_THROW(writeFilesAtomically({{a, "x"}, {dir.path() + "/./robot.urdf", "y"}}, OutputCommit::part_of_the_run),
               std::invalid_argument);
  EXPECT_EQ(testing::readFile(a), "earlier\n");
  // A file that cannot be written (its directory is missing): the one
  // written before it is taken back, and nothing is left.
  EXPECT_THROW(writeFilesAtomically({{a, "new a\n"}, {dir.file("missing/robot.mjcf"), "x"}},
                                    OutputCommit::part_of_the_run),
               std::runtime_error);
  EXPECT_EQ(testing::readFile(a), "earlier\n");
  for (const auto& entry : fs::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path(), a) << "left behind: " << entry.path();
  writeFilesAtomically({{a, "new a\n"}, {b, "new b\n"}}, OutputCommit::part_of_the_run);
  EXPECT_EQ(testing::readFile(a), "new a\n");
  EXPECT_EQ(testing::readFile(b), "new b\n");
  for (const auto& entry : fs::directory_iterator(dir.path()))
    EXPECT_TRUE(entry.path() == a || entry.path() == b) << "left behind: " << entry.path();
  // As the run's result, they complete it (in a child: it stays set).
  EXPECT_EXIT(
      {
        ::alarm(10);  // a lock left held would hang the child: end it instead
        writeFilesAtomically({{a, "result\n"}}, OutputCommit::completes_the_run);
        std::_Exit(abandonPendingOutputs() ? 1 : 0);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST(OutputPaths, RefusedBeforeAnyWork) {
  const testing::TemporaryDirectory dir("output_paths");
  auto refused = [](const std::string& path, bool force, const std::string& words) {
    try {
      checkOutputDirectory(path, force);
      ADD_FAILURE() << path << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refused("", false, "empty path");
  refused("/", true, "refusing to replace /");
  refused("//", true, "refusing to replace /");
  refused((fs::path(dir.path()) / "missing" / "out").string(), false, "does not exist");
  std::ofstream(fs::path(dir.path()) / "file") << "x";
  refused((fs::path(dir.path()) / "file").string(), true, "not a directory");
  fs::create_directories(fs::path(dir.path()) / "theirs");
  std::ofstream(fs::path(dir.path()) / "theirs" / "notes.txt") << "x";
  refused((fs::path(dir.path()) / "theirs").string(), false, "--force");
  EXPECT_NO_THROW(checkOutputDirectory((fs::path(dir.path()) / "theirs").string(), true));
  fs::create_directories(fs::path(dir.path()) / "empty");
  EXPECT_NO_THROW(checkOutputDirectory((fs::path(dir.path()) / "empty").string(), false));
  EXPECT_NO_THROW(checkOutputDirectory((fs::path(dir.path()) / "new").string(), false));
  fs::create_directories(fs::path(dir.path()) / "ours");
  std::ofstream(fs::path(dir.path()) / "ours" / kOutputMarker) << "x";
  std::ofstream(fs::path(dir.path()) / "ours" / "history.csv") << "x";
  EXPECT_NO_THROW(checkOutputDirectory((fs::path(dir.path()) / "ours").string(), false));
  EXPECT_THROW(checkOutputFile(dir.path(), "--export-mjcf"), std::invalid_argument);
  EXPECT_THROW(checkOutputFile((fs::path(dir.path()) / "missing" / "x.xml").string(), "--export-mjcf"), std::invalid_argument);
  EXPECT_NO_THROW(checkOutputFile((fs::path(dir.path()) / "x.xml").string(), "--export-mjcf"));
}

TEST(NonFiniteOutput, JsonNamesThePathOfTheFirstNonFiniteNumber) {
  nlohmann::json value = {{"kinetic_energy", 1.0}, {"Q_N", {0.0, 1.0, 2.0}}};
  EXPECT_NO_THROW(requireFiniteJson(value, "evaluation"));
  value["Q_N"][2] = std::numeric_limits<double>::infinity();
  try {
    requireFiniteJson(value, "evaluation");
    ADD_FAILURE() << "inf accepted";
  } catch (const NonFiniteOutput& e) {
    EXPECT_NE(std::string(e.what()).find("Q_N[2]"), std::string::npos) << e.what();
  }
  value["Q_N"][2] = 2.0;
  value["kinetic_energy"] = std::nan("");
  EXPECT_THROW(requireFiniteJson(value, "evaluation"), NonFiniteOutput);
}

TEST(NonFiniteOutput, CsvWritesRefuseInfinityNamingColumnAndRow) {
  const testing::TemporaryDirectory dir("finite_csv");
  const std::string file = (fs::path(dir.path()) / "history.csv").string();
  try {
    writeFileAtomically(file, "time_s,V,x\n0,1,2\n0.01,inf,3\n");
    ADD_FAILURE() << "inf written";
  } catch (const NonFiniteOutput& e) {
    EXPECT_NE(std::string(e.what()).find("V at data row 2"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(file));
  EXPECT_THROW(writeFileAtomically(file, "a,b\n1,-inf\n"), NonFiniteOutput);
  // `nan` is the history's spelling of "not computed" (e.g. momenta skipped).
  EXPECT_NO_THROW(writeFileAtomically(file, "a,b\n1,nan\n"));
}

TEST(NonFiniteOutput, JsonFilesGoThroughTheOneGuardedWriter) {
  const testing::TemporaryDirectory dir("finite_json");
  const std::string file = (fs::path(dir.path()) / "summary.json").string();
  nlohmann::json value = {{"status", "completed"}, {"lyapunov", {{"V_final", 0.5}}}, {"settling_time_s", nullptr}};
  // A null the caller wrote (a figure that does not apply) stays a null.
  writeJsonAtomically(file, value);
  EXPECT_EQ(nlohmann::json::parse(testing::readFile(file)), value);
  // NaN and infinity: nlohmann::json would print `null`; the writer refuses,
  // names the file and the field, and leaves the earlier file as it was.
  for (const double bad : {std::numeric_limits<double>::infinity(), std::nan("")}) {
    nlohmann::json broken = value;
    broken["lyapunov"]["V_final"] = bad;
    try {
      writeJsonAtomically(file, broken);
      ADD_FAILURE() << bad << " written";
    } catch (const NonFiniteOutput& e) {
      EXPECT_NE(std::string(e.what()).find("summary.json: lyapunov.V_final is"), std::string::npos) << e.what();
    }
    EXPECT_EQ(nlohmann::json::parse(testing::readFile(file)), value);
    EXPECT_THROW(finiteJsonText(broken, "stdout"), NonFiniteOutput);
  }
  for (const auto& entry : fs::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().filename(), "summary.json") << "left behind: " << entry.path();
  // The unchecked text writer refuses JSON files: no JSON bypasses the check.
  EXPECT_THROW(writeFileAtomically((fs::path(dir.path()) / "report.json").string(), "{\"a\": null}\n"),
               std::logic_error);
  EXPECT_FALSE(fs::exists(fs::path(dir.path()) / "report.json"));
  EXPECT_EQ(finiteJsonText(nlohmann::json{{"a", 1.5}}, "x", -1), "{\"a\":1.5}");
}

TEST(CsvTable, OneReaderForTrailingCommasCommentsAndRangeErrors) {
  const CsvTable table = parseCsvTable("# comment\n\ntime, a ,b\n0,1,2\n# another\n1,3,4\n", "t.csv");
  ASSERT_EQ(table.header.fields, (std::vector<std::string>{"time", "a", "b"}));
  EXPECT_EQ(table.header.line, 3);
  ASSERT_EQ(table.rows.size(), 2u);
  EXPECT_EQ(table.rows[1].line, 6);
  EXPECT_EQ(csvNumber(table, table.rows[1], 2), 4.0);
  // A trailing comma is a trailing empty field: the row has 4 fields, not 3.
  EXPECT_THROW(parseCsvTable("a,b,c\n1,2,3,\n", "t.csv"), InputError);
  const CsvTable bad = parseCsvTable("a,b\n1e400,nan\n1,\n", "t.csv");
  auto message = [&](std::size_t row, std::size_t column) {
    try {
      csvNumber(bad, bad.rows[row], column);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(0, 0).find("overflows"), std::string::npos) << message(0, 0);
  EXPECT_NE(message(0, 1).find("finite"), std::string::npos) << message(0, 1);
  EXPECT_NE(message(1, 1).find("expected a finite number"), std::string::npos) << message(1, 1);
  EXPECT_NE(message(0, 0).find("line 2, column 'a'"), std::string::npos) << message(0, 0);
}

}  // namespace
}  // namespace srw
