#pragma once
// Running an app from a test as a user would: through the shell, with its
// standard output, standard error and exit code captured.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace srw::testing {

struct CommandResult {
  int exit_code = -1;  ///< -1 when the process did not exit normally
  std::string out, err;
};

/// `argument` in single quotes, safe for the shell.
inline std::string shellQuoted(const std::string& argument) {
  std::string out = "'";
  for (char c : argument) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// The whole file as text ("" when it cannot be read).
inline std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Runs `program` with `arguments`; the captured output passes through two
/// files in `scratch_directory`, removed afterwards.
inline CommandResult runCommand(const std::string& program, const std::vector<std::string>& arguments,
                                const std::filesystem::path& scratch_directory) {
  std::string command = shellQuoted(program);
  for (const std::string& argument : arguments) command += " " + shellQuoted(argument);
  const std::filesystem::path out = scratch_directory / "stdout.txt", err = scratch_directory / "stderr.txt";
  command += " > " + shellQuoted(out.string()) + " 2> " + shellQuoted(err.string());
  const int status = std::system(command.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = readFile(out);
  result.err = readFile(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return result;
}

}  // namespace srw::testing
