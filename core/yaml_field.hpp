#pragma once
/// @file
/// Reading YAML input with errors that name the file and the field path.
/// Every loader of the workbench (robot, state, scenario, target files) reads
/// through this, so all of them report bad input the same way.
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/input_error.hpp"
#include "core/model.hpp"

namespace srw {

/// A node of a YAML document together with where it came from.
class YamlField {
 public:
  YamlField(YAML::Node node, std::string path, std::shared_ptr<const std::string> file);

  const std::string& path() const { return path_; }
  const std::string& file() const { return *file_; }
  const YAML::Node& node() const { return node_; }

  bool has(const std::string& key) const;
  /// Required member of a map; throws InputError "missing" when absent.
  YamlField operator[](const std::string& key) const;
  std::optional<YamlField> optional(const std::string& key) const;
  /// Element of a sequence.
  YamlField at(std::size_t index) const;
  /// Number of elements of a sequence (throws unless it is one).
  std::size_t size() const;
  bool isSequence() const { return node_.IsSequence(); }

  double number() const;           ///< a finite number
  double positiveNumber() const;   ///< finite and > 0
  double nonNegativeNumber() const;
  int integer() const;
  bool boolean() const;
  std::string string() const;
  /// A sequence of finite numbers; with expected_size >= 0 its length is checked.
  std::vector<double> numbers(int expected_size = -1) const;
  Vec3 vec3() const;
  /// A finite number in [min, max]; the message names the limits and
  /// `unit` (see core/input_bounds.hpp for the workbench's limits).
  double numberWithin(double min, double max, const char* unit) const;
  /// Three numbers each with |v_i| <= max_abs.
  Vec3 vec3Within(double max_abs, const char* unit) const;
  /// Throws on any key not in `allowed` (catches typos early).
  void allowOnly(std::initializer_list<const char*> allowed) const;

  [[noreturn]] void fail(const std::string& problem) const;

 private:
  YAML::Node node_;
  std::string path_;
  std::shared_ptr<const std::string> file_;
};

/// Whether a format may omit its `format:` header (older files did).
enum class FormatHeader { Optional, Required };

/// The one format-header check: `format` at the top of `root` must be
/// `expected` (e.g. "srw-robot/1"); InputError naming the field otherwise.
void checkFormat(const YamlField& root, const std::string& expected, FormatHeader header);

/// Parses a YAML file; throws InputError when it cannot be read or parsed.
YamlField loadYamlFile(const std::string& file_name);

}  // namespace srw
