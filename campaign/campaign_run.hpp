#pragma once
/// @file
/// Running a campaign's samples: on a pool of threads (the Model shared and
/// read-only, every sample with its own Data, planner and executor), each
/// record appended to the records file as soon as its sample ends, one JSON
/// line each, flushed: a killed campaign loses only the samples under way,
/// and `resume` reads what is there and runs the rest.
///
/// The records file (`records.jsonl` in the output directory) holds records
/// in the order the samples finished; every reader sorts them by `sample`.
/// A last line without its newline (the process died while writing it) is
/// not a record: readRecords drops it and the runner cuts it off before
/// appending.
#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaign/campaign_file.hpp"

namespace srw {

/// Records by sample index from a records file (absent file: none). A
/// complete line that is not a record of this campaign's index range
/// throws InputError naming the file and line.
std::map<int, nlohmann::json> readRecords(const std::string& file, int samples);

/// Appends records to a file, one line each, flushed (thread-safe).
class RecordLog {
 public:
  /// Opens `file` for appending; cuts a partial last line off first.
  explicit RecordLog(const std::string& file);
  ~RecordLog();
  RecordLog(const RecordLog&) = delete;
  RecordLog& operator=(const RecordLog&) = delete;
  void append(const nlohmann::json& record);

 private:
  std::mutex mutex_;
  std::FILE* file_ = nullptr;
  std::string name_;
};

/// Counts for the terminal: done, rate, time left, running success rate.
class CampaignProgress {
 public:
  CampaignProgress(int total, int already_done, int already_succeeded);
  /// Counts one finished sample; returns the progress line.
  std::string add(bool succeeded);

 private:
  std::mutex mutex_;
  int total_, done_, succeeded_, done_here_ = 0;
  std::chrono::steady_clock::time_point start_;
};

/// Runs `pending` sample indices of `campaign` on `threads` threads (0: the
/// hardware's); `finished(record)` is called for every record, from the
/// worker that made it, one call at a time.
void runSamples(const Campaign& campaign, const std::vector<int>& pending, int threads,
                const std::function<void(const nlohmann::json&)>& finished);

/// The same on `processes` worker processes forked from this one (POSIX),
/// each running one sample at a time: the choice for samples that plan,
/// since Ipopt (with Debian's MUMPS) must not run twice at once in one
/// process. A worker that dies with a sample under way (a crash, a kill)
/// gives that sample an `error` record naming the signal, and a new worker
/// takes over the rest. `finished` is called from this thread.
void runSamplesInProcesses(const Campaign& campaign, const std::vector<int>& pending, int processes,
                           const std::function<void(const nlohmann::json&)>& finished);

/// Whether this process was started by an MPI launcher with more than one
/// rank (and the build has MPI).
bool launchedUnderMpi();

/// This process's rank as the MPI launcher set it in the environment (0
/// when not launched by one), known before MPI is initialised: only rank 0
/// checks and writes the output directory.
int launcherRank();

/// The MPI run (campaign_mpi.cpp): rank 0 hands out the `pending` indices
/// on request (dynamic: a rank that finishes asks for more), runs samples on
/// `threads` threads of its own as well, and calls `finished` for every
/// record of every rank; the other ranks run one sample at a time and send
/// their records to rank 0. Returns true on rank 0 (which then writes the
/// outputs), false on the others. Throws when the build has no MPI.
bool runSamplesMpi(const Campaign& campaign, const std::vector<int>& pending, int threads,
                   const std::function<void(const nlohmann::json&)>& finished);

}  // namespace srw
