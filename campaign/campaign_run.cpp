#include "campaign/campaign_run.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "campaign/campaign_sample.hpp"
#include "core/parallel.hpp"

namespace srw {

std::map<int, nlohmann::json> readRecords(const std::string& file, int samples) {
  std::map<int, nlohmann::json> records;
  std::ifstream in(file, std::ios::binary);
  if (!in) return records;
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t begin = 0;
  int line = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) break;  // a partial last line: not a record
    ++line;
    const std::string content = text.substr(begin, end - begin);
    begin = end + 1;
    nlohmann::json record;
    try {
      record = nlohmann::json::parse(content);
    } catch (const nlohmann::json::exception& error) {
      throw InputError(file, "line " + std::to_string(line), std::string("not a JSON record: ") + error.what());
    }
    if (!record.is_object() || !record.contains("sample") || !record["sample"].is_number_integer())
      throw InputError(file, "line " + std::to_string(line), "a record without its sample index");
    const int index = record["sample"].get<int>();
    if (index < 0 || index >= samples)
      throw InputError(file, "line " + std::to_string(line),
                       "sample " + std::to_string(index) + " is outside this campaign's 0.." + std::to_string(samples - 1));
    records[index] = std::move(record);  // a repeated index (a resumed duplicate) keeps the last
  }
  return records;
}

RecordLog::RecordLog(const std::string& file) : name_(file) {
  // Cut a partial last line (a process killed mid-write) before appending.
  if (std::filesystem::exists(file)) {
    std::ifstream in(file, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t last = text.rfind('\n');
    const std::size_t keep = last == std::string::npos ? 0 : last + 1;
    if (keep != text.size()) std::filesystem::resize_file(file, keep);
  }
  file_ = std::fopen(file.c_str(), "ab");
  if (!file_) throw std::runtime_error("cannot open the records file " + file + " for appending");
}

RecordLog::~RecordLog() {
  if (file_) std::fclose(file_);
}

void RecordLog::append(const nlohmann::json& record) {
  const std::string line = recordLine(record) + "\n";
  const std::lock_guard<std::mutex> lock(mutex_);
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() || std::fflush(file_) != 0)
    throw std::runtime_error("cannot append to the records file " + name_);
}

CampaignProgress::CampaignProgress(int total, int already_done, int already_succeeded)
    : total_(total), done_(already_done), succeeded_(already_succeeded), start_(std::chrono::steady_clock::now()) {}

std::string CampaignProgress::add(bool succeeded) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  ++done_here_;
  if (succeeded) ++succeeded_;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0.0 ? done_here_ / elapsed : 0.0;
  const double left = rate > 0.0 ? (total_ - done_) / rate : 0.0;
  char line[200];
  std::snprintf(line, sizeof line, "%d/%d samples, %.2f samples/s, %.0f s left, success %.1f %% (%d/%d)", done_,
                total_, rate, left, 100.0 * succeeded_ / done_, succeeded_, done_);
  return line;
}

void runSamples(const Campaign& campaign, const std::vector<int>& pending, int threads,
                const std::function<void(const nlohmann::json&)>& finished) {
  std::mutex finished_mutex;
  parallelFor(static_cast<int>(pending.size()), threadCount(threads), [&](int k) {
    const nlohmann::json record = runSample(campaign, pending[static_cast<std::size_t>(k)]);
    const std::lock_guard<std::mutex> lock(finished_mutex);
    finished(record);
  });
}

bool launchedUnderMpi() {
#ifdef SRW_HAVE_MPI
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}) {
    const char* value = std::getenv(name);
    if (value && std::atoi(value) > 1) return true;
  }
#endif
  return false;
}

int launcherRank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"}) {
    const char* value = std::getenv(name);
    if (value) return std::atoi(value);
  }
  return 0;
}

#ifndef SRW_HAVE_MPI
bool runSamplesMpi(const Campaign&, const std::vector<int>&, int, const std::function<void(const nlohmann::json&)>&) {
  throw std::invalid_argument("this srcampaign was built without MPI (install libopenmpi-dev and reconfigure)");
}
#endif

}  // namespace srw
