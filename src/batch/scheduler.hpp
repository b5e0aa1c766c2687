#pragma once
/// Runs trials in parallel: worker threads in one process (default, executor.hpp), or one
/// forked worker process per trial supervised by the parent (--isolate), so that a trial that
/// kills its process (a segfault inside a library) is recorded as error with its signal.
///
/// Whatever happens inside a trial — an exception, a NaN, divergence, running past its wall
/// limit, a crash in isolation — it becomes a record with outcome `error` and a message, and
/// the batch goes on.

#include <atomic>
#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include "batch/suite.hpp"
#include "batch/trial.hpp"

namespace crawlbench::batch {

struct SchedulerOptions {
  int jobs = 0;                      ///< worker threads or processes; <= 0 = all cores
  bool isolate = false;              ///< one forked worker process per trial
  double wall_time_limit_s = 0.0;    ///< per trial, 0 = none
  bool record_trajectories = false;  ///< ask runners for trajectories (kept by on_finished)
  /// Set (e.g. by SIGINT) to stop: no new trial starts, trials in flight are told to stop
  /// and their results are discarded (a resumed run redoes them).
  const std::atomic<bool>* cancel = nullptr;
};

/// One finished trial: its record and, when recorded, its trajectory.
struct FinishedTrial {
  nlohmann::json record;
  std::vector<TrajectoryRow> trajectory;
};

/// Called once per finished trial, on the thread that called run_trials (never concurrently).
using FinishedCallback = std::function<void(FinishedTrial&&)>;

/// Runs `trials` of `suite` with `runner`. Returns when every trial has finished or, after a
/// cancel, when the trials in flight have stopped.
void run_trials(const SuiteSpec& suite, const std::vector<TrialRef>& trials,
                const TrialRunner& runner, const SchedulerOptions& options,
                const FinishedCallback& on_finished);

/// Runs one trial in this thread: resolution, the runner, the wall limit, exceptions.
/// `worker` is the resources of the worker running it (null: none outlive the trial).
/// Returns nothing when the run was cancelled.
std::optional<FinishedTrial> run_one_trial(const SuiteSpec& suite, const TrialRef& ref,
                                           const TrialRunner& runner,
                                           const SchedulerOptions& options,
                                           WorkerResources* worker = nullptr);

/// A trajectory as compact JSON rows and back, to send it between processes (--isolate, MPI).
nlohmann::json trajectory_to_json(const std::vector<TrajectoryRow>& rows);
std::vector<TrajectoryRow> trajectory_from_json(const nlohmann::json& rows);

/// The default number of workers: the cores this process may use.
int default_jobs();

}  // namespace crawlbench::batch
