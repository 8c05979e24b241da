#pragma once
/// @file
/// The one parallel loop of the workbench: independent work items on a few
/// threads (std::thread), with exceptions carried back to the caller.
#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace srw {

/// Threads to use for `requested` (0: the hardware's concurrency, at least 1).
inline int threadCount(int requested) {
  if (requested > 0) return requested;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// Runs fn(i) (or fn(i, worker), worker in [0, threads): the index of the
// thread running it, for per-thread workspaces) for i in [0, count) on up
// to `threads` threads, the caller's thread being worker 0. The first
// exception any call throws is rethrown here once every thread has joined
// (an exception leaving a thread, or the caller with threads still
// joinable, would terminate the process).
template <typename Function>
inline void parallelFor(int count, int threads, const Function& fn) {
  std::atomic<int> next{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  auto worker = [&](int worker_index) {
    for (int i = next++; i < count; i = next++) {
      try {
        if constexpr (std::is_invocable_v<const Function&, int, int>)
          fn(i, worker_index);
        else
          fn(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = count;  // the others stop at their next item
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min(threads, count); ++t) pool.emplace_back(worker, t);
  worker(0);
  for (std::thread& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace srw
