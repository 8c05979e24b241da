#include "core/yaml_field.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace srw {

YamlField::YamlField(YAML::Node node, std::string path, std::shared_ptr<const std::string> file)
    : node_(std::move(node)), path_(std::move(path)), file_(std::move(file)) {}

void YamlField::fail(const std::string& problem) const { throw InputError(*file_, path_, problem); }

bool YamlField::has(const std::string& key) const {
  return node_.IsMap() && node_[key] && !node_[key].IsNull();
}

YamlField YamlField::operator[](const std::string& key) const {
  if (!node_.IsMap()) fail("expected a map with the key '" + key + "'");
  const std::string child = path_.empty() ? key : path_ + "." + key;
  if (node_[key] && node_[key].IsNull()) throw InputError(*file_, child, "has no value");
  if (!has(key)) throw InputError(*file_, child, "missing (required)");
  return YamlField(node_[key], child, file_);
}

std::optional<YamlField> YamlField::optional(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return (*this)[key];
}

YamlField YamlField::at(std::size_t index) const {
  if (!node_.IsSequence()) fail("expected a sequence");
  return YamlField(node_[index], path_ + "[" + std::to_string(index) + "]", file_);
}

std::size_t YamlField::size() const {
  if (!node_.IsSequence()) fail("expected a sequence");
  return node_.size();
}

double YamlField::number() const {
  if (!node_.IsScalar()) fail("expected a number");
  double value = 0.0;
  const std::string text = node_.Scalar();
  // yaml-cpp reads .nan/.inf as well as plain text; reject both kinds.
  try {
    value = node_.as<double>();
  } catch (const YAML::Exception&) {
    char* end = nullptr;
    errno = 0;
    const double parsed = std::strtod(text.c_str(), &end);
    if (!text.empty() && end == text.c_str() + text.size() && errno == ERANGE && std::abs(parsed) > 1.0)
      fail("'" + text + "' overflows a double (the largest is about 1.8e308)");
    fail("expected a number, got '" + text + "'");
  }
  if (!std::isfinite(value)) {
    // `1e400` parses to inf: say that it overflowed, not that it was inf.
    const bool spelled_special = text.find_first_of("nN") != std::string::npos || text.find("inf") != std::string::npos ||
                                 text.find("Inf") != std::string::npos || text.find("INF") != std::string::npos;
    if (!spelled_special) fail("'" + text + "' overflows a double (the largest is about 1.8e308)");
    fail("must be a finite number, got '" + text + "'");
  }
  return value;
}

namespace {
std::string shortNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}
}  // namespace

double YamlField::numberWithin(double min, double max, const char* unit) const {
  const double value = number();
  if (!(value >= min && value <= max))
    fail("must be in [" + shortNumber(min) + ", " + shortNumber(max) + "] " + unit + ", got " + node_.Scalar() +
         " (beyond the workbench's limits, core/input_bounds.hpp)");
  return value;
}

Vec3 YamlField::vec3Within(double max_abs, const char* unit) const {
  const Vec3 v = vec3();
  for (int i = 0; i < 3; ++i) at(static_cast<std::size_t>(i)).numberWithin(-max_abs, max_abs, unit);
  return v;
}

double YamlField::positiveNumber() const {
  const double value = number();
  if (!(value > 0.0)) fail("must be positive, got " + node_.Scalar());
  return value;
}

double YamlField::nonNegativeNumber() const {
  const double value = number();
  if (value < 0.0) fail("must not be negative, got " + node_.Scalar());
  return value;
}

int YamlField::integer() const {
  const double value = number();
  if (value != std::floor(value) || std::abs(value) > 1e9) fail("expected an integer");
  return static_cast<int>(value);
}

bool YamlField::boolean() const {
  try {
    return node_.as<bool>();
  } catch (const YAML::Exception&) {
    fail("expected true or false");
  }
}

std::string YamlField::string() const {
  if (!node_.IsScalar()) fail("expected a string");
  return node_.Scalar();
}

std::vector<double> YamlField::numbers(int expected_size) const {
  if (!node_.IsSequence()) fail("expected a sequence of numbers");
  if (expected_size >= 0 && static_cast<int>(node_.size()) != expected_size)
    fail("expected " + std::to_string(expected_size) + " numbers, got " + std::to_string(node_.size()));
  std::vector<double> values;
  for (std::size_t i = 0; i < node_.size(); ++i) values.push_back(at(i).number());
  return values;
}

Vec3 YamlField::vec3() const {
  const std::vector<double> v = numbers(3);
  return Vec3(v[0], v[1], v[2]);
}

void YamlField::allowOnly(std::initializer_list<const char*> allowed) const {
  if (!node_.IsMap()) fail("expected a map");
  std::set<std::string> seen;
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    // yaml-cpp keeps both entries of a repeated key and reads the first:
    // a silent surprise, so refuse it.
    if (!seen.insert(key).second)
      throw InputError(*file_, path_.empty() ? key : path_ + "." + key, "duplicate key");
    bool known = false;
    for (const char* name : allowed) known = known || key == name;
    if (!known) {
      std::string list;
      for (const char* name : allowed) list += std::string(list.empty() ? "" : ", ") + name;
      throw InputError(*file_, path_.empty() ? key : path_ + "." + key,
                       "unknown key (expected one of: " + list + ")");
    }
  }
}

void checkFormat(const YamlField& root, const std::string& expected, FormatHeader header) {
  if (header == FormatHeader::Optional && !root.has("format")) return;
  const YamlField format = root["format"];
  if (format.string() != expected)
    format.fail("unsupported format '" + format.string() + "' (expected " + expected + ")");
}

YamlField loadYamlFile(const std::string& file_name) {
  auto file = std::make_shared<const std::string>(file_name);
  std::error_code error;
  if (std::filesystem::is_directory(file_name, error))
    throw InputError(file_name, "", "is a directory, not a file");
  std::ifstream stream(file_name);
  if (!stream) throw InputError(file_name, "", "cannot open the file");
  std::stringstream text;
  text << stream.rdbuf();
  try {
    if (text.str().find_first_not_of(" \t\r\n") == std::string::npos)
      throw InputError(file_name, "", "the file is empty (expected a YAML map at the top level)");
    YAML::Node root = YAML::Load(text.str());
    if (!root.IsMap()) throw InputError(file_name, "", "expected a YAML map at the top level");
    return YamlField(root, "", file);
  } catch (const YAML::Exception& e) {
    throw InputError(file_name, "",
                     "malformed YAML at line " + std::to_string(e.mark.line + 1) + ", column " +
                         std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
}

}  // namespace srw
