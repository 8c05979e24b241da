#pragma once
/// @file
/// The exit-code contract every app shares: 0 success, 1 an expected
/// negative outcome the app reports itself (a collision found, a target out
/// of reach), 2 bad input or usage (the message names file, field and what is
/// wrong), 3 an internal failure.
#include <CLI/CLI.hpp>
#include <functional>
#include <optional>

namespace srw::apps {

constexpr int kExitOk = 0;
constexpr int kExitOutcome = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 3;

/// SIGINT and SIGTERM end the app cleanly: every staging directory and
/// temporary file is removed (core/output_file.hpp), an output being moved
/// into place is finished first, and the exit code is 128 + the signal
/// number (130, 143). A signal after the run's result is in place
/// (OutputCommit::completes_the_run) no longer interrupts: the app finishes
/// with its own exit code, so 130/143 means the earlier output is
/// untouched (but for what an app commits as OutputCommit::part_of_the_run
/// before it: srmodel's exports ahead of a drift; srcampaign's records and
/// summaries so far). Only a second signal then ends it at once (130/143,
/// the results in place). runApp installs it.
void installSignalCleanup();

/// Runs `body` and maps exceptions to messages on stderr and exit codes:
/// srw::InputError, std::invalid_argument -> 2; anything else -> 3.
int runApp(const char* app_name, const std::function<int()>& body);

/// Parses the command line. Returns an exit code when the app should stop
/// now: 0 after --help, kExitBadInput (2) for a usage error (CLI11's own
/// codes would break the contract above); std::nullopt to go on.
std::optional<int> parseCommandLine(CLI::App& app, int argc, char** argv);

}  // namespace srw::apps
