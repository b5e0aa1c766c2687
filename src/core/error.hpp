#pragma once
/// Error types of crawlbench: exceptions for bad user input, configs and I/O (exit code 2),
/// everything else is an internal error (exit code 3). See the README, "Exit codes".

#include <stdexcept>
#include <string>

namespace crawlbench::core {

/// Bad user input: a config, a file, a command-line value. The message says what and where.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file that cannot be read, written or parsed. The message names the file.
class FileError : public InputError {
 public:
  using InputError::InputError;
};

/// Process exit codes, the same for every subcommand.
enum class ExitCode : int {
  kOk = 0,               ///< everything asked for was done and every criterion held
  kCriterionFailed = 1,  ///< a gate rule or success criterion failed
  kBadInput = 2,         ///< bad usage, a bad config or an unreadable file
  kInternalError = 3,    ///< a bug or an unexpected failure inside crawlbench
  /// Interrupted (SIGINT): what finished is recorded and summarised; --resume continues.
  /// 128 + SIGINT, the shell's convention for a process ended by that signal.
  kInterrupted = 130,
  /// Ended by SIGTERM under --mpi (the launcher ends the job: a rank died, or the time limit):
  /// what finished is recorded, not summarised; --resume continues. 128 + SIGTERM.
  kTerminated = 143,
};

}  // namespace crawlbench::core
