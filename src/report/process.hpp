#pragma once
/// Running a helper program (ffmpeg, python3) without a shell: arguments are passed as they
/// are, so paths with spaces or quotes are safe.

#include <string>
#include <vector>

namespace crawlbench::report {

/// What a finished program did.
struct ProcessResult {
  int exit_code = -1;  ///< exit status; -1 if it could not start or died from a signal
  std::string output;  ///< its stdout and stderr, interleaved
};

/// Runs args[0] (a path) with the arguments, stdin from /dev/null, and waits for it.
ProcessResult run_process(const std::vector<std::string>& args);

/// True if `path` names an executable file.
bool is_executable(const std::string& path);

}  // namespace crawlbench::report
