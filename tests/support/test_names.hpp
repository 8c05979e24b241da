#pragma once
// GoogleTest parameter names from data files: the file's stem with every
// character GoogleTest does not accept in a name replaced by '_'.
#include <cctype>
#include <filesystem>
#include <string>

namespace srw::testing {

inline std::string testNameOfFile(const std::string& file) {
  std::string name = std::filesystem::path(file).stem().string();
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

}  // namespace srw::testing
