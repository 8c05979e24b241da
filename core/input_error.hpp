#pragma once
/// @file
/// The one error type for bad input, in every format (robot, state, target,
/// trajectory, scenario, gains, tuning files): it names the file, the field
/// and what is wrong, so every app can print it and exit 2.
///
/// A check that does not know the file (validateScenario on a Scenario built
/// in code, validateTuningSettings) throws it with the field alone; the
/// loader that does know adds it with inFile(). ScenarioError and
/// TuningSettingsError are this type under the names their headers used.
/// It is a std::invalid_argument: misuse and bad input alike.
#include <stdexcept>
#include <string>

namespace srw {

class InputError : public std::invalid_argument {
 public:
  InputError(std::string file, std::string field, std::string problem)
      : std::invalid_argument(compose(file, field, problem)),
        file_(std::move(file)),
        field_(std::move(field)),
        problem_(std::move(problem)) {}
  /// A problem of a setting whose file is not known here.
  InputError(std::string field, std::string problem) : InputError("", std::move(field), std::move(problem)) {}

  /// The file, or "" when the thrower did not know it.
  const std::string& file() const { return file_; }
  /// Field path such as `arms[1].links[3].inertia` (indices from 0); empty
  /// when the problem is the whole file.
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

  /// This error in `file`, its field under `field_prefix` (e.g. "tuning.");
  /// an error that already names its file is returned as it is.
  InputError inFile(const std::string& file, const std::string& field_prefix = "") const {
    if (!file_.empty()) return *this;
    return InputError(file, field_prefix + field_, problem_);
  }

 private:
  static std::string compose(const std::string& file, const std::string& field, const std::string& problem) {
    return (file.empty() ? "" : file + ": ") + (field.empty() ? "" : field + ": ") + problem;
  }
  std::string file_, field_, problem_;
};

}  // namespace srw
