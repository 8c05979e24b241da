#pragma once
/// @file
/// The one error type for bad input files: it names the file, the field and
/// what is wrong, so every app can print it and exit non-zero.
#include <stdexcept>
#include <string>

namespace srw {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string field, std::string problem)
      : std::runtime_error(compose(file, field, problem)),
        file_(std::move(file)),
        field_(std::move(field)),
        problem_(std::move(problem)) {}

  const std::string& file() const { return file_; }
  /// Field path such as `arms[1].links[3].inertia` (indices from 0); empty
  /// when the problem is the whole file.
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  static std::string compose(const std::string& file, const std::string& field,
                             const std::string& problem) {
    return file + ": " + (field.empty() ? "" : field + ": ") + problem;
  }
  std::string file_, field_, problem_;
};

}  // namespace srw
