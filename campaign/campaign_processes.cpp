// Worker processes for a campaign on one machine (POSIX fork, pipes, poll).
//
// Why processes and not only threads: Ipopt with MUMPS (Debian 12's) is
// not thread-safe, so two plans must never optimise at once in one
// process; separate processes each have their own Ipopt. The children are
// forks of the loaded campaign (nothing is reloaded); each reads sample
// indices, one line each, from its pipe, and writes back one record line
// per sample. The parent hands out the next index as a record arrives (a
// dynamic distribution), delivers the records, and when a child dies with
// a sample under way records that sample as an error with the signal or
// exit code (a crash is never lost) and starts another child for the rest.
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "campaign/campaign_run.hpp"
#include "campaign/campaign_sample.hpp"

namespace srw {
namespace {

struct Worker {
  pid_t pid = -1;
  int to_child = -1, from_child = -1;
  int sample = -1;     // under way; -1: idle
  std::string buffer;  // partial record line
};

bool writeAll(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

[[noreturn]] void childLoop(const Campaign& campaign, int in, int out) {
  std::string pending;
  char chunk[256];
  for (;;) {
    const std::size_t newline = pending.find('\n');
    if (newline != std::string::npos) {
      const int index = std::stoi(pending.substr(0, newline));
      pending.erase(0, newline + 1);
      if (!writeAll(out, recordLine(runSample(campaign, index)) + "\n")) ::_exit(1);
      continue;
    }
    const ssize_t n = ::read(in, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) ::_exit(0);  // no more work (or the parent is gone)
    pending.append(chunk, static_cast<std::size_t>(n));
  }
}

}  // namespace

void runSamplesInProcesses(const Campaign& campaign, const std::vector<int>& pending, int processes,
                           const std::function<void(const nlohmann::json&)>& finished) {
  if (processes < 1) throw std::invalid_argument("runSamplesInProcesses: at least one process");
  std::size_t next = 0;
  std::vector<Worker> workers;
  // A child writing to a parent that stopped reading must not kill the parent.
  ::signal(SIGPIPE, SIG_IGN);

  auto spawn = [&]() {
    int down[2], up[2];
    if (::pipe(down) != 0 || ::pipe(up) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    std::fflush(nullptr);  // nothing buffered is written twice
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
      // The apps block SIGINT and SIGTERM for their cleanup thread, which a
      // fork does not copy: unblocked, they end the worker (the parent
      // keeps the records; nothing of the worker's needs cleaning).
      sigset_t signals;
      sigemptyset(&signals);
      sigaddset(&signals, SIGINT);
      sigaddset(&signals, SIGTERM);
      ::pthread_sigmask(SIG_UNBLOCK, &signals, nullptr);
      ::signal(SIGPIPE, SIG_DFL);
      for (const Worker& w : workers) {
        if (w.to_child >= 0) ::close(w.to_child);
        if (w.from_child >= 0) ::close(w.from_child);
      }
      ::close(down[1]);
      ::close(up[0]);
      childLoop(campaign, down[0], up[1]);
    }
    ::close(down[0]);
    ::close(up[1]);
    Worker w;
    w.pid = pid;
    w.to_child = down[1];
    w.from_child = up[0];
    return w;
  };
  // Gives a worker its next sample, or tells it there is none.
  auto feed = [&](Worker& w) {
    if (next < pending.size()) {
      w.sample = pending[next++];
      if (!writeAll(w.to_child, std::to_string(w.sample) + "\n")) {
        // The child is gone; its death is handled when its pipe closes.
      }
    } else {
      w.sample = -1;
      if (w.to_child >= 0) ::close(w.to_child);
      w.to_child = -1;
    }
  };

  const int count = std::min<int>(processes, static_cast<int>(pending.size()));
  for (int p = 0; p < count; ++p) {
    workers.push_back(spawn());
    feed(workers.back());
  }
  while (!workers.empty()) {
    std::vector<pollfd> fds;
    for (const Worker& w : workers) fds.push_back({w.from_child, POLLIN, 0});
    if (::poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    }
    for (std::size_t k = workers.size(); k-- > 0;) {
      if (!(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      Worker& w = workers[k];
      char chunk[65536];
      const ssize_t n = ::read(w.from_child, chunk, sizeof chunk);
      if (n < 0 && errno == EINTR) continue;
      if (n > 0) {
        w.buffer.append(chunk, static_cast<std::size_t>(n));
        for (std::size_t newline; (newline = w.buffer.find('\n')) != std::string::npos;) {
          finished(nlohmann::json::parse(w.buffer.substr(0, newline)));
          w.buffer.erase(0, newline + 1);
          feed(w);
        }
        continue;
      }
      // End of the child's output: it exited (done, or died).
      ::close(w.from_child);
      if (w.to_child >= 0) ::close(w.to_child);
      int status = 0;
      while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
      }
      const int lost = w.sample;
      workers.erase(workers.begin() + static_cast<std::ptrdiff_t>(k));
      if (lost >= 0) {
        const std::string how = WIFSIGNALED(status) ? "was killed by signal " + std::to_string(WTERMSIG(status))
                                                    : "exited with code " + std::to_string(WEXITSTATUS(status));
        finished({{"sample", lost},
                  {"seed", sampleSeed(campaign.seed, static_cast<std::uint64_t>(lost))},
                  {"outcome", "error"},
                  {"reason", "the worker process running it " + how},
                  {"failed", {"error"}}});
        if (next < pending.size()) {
          workers.push_back(spawn());
          feed(workers.back());
        }
      }
    }
  }
}

}  // namespace srw
