// Issue 11: no app writes a JSON text any other way than through the one
// guarded writer (core/output_file.hpp: finiteJsonText, writeJsonAtomically),
// which refuses NaN and infinity (exit 3) instead of nlohmann::json's silent
// `null`. The writer itself refuses `.json` files given to the unchecked
// writeFileAtomically (tests/core/test_output_file.cpp); this test checks
// the sources: `.dump(` (nlohmann's serialiser) appears nowhere else.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace srw {
namespace {

namespace fs = std::filesystem;

TEST(JsonSingleWriter, NoSourceSerialisesJsonOutsideTheGuardedWriter) {
  const fs::path root = fs::path(SRW_DATA_DIR).parent_path();
  const fs::path writer = root / "core" / "output_file.hpp";
  std::vector<std::string> offenders;
  int files = 0;
  for (const char* folder : {"apps", "core", "control", "planning", "collision", "view", "campaign"}) {
    if (!fs::exists(root / folder)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / folder)) {
      const std::string extension = entry.path().extension().string();
      if (!entry.is_regular_file() || (extension != ".cpp" && extension != ".hpp")) continue;
      ++files;
      if (fs::equivalent(entry.path(), writer)) continue;
      std::ifstream in(entry.path());
      std::string line;
      for (int number = 1; std::getline(in, line); ++number)
        if (line.find(".dump(") != std::string::npos)
          offenders.push_back(fs::relative(entry.path(), root).string() + ":" + std::to_string(number) + ": " + line);
    }
  }
  EXPECT_GT(files, 50);  // the tree was found
  std::string list;
  for (const std::string& offender : offenders) list += offender + "\n";
  EXPECT_TRUE(offenders.empty()) << "JSON serialised outside core/output_file.hpp's guarded writer:\n" << list;
  // The writer is where the guard is.
  std::ifstream in(writer);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("requireFiniteJson(value, what);\n  return value.dump(indent);"), std::string::npos);
}

}  // namespace
}  // namespace srw
