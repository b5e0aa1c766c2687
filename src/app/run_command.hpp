#pragma once
/// `crawlbench run SUITE`: runs a suite's trials in parallel and writes its results.

#include <CLI/CLI.hpp>
#include <atomic>

#include "app/commands.hpp"
#include "batch/trial.hpp"
#include "study/run.hpp"

namespace crawlbench::app {

/// The runner of real trials (sim + sensors + control): runner::SimulationRunner.
batch::RunnerFactory default_runner_factory();

/// While it lives, SIGINT sets `flag()` (the batch then stops cleanly, keeping what finished)
/// instead of ending the process; a second Ctrl-C ends it at once.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  const std::atomic<bool>* flag() const;

 private:
  void (*previous_)(int);
};

/// While it lives, SIGTERM (how mpirun ends a job when a rank dies, and srun at the time limit)
/// is stored in `signal()` instead of ending the process: under --mpi the rank stops its trials
/// and rank 0 says which were in flight (distributed/mpi_run.hpp).
class TerminationScope {
 public:
  TerminationScope();
  ~TerminationScope();
  TerminationScope(const TerminationScope&) = delete;
  TerminationScope& operator=(const TerminationScope&) = delete;
  const std::atomic<int>* signal() const;

 private:
  void (*previous_)(int);
};

/// What --mpi says in a build without MPI.
inline constexpr const char* kBuiltWithoutMpi =
    "--mpi: this crawlbench was built without MPI (configure with MPI installed and "
    "-DCRAWLBENCH_WITH_MPI=ON)";

/// The options of every command that runs trials into a results folder (`run`, `frontier`):
/// -o, -j, --isolate, --record, --resume, --wall-limit, --terrain-dir, -q.
struct RunFolderFlags {
  std::string output;
  int jobs = 0;
  bool isolate = false;
  std::string record = "none";
  bool resume = false;
  double wall_limit_s = -1.0;
  std::vector<std::string> terrain_dirs;
  bool quiet = false;
  /// Copies them into `options` (throws core::InputError for a bad value).
  void apply(study::RunOptions& options) const;
};
void add_run_folder_flags(CLI::App* command, RunFolderFlags& flags,
                          const std::string& default_output, const std::string& resume_help);

void add_run_command(CLI::App& app, CommandResult& result);
/// As above with another runner (tests use a synthetic one).
void add_run_command(CLI::App& app, CommandResult& result, batch::RunnerFactory factory);

}  // namespace crawlbench::app
