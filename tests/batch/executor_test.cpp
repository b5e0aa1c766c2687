// The trial executor: workers that each own their resources for the whole batch, stopping, and
// the records it gives (the same, whatever the number of workers).

#include "batch/executor.hpp"

#include <gtest/gtest.h>

#include <mutex>
#include <set>
#include <thread>

#include "batch/selection.hpp"
#include "synthetic_runner.hpp"

namespace crawlbench::batch {
namespace {

constexpr const char* kSuite = R"(kind: suite
name: executor
seed: 7
success:
  goal: {x_min_m: 2.0}
  time_limit_s: 8
  tilt_limit_deg: 60
  stuck: {distance_m: 0.05, window_s: 3}
command: {v_mps: 0.5}
physics: {dt_s: 0.01}
scenarios:
  - name: step
    terrain: {type: synthetic, height_m: {uniform: [0.1, 0.4]}}
    trials: 24
)";

SuiteSpec suite() { return read_suite_string(kSuite, "executor.yaml", "."); }

/// A resource that knows whether a trial is using it, and counts its trials and its end.
struct Probe {
  bool in_use = false;
  int trials = 0;
  static inline std::atomic<int> destroyed{0};
  ~Probe() { ++destroyed; }
};

/// Runs the synthetic trial while holding its worker's Probe, and notes which worker ran it.
class ResourceProbeRunner : public TrialRunner {
 public:
  TrialResult run(const Trial& trial, const TrialContext& context) const override {
    if (context.worker == nullptr) throw std::runtime_error("no worker resources");
    Probe& probe = context.worker->get<Probe>();
    // Only one trial at a time may hold a worker's resources.
    if (probe.in_use) throw std::runtime_error("two trials share a worker's resources");
    probe.in_use = true;
    ++probe.trials;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      workers_.insert(context.worker);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    TrialResult result = testing::SyntheticRunner().run(trial, context);
    probe.in_use = false;
    return result;
  }
  size_t workers_seen() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return workers_.size();
  }

 private:
  mutable std::mutex mutex_;
  mutable std::set<const WorkerResources*> workers_;
};

TEST(TrialExecutor, EachWorkerKeepsItsResourcesAcrossItsTrialsUntilTheBatchEnds) {
  const SuiteSpec s = suite();
  const std::vector<TrialRef> refs = expand_trials(s, {});
  ResourceProbeRunner runner;
  SchedulerOptions options;
  options.jobs = 3;
  Probe::destroyed = 0;
  std::vector<nlohmann::json> records;
  run_trials(s, refs, runner, options, [&](FinishedTrial&& done) {
    records.push_back(std::move(done.record));
    // Every resource outlives the batch's trials: none has ended while records come in.
    EXPECT_EQ(Probe::destroyed.load(), 0);
  });
  ASSERT_EQ(records.size(), refs.size());
  for (const nlohmann::json& r : records) EXPECT_NE(r["outcome"], "error") << r["message"];
  EXPECT_LE(runner.workers_seen(), 3u);
  EXPECT_GE(runner.workers_seen(), 1u);
  // One Probe per worker that ran a trial, each ended once when the batch ended.
  EXPECT_EQ(Probe::destroyed.load(), static_cast<int>(runner.workers_seen()));
}

TEST(TrialExecutor, GivesTheSameRecordsWithOneWorkerAsWithFour) {
  const SuiteSpec s = suite();
  const std::vector<TrialRef> refs = expand_trials(s, {});
  auto records_with = [&](int jobs) {
    std::map<std::string, nlohmann::json> out;
    SchedulerOptions options;
    options.jobs = jobs;
    run_trials(s, refs, ResourceProbeRunner(), options, [&](FinishedTrial&& done) {
      done.record.erase("wall_time_s");
      done.record.erase("real_time_factor");
      out[done.record["trial_id"]] = done.record;
    });
    return out;
  };
  const auto one = records_with(1);
  EXPECT_EQ(one.size(), refs.size());
  EXPECT_EQ(one, records_with(4));
}

TEST(TrialExecutor, HandsOutAsWorkersFreeUpAndStopsWithoutStartingTheRest) {
  const SuiteSpec s = suite();
  const std::vector<TrialRef> refs = expand_trials(s, {});
  testing::SyntheticRunner runner;
  SchedulerOptions options;
  options.jobs = 2;
  TrialExecutor executor(s, runner, options);
  EXPECT_EQ(executor.workers(), 2u);
  EXPECT_TRUE(executor.idle());
  // As an MPI rank does: no more trials than free workers, then collect.
  size_t next = 0, recorded = 0;
  while (recorded < 6) {
    for (size_t free = executor.free_workers(); free > 0 && next < refs.size(); --free) {
      executor.submit(refs[next++]);
    }
    EXPECT_LE(next - recorded, 2u) << "never more trials out than workers";
    for (TrialExecutor::Done& done : executor.take_finished(std::chrono::milliseconds(50))) {
      ASSERT_TRUE(done.finished.has_value());
      EXPECT_EQ(done.finished->record["trial_id"], done.ref.id);
      ++recorded;
    }
  }
  // Stopped: whatever is queued comes back without a result and nothing new starts.
  while (next < refs.size()) executor.submit(refs[next++]);
  executor.stop();
  size_t back = recorded;
  for (int wait = 0; wait < 200 && !executor.idle(); ++wait) {
    back += executor.take_finished(std::chrono::milliseconds(10)).size();
  }
  EXPECT_TRUE(executor.idle());
  EXPECT_EQ(back, refs.size()) << "every submitted trial comes back, run or not";
}

TEST(WorkerResources, MakesOneOfEachTypeAndEndsThemInReverseOrder) {
  std::vector<int> ended;
  struct First {
    std::vector<int>* log = nullptr;
    ~First() {
      if (log) log->push_back(1);
    }
  };
  struct Second {
    std::vector<int>* log = nullptr;
    ~Second() {
      if (log) log->push_back(2);
    }
  };
  {
    WorkerResources resources;
    resources.get<First>().log = &ended;
    resources.get<Second>().log = &ended;
    EXPECT_EQ(&resources.get<First>(), &resources.get<First>());
    EXPECT_EQ(resources.size(), 2u);
  }
  EXPECT_EQ(ended, (std::vector<int>{2, 1}));
}

}  // namespace
}  // namespace crawlbench::batch
