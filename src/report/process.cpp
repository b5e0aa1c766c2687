#include "report/process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>

extern char** environ;

namespace crawlbench::report {

bool is_executable(const std::string& path) { return access(path.c_str(), X_OK) == 0; }

ProcessResult run_process(const std::vector<std::string>& args) {
  namespace fs = std::filesystem;
  ProcessResult result;
  if (args.empty()) return result;
  // Output goes to a temporary file rather than a pipe: no deadlock on large outputs and no
  // reader thread.
  const fs::path log =
      fs::temp_directory_path() / ("crawlbench_process_" + std::to_string(getpid()) + "_" +
                                   std::to_string(reinterpret_cast<uintptr_t>(&result)) + ".log");
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return result;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  result.output = text.str();
  std::error_code ec;
  fs::remove(log, ec);
  return result;
}

}  // namespace crawlbench::report
