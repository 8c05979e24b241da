#pragma once
/// @file
/// Output that is never left half-written, never silently replaces what the
/// workbench did not write, and is cleaned up on SIGINT/SIGTERM: write to a
/// temporary name beside the target, then rename (atomic on one file system).
///
/// Every temporary (a file being written, a staging directory) is registered
/// while it exists; abandonPendingOutputs() removes them all, for the apps'
/// signal handler (apps/support/app_main.hpp).
#include <stdexcept>
#include <string>
#include <vector>

namespace srw {

/// What a commit means for the run: one piece of a run that goes on (model
/// files exported before a drift simulation), or the run's result, after
/// which a signal no longer interrupts it (abandonPendingOutputs).
enum class OutputCommit { part_of_the_run, completes_the_run };

/// Writes `content` to `path` atomically; throws std::runtime_error naming
/// the path when it cannot. A `.csv` text is checked for infinities first
/// (requireFiniteCsv); a `.json` path is refused (std::logic_error): JSON
/// goes through writeJsonAtomically, which checks the numbers before they
/// are spelled (nlohmann::json spells NaN and infinity `null`, so a text
/// check after the fact cannot see them).
void writeFileAtomically(const std::string& path, const std::string& content);

/// One file of a run's result: where, and its text.
struct OutputText {
  std::string path;
  std::string content;
};

/// Writes the run's result files that live outside a StagedDirectory (an
/// exported model, a page): each checked as writeFileAtomically does and
/// written to a temporary, then all moved into place together, so a signal
/// finds either none of them replaced or all (and with
/// OutputCommit::completes_the_run, the run complete). Throws as
/// writeFileAtomically, leaving no temporary (a rename that fails part-way,
/// which the checks before any work make unlikely, leaves the files before
/// it replaced; the error names the file); a path named twice is bad input
/// (std::invalid_argument).
void writeFilesAtomically(const std::vector<OutputText>& files, OutputCommit meaning);

namespace detail {
/// writeFileAtomically without the file-type checks (for writeJsonAtomically).
void writeTextAtomically(const std::string& path, const std::string& content);
}  // namespace detail

/// The file every StagedDirectory puts in its directory: an existing output
/// directory without it (and not empty) was not written by the workbench and
/// is never replaced without `force`.
constexpr const char* kOutputMarker = ".srw-output";

/// Checks, before any work, that `path` can become an output directory: not
/// empty, not the file-system root, its parent an existing writable
/// directory, `path` itself absent, an empty directory, or a directory with
/// the workbench's marker (anything else only with `force`; a regular file
/// never). Throws std::invalid_argument (exit 2) naming `option` and the path.
void checkOutputDirectory(const std::string& path, bool force, const std::string& option = "--output");

/// The same for one output file: its parent an existing writable directory,
/// `path` not a directory.
void checkOutputFile(const std::string& path, const std::string& option);

/// Removes every temporary output of this process not yet moved into place,
/// and blocks any later commit (the process is about to end); returns true.
/// Safe to call from a thread other than the one writing (it waits for a
/// commit under way to finish, so an output is either the old or the new
/// one). Once the run's result is in place (a commit with
/// OutputCommit::completes_the_run) there is nothing to abandon: it returns
/// false and blocks nothing, and the caller lets the run finish, so that an
/// exit code of "interrupted" never stands over a complete new output.
bool abandonPendingOutputs();

}  // namespace srw

namespace srw {

/// An output directory that appears complete or not at all: files are
/// written into a temporary sibling (`path()`), and `commit()` replaces the
/// final directory with it. Destroyed uncommitted, it removes the temporary.
class StagedDirectory {
 public:
  /// Creates the staging directory (with the marker file); call
  /// checkOutputDirectory first to refuse a bad path before the work.
  explicit StagedDirectory(std::string final_path);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  /// Where to write now.
  const std::string& path() const { return staging_; }
  /// `path()/name`
  std::string file(const std::string& name) const { return staging_ + "/" + name; }
  /// Moves the staged directory into place (replacing an earlier one).
  void commit(OutputCommit meaning);
  const std::string& finalPath() const { return final_; }

 private:
  std::string final_, staging_;
  bool committed_ = false;
};

/// A value about to be written is NaN or infinite: an internal failure
/// (exit 3) naming the quantity, never a silent `null` or `inf`.
class NonFiniteOutput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws NonFiniteOutput naming `what` and the JSON path of the first
/// non-finite number in `value` (any nlohmann::json; templated so that core
/// does not depend on the JSON library).
template <typename Json>
void requireFiniteJson(const Json& value, const std::string& what, const std::string& path = "") {
  if (value.is_number_float()) {
    const double number = value.template get<double>();
    if (!(number - number == 0.0))
      throw NonFiniteOutput(what + ": " + (path.empty() ? "the value" : path) + " is " + std::to_string(number) +
                            " (not finite); nothing written");
  } else if (value.is_object()) {
    for (auto it = value.begin(); it != value.end(); ++it)
      requireFiniteJson(it.value(), what, path.empty() ? it.key() : path + "." + it.key());
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) requireFiniteJson(value[i], what, path + "[" + std::to_string(i) + "]");
  }
}

/// The one way the workbench spells JSON (files and standard output):
/// `value.dump(indent)` after requireFiniteJson, so a NaN or infinity is an
/// error (exit 3) naming `what` and the field, never a silent `null`. A
/// `null` the caller put there itself (a quantity that does not apply: no
/// torque limit, never settled) is written as such. `indent` < 0: compact.
template <typename Json>
std::string finiteJsonText(const Json& value, const std::string& what, int indent = 2) {
  requireFiniteJson(value, what);
  return value.dump(indent);
}

/// Writes `value` as pretty JSON (finiteJsonText, named by the file name)
/// to `path` atomically; nothing is written when a number is not finite.
template <typename Json>
void writeJsonAtomically(const std::string& path, const Json& value) {
  const std::size_t slash = path.find_last_of('/');
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  detail::writeTextAtomically(path, finiteJsonText(value, name) + "\n");
}

/// Throws NonFiniteOutput naming `what`, the column (from the header line)
/// and the row of the first field spelled inf or -inf in a CSV text.
/// (`nan` is allowed: the history writer spells "not computed" so.)
void requireFiniteCsv(const std::string& csv, const std::string& what);

}  // namespace srw
