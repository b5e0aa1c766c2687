#pragma once
/// A controller's child process and its transport: spawned with posix_spawnp, spoken to over
/// one end of a Unix socket pair, line by line, with deadlines. What the lines say is
/// external_protocol.hpp's; who keeps children between trials is external_controller.cpp's.

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace crawlbench::hosting {

/// A command as a message shows it: its words in backquotes, "`python3 ctl.py`".
std::string command_text(const std::vector<std::string>& command);

/// A child process whose stdin and stdout are one end of a socket pair (a socket, not a pipe,
/// so that writing to a dead child gives EPIPE with MSG_NOSIGNAL instead of killing us with
/// SIGPIPE). Our end is non-blocking and close-on-exec, so children started by other threads
/// never inherit it and each child sees end-of-file when we close ours.
class ChildProcess {
 public:
  using Clock = std::chrono::steady_clock;

  /// Starts `command` (searched on PATH, posix_spawnp) in `working_directory` (empty: ours)
  /// with our environment plus PYTHONUNBUFFERED=1. Throws ControllerError if it cannot.
  ChildProcess(const std::vector<std::string>& command,
               const std::filesystem::path& working_directory);

  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// Closes our end (the child reads end-of-file and should exit) and reaps the child,
  /// killing it after 0.5 s.
  ~ChildProcess();

  /// False when the child has closed its end (it exited while idle between trials).
  bool alive();
  int pid() const { return pid_; }

  /// Kills the child at once (it hung or misbehaved) and reaps it.
  void kill_now();

  /// Writes all of `data` before the deadline. Returns false when the child is gone (EPIPE)
  /// or the deadline passed (`timed_out` says which).
  bool write_all(const std::string& data, Clock::time_point deadline, bool& timed_out);

  enum class Read { kLine, kEndOfFile, kTimeout };
  /// The next line (without its newline) before the deadline.
  Read read_line(std::string& line, Clock::time_point deadline);

  /// After end-of-file: how the child ended ("exited with status 3", "was killed by signal
  /// 9"), waiting up to 1 s for it; "closed its stdout" if it is still running.
  std::string exit_description();

 private:
  bool wait_for(short events, Clock::time_point deadline);

  int fd_ = -1;
  pid_t pid_ = -1;
  std::string buffer_;
  size_t scanned_ = 0;  // buffer_ holds no newline before this
};

}  // namespace crawlbench::hosting
