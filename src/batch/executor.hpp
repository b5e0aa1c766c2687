#pragma once
/// The workers that run a process's trials: -j threads, each with its own WorkerResources.
///
/// One mechanism for both ways trials reach a process: run_trials() submits a whole list
/// and collects the records, an MPI rank submits the trials rank 0 hands it as its workers
/// free up. The caller's thread submits and collects (so callbacks run on one thread); the
/// workers only run trials. A shared queue, not work stealing: a trial takes milliseconds to
/// minutes, so stealing balances no better, and a plain thread has a fixed identity (the
/// worker that owns its resources) and never runs a second trial nested inside the first
/// while waiting in a library that uses oneTBB itself (Embree's BVH build).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "batch/scheduler.hpp"
#include "batch/worker_resources.hpp"

namespace crawlbench::batch {

class TrialExecutor {
 public:
  /// One submitted trial, run or not.
  struct Done {
    TrialRef ref;
    std::optional<FinishedTrial> finished;  ///< empty: cancelled, or stopped before it started
  };

  /// Starts `options.jobs` workers (<= 0: default_jobs()). `options.cancel` (SIGINT) is read
  /// by take_finished(): once it is set, the executor stops as stop() does.
  TrialExecutor(const SuiteSpec& suite, const TrialRunner& runner, const SchedulerOptions& options);
  /// Stops (see stop()), waits for the workers, then destroys their resources.
  ~TrialExecutor();
  TrialExecutor(const TrialExecutor&) = delete;
  TrialExecutor& operator=(const TrialExecutor&) = delete;

  size_t workers() const { return resources_.size(); }
  /// Workers without a trial: not counting those queued, running, or finished but not taken.
  size_t free_workers() const;
  /// Nothing queued, running, or finished but not taken.
  bool idle() const { return free_workers() == workers(); }

  void submit(TrialRef ref);
  /// What finished since the last call; waits up to `wait` when nothing has.
  std::vector<Done> take_finished(std::chrono::microseconds wait);
  /// No queued trial starts (each comes back as Done without a result); trials in flight are
  /// told to stop (TrialContext::cancelled) and come back without a result too.
  void stop();

 private:
  void work(WorkerResources& resources);
  void close_and_join();

  const SuiteSpec& suite_;
  const TrialRunner& runner_;
  SchedulerOptions options_;  // cancel points at stop_
  const std::atomic<bool>* user_cancel_;
  std::atomic<bool> stop_{false};
  std::vector<std::unique_ptr<WorkerResources>> resources_;  // one per worker

  mutable std::mutex mutex_;
  std::condition_variable queued_cv_, finished_cv_;
  std::deque<TrialRef> queued_;
  std::vector<Done> finished_;
  size_t busy_ = 0;  // submitted and not yet taken back
  bool closing_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace crawlbench::batch
