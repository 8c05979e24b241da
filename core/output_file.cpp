#include "core/output_file.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

namespace srw {
namespace {

namespace fs = std::filesystem;

// Temporaries of this process not yet in place. The mutex is held across
// each commit's renames, and for good by abandonPendingOutputs.
std::mutex& pendingMutex() {
  static std::mutex mutex;
  return mutex;
}
std::set<std::string>& pendingPaths() {
  static std::set<std::string> paths;
  return paths;
}
// Set, under the mutex, by the commit of the run's result.
bool& runComplete() {
  static bool complete = false;
  return complete;
}
void unregisterPending(const std::string& path) {
  std::lock_guard<std::mutex> lock(pendingMutex());
  pendingPaths().erase(path);
}

[[noreturn]] void refuse(const std::string& option, const std::string& path, const std::string& problem) {
  throw std::invalid_argument(option + " '" + path + "': " + problem);
}

void checkParent(const std::string& path, const std::string& option) {
  const fs::path parent = fs::absolute(fs::path(path)).parent_path();
  std::error_code error;
  if (!fs::is_directory(parent, error)) refuse(option, path, "the parent directory " + parent.string() + " does not exist");
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    refuse(option, path, "the parent directory " + parent.string() + " is not writable");
}

std::string withoutTrailingSlashes(std::string path) {
  while (path.size() > 1 && path.back() == '/') path.pop_back();
  return path;
}

}  // namespace

void checkOutputDirectory(const std::string& given, bool force, const std::string& option) {
  if (given.empty()) refuse(option, given, "empty path");
  const std::string path = withoutTrailingSlashes(given);
  const fs::path absolute = fs::absolute(fs::path(path)).lexically_normal();
  if (absolute == absolute.root_path() || path == "." || path == "..")
    refuse(option, given, "refusing to replace " + absolute.string() + " (give a directory to create)");
  checkParent(path, option);
  std::error_code error;
  const fs::file_status status = fs::symlink_status(path, error);
  if (!fs::exists(status)) return;
  if (!fs::is_directory(status)) refuse(option, given, "exists and is not a directory");
  if (fs::exists(fs::path(path) / kOutputMarker) || fs::is_empty(path, error) || force) return;
  refuse(option, given,
         "an existing directory the workbench did not write (no " + std::string(kOutputMarker) +
             " marker); it would be replaced: give --force, or another path");
}

void checkOutputFile(const std::string& path, const std::string& option) {
  if (path.empty()) refuse(option, path, "empty path");
  std::error_code error;
  if (fs::is_directory(path, error)) refuse(option, path, "is a directory; give a file name");
  if (path.back() == '/') refuse(option, path, "names a directory; give a file name");
  checkParent(path, option);
}

bool abandonPendingOutputs() {
  pendingMutex().lock();  // never unlocked once anything is abandoned: no commit may follow
  if (runComplete()) {
    pendingMutex().unlock();
    return false;
  }
  // The other threads (and a plotting child process) keep running while
  // this removes their staging: a file created between remove_all's listing
  // and its rmdir leaves the directory behind (seen: srtune killed while
  // writing its plots). So until it is gone, for up to a second; once it
  // is, nothing can create a file in it again.
  for (const std::string& path : pendingPaths()) {
    for (int attempt = 0; attempt < 200; ++attempt) {
      std::error_code ignored;
      fs::remove_all(path, ignored);
      if (!fs::exists(fs::symlink_status(path, ignored))) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  pendingPaths().clear();
  return true;
}

namespace {

// The checks every text file gets before it is written.
void checkFileText(const std::string& path, const std::string& content) {
  const fs::path extension = fs::path(path).extension();
  if (extension == ".json")
    throw std::logic_error(path + ": JSON is written by writeJsonAtomically (it checks that every number is finite)");
  if (extension == ".csv") requireFiniteCsv(content, fs::path(path).filename().string());
}

// Writes `content` to a registered temporary beside `path`; returns its name.
std::string writeTemporary(const std::string& path, const std::string& content) {
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  std::ofstream out;
  {
    // Created under the lock: once abandonPendingOutputs has removed the
    // registered names it holds the lock for good, so no file can appear
    // after its removal.
    std::lock_guard<std::mutex> lock(pendingMutex());
    pendingPaths().insert(temporary);
    out.open(temporary, std::ios::binary | std::ios::trunc);
    if (!out) {
      pendingPaths().erase(temporary);
      throw std::runtime_error(path + ": cannot open for writing");
    }
  }
  out << content;
  out.flush();
  if (!out) {
    std::remove(temporary.c_str());
    unregisterPending(temporary);
    throw std::runtime_error(path + ": write failed");
  }
  return temporary;
}

// Renames each temporary to its path; the caller holds the mutex. On a
// failure the temporaries not yet moved are removed and the error names the
// path.
void moveIntoPlace(const std::vector<std::pair<std::string, std::string>>& temporary_and_path) {
  std::string failure;
  for (const auto& [temporary, path] : temporary_and_path) {
    std::error_code error;
    if (failure.empty()) fs::rename(temporary, path, error);
    if (!failure.empty() || error) std::remove(temporary.c_str());
    if (error) failure = path + ": cannot rename into place: " + error.message();
    pendingPaths().erase(temporary);
  }
  if (!failure.empty()) throw std::runtime_error(failure);
}

}  // namespace

void writeFileAtomically(const std::string& path, const std::string& content) {
  checkFileText(path, content);
  detail::writeTextAtomically(path, content);
}

void detail::writeTextAtomically(const std::string& path, const std::string& content) {
  const std::string temporary = writeTemporary(path, content);
  std::lock_guard<std::mutex> lock(pendingMutex());
  moveIntoPlace({{temporary, path}});
}

void writeFilesAtomically(const std::vector<OutputText>& files, OutputCommit meaning) {
  for (std::size_t i = 0; i < files.size(); ++i) {
    checkFileText(files[i].path, files[i].content);
    for (std::size_t j = 0; j < i; ++j)
      if (fs::weakly_canonical(files[j].path) == fs::weakly_canonical(files[i].path))
        throw std::invalid_argument(files[i].path + ": named for two outputs");
  }
  std::vector<std::pair<std::string, std::string>> temporary_and_path;
  try {
    for (const OutputText& file : files) temporary_and_path.emplace_back(writeTemporary(file.path, file.content), file.path);
  } catch (...) {
    for (const auto& written : temporary_and_path) {
      std::remove(written.first.c_str());
      unregisterPending(written.first);
    }
    throw;
  }
  std::lock_guard<std::mutex> lock(pendingMutex());
  moveIntoPlace(temporary_and_path);
  if (meaning == OutputCommit::completes_the_run) runComplete() = true;
}

void requireFiniteCsv(const std::string& csv, const std::string& what) {
  const std::size_t header_end = csv.find('\n');
  std::size_t row = 0, column = 0, start = header_end == std::string::npos ? csv.size() : header_end + 1;
  for (std::size_t i = start; i <= csv.size(); ++i) {
    if (i < csv.size() && csv[i] != ',' && csv[i] != '\n') continue;
    const std::string field = csv.substr(start, i - start);
    if (field == "inf" || field == "-inf" || field == "+inf" || field == "Infinity" || field == "-Infinity") {
      // Name the column from the header.
      std::string name = "column " + std::to_string(column + 1);
      std::size_t from = 0;
      for (std::size_t c = 0; c <= column && from <= header_end; ++c) {
        const std::size_t to = std::min(csv.find(',', from), header_end);
        if (c == column) name = csv.substr(from, to - from);
        from = to + 1;
      }
      throw NonFiniteOutput(what + ": " + name + " at data row " + std::to_string(row + 1) + " is " + field +
                            " (not finite); nothing written");
    }
    start = i + 1;
    if (i < csv.size() && csv[i] == '\n') {
      ++row;
      column = 0;
    } else {
      ++column;
    }
  }
}

}  // namespace srw

namespace srw {

StagedDirectory::StagedDirectory(std::string final_path) : final_(withoutTrailingSlashes(std::move(final_path))) {
  staging_ = final_ + ".partial." + std::to_string(::getpid());
  std::error_code error;
  {
    // Registered before it exists: a signal in between leaves nothing.
    std::lock_guard<std::mutex> lock(pendingMutex());
    pendingPaths().insert(staging_);
    fs::remove_all(staging_, error);
    fs::create_directories(staging_, error);
  }
  if (error) {
    unregisterPending(staging_);
    throw std::runtime_error(final_ + ": cannot create the output directory: " + error.message());
  }
  std::ofstream(fs::path(staging_) / kOutputMarker) << "written by the space-robot workbench; "
                                                      "the directory is replaced by the next run\n";
}

StagedDirectory::~StagedDirectory() {
  if (committed_) return;
  std::error_code error;
  fs::remove_all(staging_, error);
  unregisterPending(staging_);
}

void StagedDirectory::commit(OutputCommit meaning) {
  std::lock_guard<std::mutex> lock(pendingMutex());
  std::error_code error;
  const std::string old = final_ + ".old." + std::to_string(::getpid());
  std::error_code absent;  // set when there is nothing there: not an error
  const bool existed = fs::exists(fs::symlink_status(final_, absent));
  if (existed) fs::rename(final_, old, error);
  if (error) throw std::runtime_error(final_ + ": cannot replace the output directory: " + error.message());
  fs::rename(staging_, final_, error);
  if (error) {
    std::error_code ignored;
    if (existed) fs::rename(old, final_, ignored);  // put the earlier output back
    throw std::runtime_error(final_ + ": cannot move the output into place: " + error.message());
  }
  if (existed) fs::remove_all(old, error);
  pendingPaths().erase(staging_);
  committed_ = true;
  if (meaning == OutputCommit::completes_the_run) runComplete() = true;
}

}  // namespace srw
