#pragma once
/// What every command that runs trials into a results folder shares (`run`, `frontier`): the
/// folder made or resumed under its lock with run.json and suite.yaml, and the writing of each
/// finished trial's record and trajectory.

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "batch/inputs.hpp"
#include "batch/records.hpp"
#include "batch/scheduler.hpp"
#include "batch/suite.hpp"
#include "core/files.hpp"
#include "study/progress.hpp"
#include "study/run.hpp"

namespace crawlbench::study {

/// A results folder opened for a run: locked for as long as this lives.
struct RunFolder {
  std::filesystem::path dir;
  std::unique_ptr<core::FolderLock> lock;
  /// Resumed: the records already in trials.jsonl (duplicates and a cut last line dropped).
  std::vector<nlohmann::json> previous_records;
  std::set<std::string> done_ids;
  size_t done_successes = 0;
};

/// Makes (or, with options.resume, reopens) `dir`: refuses a folder with results unless
/// resuming, and a resume across another suite, another build, changed input files or another
/// value of a key of `identity` in run.json (a search's settings); writes suite.yaml and
/// run.json (options.extra_context merged in) when new. `purpose` names the command in the
/// lock ("crawlbench run").
RunFolder open_run_folder(const std::filesystem::path& dir, const batch::SuiteSpec& suite,
                          const std::vector<batch::InputFile>& inputs, const RunOptions& options,
                          int jobs, const std::string& purpose, const nlohmann::json& identity,
                          std::ostream& err);

Progress::Style progress_style(ProgressMode mode);

/// The scheduler's options of a run: -j, --isolate, the wall limit, trajectories, the cancel.
batch::SchedulerOptions scheduler_options(const batch::SuiteSpec& suite, const RunOptions& options,
                                          int jobs, const std::atomic<bool>* cancel);

/// Writes each finished trial: its trajectory (per the record mode) and its record, appended
/// to trials.jsonl; counts it on the progress. Called on one thread (FinishedCallback).
class TrialRecorder {
 public:
  TrialRecorder(const std::filesystem::path& dir, RecordMode mode, Progress& progress);
  void operator()(batch::FinishedTrial&& done);
  size_t recorded() const { return recorded_; }

 private:
  std::filesystem::path dir_;
  RecordMode mode_;
  Progress& progress_;
  batch::RecordWriter writer_;
  size_t recorded_ = 0;
};

}  // namespace crawlbench::study
