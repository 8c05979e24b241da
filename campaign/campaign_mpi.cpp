// The MPI distribution of a campaign's samples (built when CMake finds MPI).
//
// Protocol (point to point, rank 0 the dispatcher):
// - every rank reports its worker-thread count (MPI_Gather);
// - a worker of rank r > 0 sends kRequest (its thread number) and receives,
//   with the tag kAssign + thread number, a sample index or -1 (no more);
//   after a sample it sends the record (kRecord, the JSON text) and asks
//   again: the distribution is dynamic, a fast rank simply asks more often;
// - rank 0's own workers take indices from the same queue, in memory; its
//   main thread answers the requests and receives the records (polling, so
//   its workers keep computing), and stops when every remote worker has
//   been told -1 and every record has arrived.
// Each record is computed from (campaign seed, index) alone, so the outputs
// equal the threaded run's whatever rank ran which sample.
//
// PMPI_Comm_rank and PMPI_Finalize, not MPI_*: Debian's sequential MUMPS
// (under Ipopt, linked into every planning process) exports stubs named
// MPI_Init, MPI_Comm_rank, MPI_Finalize and MPI_Wtime that come first in
// the symbol lookup: through them every rank is rank 0 and MPI never
// finalises (the job hangs at exit). The profiling names are the MPI
// library's own; MUMPS keeps its stubs.
#include <mpi.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "campaign/campaign_run.hpp"
#include "campaign/campaign_sample.hpp"
#include "core/parallel.hpp"

namespace srw {
namespace {

constexpr int kRequest = 1;
constexpr int kRecord = 2;
constexpr int kAssign = 100;  // + thread number

void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI failed: ") + what);
}

// MPI_Init_thread once per process; MPI_Finalize at exit.
struct MpiSession {
  int provided = MPI_THREAD_SINGLE;
  MpiSession() {
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_MULTIPLE, &provided), "MPI_Init_thread");
    else MPI_Query_thread(&provided);
  }
  ~MpiSession() {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) PMPI_Finalize();
  }
};

}  // namespace

bool runSamplesMpi(const Campaign& campaign, const std::vector<int>& pending, int threads,
                   const std::function<void(const nlohmann::json&)>& finished) {
  static MpiSession session;
  int rank = 0, size = 1;
  check(PMPI_Comm_rank(MPI_COMM_WORLD, &rank), "MPI_Comm_rank");
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  // Remote workers each talk to rank 0 themselves, which needs
  // MPI_THREAD_MULTIPLE; without it a remote rank runs one worker.
  int workers = threadCount(threads);
  if (rank > 0 && session.provided < MPI_THREAD_MULTIPLE) workers = 1;
  std::vector<int> counts(static_cast<std::size_t>(size), 0);
  check(MPI_Gather(&workers, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");

  if (rank > 0) {
    std::vector<std::thread> pool;
    std::exception_ptr failure;
    std::mutex failure_mutex;
    for (int t = 0; t < workers; ++t)
      pool.emplace_back([&, t] {
        try {
          for (;;) {
            check(MPI_Send(&t, 1, MPI_INT, 0, kRequest, MPI_COMM_WORLD), "MPI_Send request");
            int index = -1;
            check(MPI_Recv(&index, 1, MPI_INT, 0, kAssign + t, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv index");
            if (index < 0) break;
            const std::string text = recordLine(runSample(campaign, index));
            check(MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, kRecord, MPI_COMM_WORLD),
                  "MPI_Send record");
          }
        } catch (...) {
          const std::lock_guard<std::mutex> lock(failure_mutex);
          if (!failure) failure = std::current_exception();
        }
      });
    for (std::thread& thread : pool) thread.join();
    if (failure) std::rethrow_exception(failure);
    MPI_Barrier(MPI_COMM_WORLD);
    return false;
  }

  std::mutex queue_mutex, finished_mutex;
  std::size_t next = 0;
  auto take = [&]() -> int {
    const std::lock_guard<std::mutex> lock(queue_mutex);
    return next < pending.size() ? pending[next++] : -1;
  };
  auto deliver = [&](const nlohmann::json& record) {
    const std::lock_guard<std::mutex> lock(finished_mutex);
    finished(record);
  };
  std::exception_ptr failure;
  std::vector<std::thread> pool;
  for (int t = 0; t < workers; ++t)
    pool.emplace_back([&] {
      try {
        for (int index = take(); index >= 0; index = take()) deliver(runSample(campaign, index));
      } catch (...) {
        const std::lock_guard<std::mutex> lock(queue_mutex);
        if (!failure) failure = std::current_exception();
        next = pending.size();
      }
    });
  int remote_workers = 0;
  for (int r = 1; r < size; ++r) remote_workers += counts[static_cast<std::size_t>(r)];
  int outstanding = 0;  // samples handed to remote ranks, record not yet back
  try {
    while (remote_workers > 0 || outstanding > 0) {
      int flag = 0;
      MPI_Status status;
      check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status), "MPI_Iprobe");
      if (!flag) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      if (status.MPI_TAG == kRequest) {
        int thread = 0;
        check(MPI_Recv(&thread, 1, MPI_INT, status.MPI_SOURCE, kRequest, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
              "MPI_Recv request");
        const int index = take();
        check(MPI_Send(&index, 1, MPI_INT, status.MPI_SOURCE, kAssign + thread, MPI_COMM_WORLD), "MPI_Send index");
        if (index < 0) --remote_workers;
        else ++outstanding;
      } else if (status.MPI_TAG == kRecord) {
        int length = 0;
        MPI_Get_count(&status, MPI_CHAR, &length);
        std::string text(static_cast<std::size_t>(length), '\0');
        check(MPI_Recv(text.data(), length, MPI_CHAR, status.MPI_SOURCE, kRecord, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
              "MPI_Recv record");
        --outstanding;
        deliver(nlohmann::json::parse(text));
      } else {
        throw std::runtime_error("MPI: unexpected message tag " + std::to_string(status.MPI_TAG));
      }
    }
  } catch (...) {
    for (std::thread& thread : pool) thread.join();
    throw;
  }
  for (std::thread& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
  MPI_Barrier(MPI_COMM_WORLD);
  return true;
}

}  // namespace srw
