#include "apps/support/app_main.hpp"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <iostream>
#include <thread>

#include "core/input_error.hpp"
#include "core/output_file.hpp"

namespace srw::apps {

void installSignalCleanup() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  // SIGINT and SIGTERM are blocked in every thread (threads inherit the
  // mask; this runs before any is started) and taken by one thread with
  // sigwait: it may then remove directories and files, which a signal
  // handler may not (remove_all is not async-signal-safe).
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::thread([signals] {
    const auto next = [&signals] {
      int signal_number = 0;
      while (sigwait(&signals, &signal_number) != 0) {
      }
      return signal_number;
    };
    int signal_number = next();
    if (!abandonPendingOutputs()) {
      // The result is already in place: the run ends as it would have, with
      // its own exit code, not 130/143 over a complete new output. A second
      // signal (main stuck writing to a full pipe, say) ends it at once.
      const char message[] = "\nsignal after the results were written: finishing (again to stop now)\n";
      [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, message, sizeof message - 1);
      signal_number = next();
      const char stopped[] = "\nstopped; the results stay in place\n";
      [[maybe_unused]] const ssize_t also_written = ::write(STDERR_FILENO, stopped, sizeof stopped - 1);
      ::_exit(128 + signal_number);
    }
    const char message[] = "\ninterrupted: partial output removed\n";
    [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, message, sizeof message - 1);
    ::_exit(128 + signal_number);
  }).detach();
}

int runApp(const char* app_name, const std::function<int()>& body) {
  installSignalCleanup();
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << app_name << ": error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << app_name << ": error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << app_name << ": internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}

std::optional<int> parseCommandLine(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help or the usage error
    return code == 0 ? kExitOk : kExitBadInput;
  }
  return std::nullopt;
}

}  // namespace srw::apps
