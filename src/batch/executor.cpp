#include "batch/executor.hpp"

namespace crawlbench::batch {

TrialExecutor::TrialExecutor(const SuiteSpec& suite, const TrialRunner& runner,
                             const SchedulerOptions& options)
    : suite_(suite), runner_(runner), options_(options), user_cancel_(options.cancel) {
  options_.cancel = &stop_;
  const int jobs = options.jobs > 0 ? options.jobs : default_jobs();
  for (int i = 0; i < jobs; ++i) resources_.push_back(std::make_unique<WorkerResources>());
  try {
    for (auto& resources : resources_) {
      threads_.emplace_back([this, worker = resources.get()] { work(*worker); });
    }
  } catch (...) {
    // No thread for every worker (the process's thread limit): the destructor will not run, so
    // end the threads already started here, or their std::thread would terminate the process.
    close_and_join();
    throw;
  }
}

void TrialExecutor::close_and_join() {
  stop();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  queued_cv_.notify_all();
  for (std::thread& thread : threads_) thread.join();
  threads_.clear();
}

TrialExecutor::~TrialExecutor() {
  close_and_join();
  // The workers are gone; their resources (an external child told to exit) go after them.
  resources_.clear();
}

size_t TrialExecutor::free_workers() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return busy_ < resources_.size() ? resources_.size() - busy_ : 0;
}

void TrialExecutor::submit(TrialRef ref) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queued_.push_back(std::move(ref));
    ++busy_;
  }
  queued_cv_.notify_one();
}

std::vector<TrialExecutor::Done> TrialExecutor::take_finished(std::chrono::microseconds wait) {
  if (user_cancel_ && user_cancel_->load()) stop();
  std::unique_lock<std::mutex> lock(mutex_);
  if (finished_.empty() && wait.count() > 0) {
    finished_cv_.wait_for(lock, wait, [this] { return !finished_.empty(); });
  }
  std::vector<Done> out(std::make_move_iterator(finished_.begin()),
                        std::make_move_iterator(finished_.end()));
  finished_.clear();
  busy_ -= out.size();
  return out;
}

void TrialExecutor::stop() {
  stop_.store(true);
  queued_cv_.notify_all();
}

void TrialExecutor::work(WorkerResources& resources) {
  for (;;) {
    TrialRef ref;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      queued_cv_.wait(lock, [this] { return closing_ || !queued_.empty(); });
      if (queued_.empty()) return;
      ref = std::move(queued_.front());
      queued_.pop_front();
    }
    Done done{ref, std::nullopt};
    if (!stop_.load()) done.finished = run_one_trial(suite_, ref, runner_, options_, &resources);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      finished_.push_back(std::move(done));
    }
    finished_cv_.notify_one();
  }
}

}  // namespace crawlbench::batch
