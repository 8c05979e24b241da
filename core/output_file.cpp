#include "core/output_file.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

namespace srw {

void writeFileAtomically(const std::string& path, const std::string& content) {
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot open for writing");
    out << content;
    out.flush();
    if (!out) {
      std::remove(temporary.c_str());
      throw std::runtime_error(path + ": write failed");
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::remove(temporary.c_str());
    throw std::runtime_error(path + ": cannot rename into place: " + error.message());
  }
}

}  // namespace srw

namespace srw {

StagedDirectory::StagedDirectory(std::string final_path) : final_(std::move(final_path)) {
  while (final_.size() > 1 && final_.back() == '/') final_.pop_back();
  staging_ = final_ + ".partial." + std::to_string(::getpid());
  std::error_code error;
  std::filesystem::remove_all(staging_, error);
  std::filesystem::create_directories(staging_, error);
  if (error) throw std::runtime_error(final_ + ": cannot create the output directory: " + error.message());
}

StagedDirectory::~StagedDirectory() {
  if (committed_) return;
  std::error_code error;
  std::filesystem::remove_all(staging_, error);
}

void StagedDirectory::commit() {
  std::error_code error;
  const std::string old = final_ + ".old." + std::to_string(::getpid());
  const bool existed = std::filesystem::exists(final_);
  if (existed) std::filesystem::rename(final_, old, error);
  if (error) throw std::runtime_error(final_ + ": cannot replace the output directory: " + error.message());
  std::filesystem::rename(staging_, final_, error);
  if (error) throw std::runtime_error(final_ + ": cannot move the output into place: " + error.message());
  if (existed) std::filesystem::remove_all(old, error);
  committed_ = true;
}

}  // namespace srw
