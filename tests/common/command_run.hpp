#pragma once
/// Runs a shell command as a user would and keeps its exit code and output, for the tests that
/// drive the crawlbench binary (or another program) from outside.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace crawlbench::testing {

struct CommandRun {
  int exit_code = -1;  ///< the program's exit status; -1 if it did not exit normally
  std::string output;  ///< stdout and stderr together
};

/// `command` runs under /bin/sh with stderr joined to stdout.
inline CommandRun run_command(const std::string& command) {
  CommandRun result;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer{};
  size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    result.output.append(buffer.data(), n);
  }
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

/// The crawlbench binary of this build with `arguments`.
inline CommandRun run_crawlbench(const std::string& arguments) {
  return run_command(std::string(CRAWLBENCH_BINARY) + " " + arguments);
}

}  // namespace crawlbench::testing
