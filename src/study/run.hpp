#pragma once
/// `crawlbench run` and `crawlbench merge` as library functions: options in, files and an
/// exit code out. The command-line files in src/app only parse options into these.

#include <atomic>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "batch/scheduler.hpp"
#include "batch/selection.hpp"
#include "batch/suite.hpp"
#include "batch/trial.hpp"

namespace crawlbench::study {

/// Runs the trials still to do of a run whose output folder `output_dir` is ready, calling
/// `on_finished` once per finished trial, from the thread that called it (never concurrently).
/// The default is run_trials in this process; the MPI mode (mpi_run.hpp) hands them to other
/// ranks.
using RunExecutor = std::function<void(
    const batch::SuiteSpec& suite, const std::vector<batch::TrialRef>& todo,
    const batch::TrialRunner& runner, const batch::SchedulerOptions& options,
    const std::filesystem::path& output_dir, const batch::FinishedCallback& on_finished)>;

enum class RecordMode { kNone, kFailures, kAll };
RecordMode record_mode_from_string(const std::string& text);  ///< none, failures, all

enum class ProgressMode { kAuto, kBar, kLines, kQuiet };

struct RunOptions {
  std::filesystem::path suite_file;
  std::filesystem::path output_dir;  ///< empty = results/<suite>-<UTC timestamp>/
  int jobs = 0;                      ///< <= 0 = all cores
  batch::TrialSelection selection;
  bool list = false;  ///< print the expanded trials, run nothing
  bool isolate = false;
  RecordMode record = RecordMode::kNone;
  bool resume = false;
  ProgressMode progress = ProgressMode::kAuto;
  std::optional<double> wall_time_limit_s;  ///< overrides the suite's limits.wall_time_s
  std::vector<std::filesystem::path> terrain_dirs;
  std::string command_line;  ///< stored in run.json
  RunExecutor executor;      ///< empty = run_trials (this process)
  /// Merged into run.json (e.g. the MPI mode's {"mpi": {"ranks": N}}).
  nlohmann::json extra_context = nlohmann::json::object();
};

/// What a run did.
struct RunReport {
  int exit_code = 0;  ///< core::ExitCode: kOk done; kInterrupted (SIGINT), summary of what finished
  std::filesystem::path output_dir;
  size_t trials_total = 0;    ///< selected
  size_t trials_run = 0;      ///< finished in this invocation
  size_t trials_skipped = 0;  ///< already recorded (--resume)
  /// The process's peak resident memory when the run ended, bytes (every worker's worlds
  /// together, with the suite and the records).
  size_t peak_resident_bytes = 0;
  int jobs = 0;  ///< worker threads the run used
};

/// results/<suite>-<UTC timestamp>/: where a run writes when no output folder is given.
std::filesystem::path default_output_dir(const std::string& suite_name);

/// Runs (or lists) a suite. Throws core::InputError for bad input (suite, options, an output
/// folder that belongs to another suite). `cancel` is polled; set it to stop cleanly.
RunReport run_suite(const RunOptions& options, const batch::RunnerFactory& factory,
                    std::ostream& out, std::ostream& err,
                    const std::atomic<bool>* cancel = nullptr);

/// Merges the outputs of shards into `output_dir`: refuses shards of different suites or tool
/// versions, drops duplicate trials (the same trial id in two shards), sorts by trial id and
/// writes every output file again. Returns the number of trials merged.
size_t merge_results(const std::vector<std::filesystem::path>& inputs,
                     const std::filesystem::path& output_dir, std::ostream& out, std::ostream& err);

/// Rewrites trials.jsonl sorted, and trials.csv, summary.json and summary.md, from the
/// records in `dir` (with run.json there). Returns summary.md's text.
std::string write_summaries(const std::filesystem::path& dir);

}  // namespace crawlbench::study
