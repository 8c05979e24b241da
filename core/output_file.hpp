#pragma once
/// @file
/// Output that is never left half-written: write to a temporary name beside
/// the target, then rename (atomic on one file system).
#include <string>

namespace srw {

/// Writes `content` to `path` atomically; throws std::runtime_error naming
/// the path when it cannot.
void writeFileAtomically(const std::string& path, const std::string& content);

}  // namespace srw

namespace srw {

/// An output directory that appears complete or not at all: files are
/// written into a temporary sibling (`path()`), and `commit()` replaces the
/// final directory with it. Destroyed uncommitted, it removes the temporary.
class StagedDirectory {
 public:
  explicit StagedDirectory(std::string final_path);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  /// Where to write now.
  const std::string& path() const { return staging_; }
  /// `path()/name`
  std::string file(const std::string& name) const { return staging_ + "/" + name; }
  /// Moves the staged directory into place (replacing an earlier one).
  void commit();
  const std::string& finalPath() const { return final_; }

 private:
  std::string final_, staging_;
  bool committed_ = false;
};

}  // namespace srw
