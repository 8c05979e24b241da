#pragma once
// Shared by the libFuzzer targets: each input is written to a file (the
// loaders read files) in a per-process scratch directory that mirrors data/
// (symbolic links), so a scenario's relative `robot: ../robots/he2013.yaml`
// and trajectory or gains files resolve as they do from data/scenarios/.
//
// A loader may only return or throw srw::InputError / std::invalid_argument
// (exit 2 in the apps); anything else escapes and libFuzzer reports it, as
// it does crashes, leaks and sanitizer findings.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "core/input_error.hpp"
#include "core/robot_file.hpp"

namespace srw::fuzz {

inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    namespace fs = std::filesystem;
    const fs::path root = fs::temp_directory_path() / ("srw_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(root / "scenarios");
    for (const auto& entry : fs::directory_iterator(SRW_DATA_DIR)) {
      if (entry.path().filename() == "scenarios") continue;
      std::error_code ignored;
      fs::create_directory_symlink(entry.path(), root / entry.path().filename(), ignored);
    }
    for (const auto& entry : fs::directory_iterator(fs::path(SRW_DATA_DIR) / "scenarios")) {
      std::error_code ignored;
      fs::create_symlink(entry.path(), root / "scenarios" / entry.path().filename(), ignored);
    }
    return root;
  }();
  // Removed when the fuzzer exits normally (a crash leaves it for the reproducer).
  static const struct Cleanup {
    ~Cleanup() {
      std::error_code ignored;
      std::filesystem::remove_all(dir, ignored);
    }
  } cleanup;
  return dir;
}

/// The input as a file beside the scenarios (replaced at every input).
inline std::string writeInput(const uint8_t* data, size_t size, const char* name) {
  const std::filesystem::path file = scratch() / "scenarios" / name;
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                static_cast<std::streamsize>(size));
  return file.string();
}

inline const Model& referenceRobot() {
  static const Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  return model;
}

/// Runs `load`; the expected rejections are swallowed.
template <typename Load>
int expectOnlyInputErrors(Load load) {
  try {
    load();
  } catch (const InputError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}

}  // namespace srw::fuzz
