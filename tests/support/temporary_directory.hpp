#pragma once
// A scratch directory for one test, removed afterwards. ctest runs test
// processes in parallel, so the name carries the process id and a counter:
// two tests never share files.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace srw::testing {

class TemporaryDirectory {
 public:
  explicit TemporaryDirectory(const std::string& stem = "srw_test") {
    static int count = 0;
    path_ = std::filesystem::temp_directory_path() /
            (stem + "_" + std::to_string(::getpid()) + "_" + std::to_string(++count));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TemporaryDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;

  std::string path() const { return path_.string(); }
  /// `path()/name`
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  /// Writes `content` to `path()/name` and returns that path.
  std::string write(const std::string& name, const std::string& content) const {
    std::ofstream(file(name)) << content;
    return file(name);
  }

 private:
  std::filesystem::path path_;
};

}  // namespace srw::testing
