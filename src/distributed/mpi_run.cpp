#include "distributed/mpi_run.hpp"

#include <fcntl.h>
#include <mpi.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "batch/executor.hpp"
#include "batch/records.hpp"
#include "batch/scheduler.hpp"
#include "core/error.hpp"
#include "core/text.hpp"
#include "distributed/mpi_messages.hpp"

namespace crawlbench::distributed {

using batch::default_jobs;
using batch::FinishedCallback;
using batch::FinishedTrial;
using batch::read_suite_file;
using batch::RunnerFactory;
using batch::SchedulerOptions;
using batch::SuiteReadOptions;
using batch::SuiteSpec;
using batch::to_string;
using batch::trial_id;
using batch::TrialExecutor;
using batch::TrialRef;
using batch::TrialRunner;
using study::ProgressMode;
using study::run_suite;
using study::RunOptions;
using study::RunReport;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// How long a main thread waits for a local trial to finish before it polls MPI again: short
/// right after something happened (a rank waiting for its next trial waits for this), doubling
/// while nothing does, up to 1 ms (so an idle rank costs next to no CPU).
class PollBackoff {
 public:
  std::chrono::microseconds next(bool busy) {
    wait_ = busy ? std::chrono::microseconds(0)
                 : std::min(std::chrono::microseconds(1000),
                            std::max(std::chrono::microseconds(5), 2 * wait_));
    return wait_;
  }

 private:
  std::chrono::microseconds wait_{0};
};

/// The launcher ended the job (SIGTERM, `terminated_by`): thrown out of the rank's loop once
/// it has said what was in flight, caught by run_suite_mpi.
struct JobTerminated {
  int signal = 0;
};

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// mpi_queue.log: one line per hand-out, written with one write() each (like trials.jsonl),
/// so that it is complete up to the moment any process of the job is killed.
class QueueLog {
 public:
  explicit QueueLog(const fs::path& file) {
    fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd_ < 0) throw core::FileError("cannot append to " + file.string());
  }
  ~QueueLog() {
    if (fd_ >= 0) ::close(fd_);
  }
  QueueLog(const QueueLog&) = delete;
  QueueLog& operator=(const QueueLog&) = delete;
  void line(const std::string& text) {
    const std::string data = text + "\n";
    size_t done = 0;
    while (done < data.size()) {
      const ssize_t n = ::write(fd_, data.data() + done, data.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw core::FileError("cannot write mpi_queue.log");
      done += static_cast<size_t>(n);
    }
  }

 private:
  int fd_ = -1;
};

/// What rank 0 knows of one rank.
struct RankState {
  std::map<std::string, TrialRef> in_flight;  ///< by trial id
  bool finished = false;                      ///< said bye or failed; sends nothing more
  uint64_t trials = 0;
};

std::string in_flight_text(const std::vector<RankState>& ranks) {
  std::ostringstream out;
  size_t total = 0;
  for (const RankState& r : ranks) total += r.in_flight.size();
  out << total << " trial(s) in flight";
  for (size_t rank = 0; rank < ranks.size(); ++rank) {
    if (ranks[rank].in_flight.empty()) continue;
    out << "\n  rank " << rank << ":";
    for (const auto& [id, ref] : ranks[rank].in_flight) out << " " << id;
  }
  return out.str();
}

/// Rank 0's side of the job: the work queue. `run_round` hands one batch of trials to the ranks
/// and rank 0's own pool and returns when each is back (a run has one round; a frontier search
/// one per batch of values, which depend on the last round's outcomes). A rank asking for work
/// between rounds waits for the next one. `finish` tells every rank there is no more work and
/// waits for their byes (or, when no round ever started, releases them).
class WorkQueue {
 public:
  WorkQueue(const MpiSession& mpi, bool verbose, std::ostream& err,
            const std::atomic<int>* terminated_by)
      : mpi_(mpi),
        verbose_(verbose),
        err_(err),
        terminated_by_(terminated_by),
        ranks_(static_cast<size_t>(mpi.size())),
        pending_(static_cast<size_t>(mpi.size()), 0) {}

  /// Runs `todo` (or, after a cancel, what it handed out before) to the end of its round.
  void run_round(const SuiteSpec& suite, const std::vector<TrialRef>& todo,
                 const TrialRunner& runner, const SchedulerOptions& options, const fs::path& dir,
                 const FinishedCallback& on_finished) {
    if (!started_) start(suite, todo, options, dir);
    // The round's own workers: they run trials with this round's runner and suite, which the
    // caller destroys once the round returns or throws (the launcher's SIGTERM unwinds through
    // run_suite), so they are stopped and joined before either (trials in flight end
    // cancelled, unrecorded).
    pool_ = std::make_unique<TrialExecutor>(suite, runner, options);
    suite_ = &suite;
    const struct EndOfRound {
      WorkQueue& queue;
      ~EndOfRound() {
        queue.pool_.reset();
        queue.suite_ = nullptr;
      }
    } end_of_round{*this};
    todo_ = &todo;
    next_ = 0;
    on_finished_ = &on_finished;
    cancel_ = options.cancel;
    PollBackoff backoff;
    try {
      for (;;) {
        check_terminated();
        bool busy = false;
        // Local slots first: they cost nothing to fill.
        for (auto& done : pool_->take_finished(std::chrono::microseconds(0))) {
          record(0, done.ref.id, std::move(done.finished));
          busy = true;
        }
        for (const TrialRef& ref : hand_out(0, pool_->free_workers())) {
          pool_->submit(ref);
          busy = true;
        }
        busy |= answer_waiting_ranks();
        busy |= handle_messages();
        if (!work_left() && pool_->idle() && nothing_in_flight()) break;
        const std::chrono::microseconds wait = backoff.next(busy);
        if (!busy) {
          for (auto& done : pool_->take_finished(wait))
            record(0, done.ref.id, std::move(done.finished));
        }
      }
    } catch (const JobTerminated&) {
      throw;
    } catch (const std::exception& e) {
      err_ << "mpi: the work queue failed: " << e.what() << "; " << in_flight_text(ranks_) << "\n";
      throw;
    }
    todo_ = nullptr;
    on_finished_ = nullptr;
  }

  /// No more rounds: every rank is told so and says bye. Without a round, the ranks (waiting for
  /// the setup) are let go.
  void finish() {
    if (finished_) return;
    finished_ = true;
    if (!started_) {
      std::string stop = json{{"run", false}}.dump();
      broadcast_text(stop, 0);
      return;
    }
    PollBackoff backoff;
    for (;;) {
      check_terminated();
      bool busy = answer_waiting_ranks();
      busy |= handle_messages();
      bool all_done = true;
      for (size_t rank = 1; rank < ranks_.size(); ++rank)
        all_done = all_done && ranks_[rank].finished;
      if (all_done) break;
      std::this_thread::sleep_for(backoff.next(busy));
    }
    for (size_t rank = 1; rank < ranks_.size(); ++rank) {
      // A rank that failed after taking trials (it cannot, today: it fails before asking) would
      // leave them here; say so rather than lose them silently.
      if (!ranks_[rank].in_flight.empty()) {
        err_ << "mpi: rank " << rank << " ended with " << ranks_[rank].in_flight.size()
             << " trial(s) unrecorded; --resume runs them\n";
      }
    }
    // Where scaling ends: the main thread of rank 0 takes every record. Its CPU time per trial
    // (an upper bound: it includes idle polling) says how many trials/s it could take at most.
    const double cpu_s = thread_cpu_seconds() - cpu_start_s_;
    uint64_t total = 0;
    std::ostringstream per_rank;
    for (size_t rank = 0; rank < ranks_.size(); ++rank) {
      total += ranks_[rank].trials;
      per_rank << (rank ? ", " : "") << rank << ": " << ranks_[rank].trials;
    }
    if (verbose_) {
      err_ << "mpi: " << ranks_.size() << " ranks, trials per rank " << per_rank.str()
           << "; rank 0's queue thread used " << cpu_s << " s of CPU";
      if (total) err_ << " (" << 1e6 * cpu_s / static_cast<double>(total) << " us per trial)";
      err_ << "\n";
    }
  }

  /// Trials that other ranks cancelled (SIGINT): they are not recorded.
  size_t cancelled_elsewhere() const { return cancelled_elsewhere_; }

 private:
  void start(const SuiteSpec& suite, const std::vector<TrialRef>& todo,
             const SchedulerOptions& options, const fs::path& dir) {
    // On --resume, the trials the previous run had handed out but not recorded are named.
    const fs::path log_file = dir / "mpi_queue.log";
    std::set<std::string> todo_ids;
    for (const TrialRef& r : todo) todo_ids.insert(r.id);
    const std::vector<QueueAssignment> before = handed_out(log_file, todo_ids);
    if (!before.empty()) {
      err_ << "mpi: " << before.size()
           << " trial(s) were handed out but not recorded when the previous run stopped; "
           << "running them again:";
      for (const QueueAssignment& a : before)
        err_ << " " << a.trial_id << " (rank " << a.rank << ")";
      err_ << "\n";
    }
    log_ = std::make_unique<QueueLog>(log_file);
    log_->line("# " + core::utc_timestamp() + " run with " + std::to_string(mpi_.size()) +
               " ranks; lines: <rank> <trial id> handed out");
    std::string setup = json{{"run", true},
                             {"suite_hash", suite.hash},
                             {"wall_time_limit_s", options.wall_time_limit_s},
                             {"record_trajectories", options.record_trajectories}}
                            .dump();
    broadcast_text(setup, 0);
    started_ = true;
    dir_ = dir;
    cpu_start_s_ = thread_cpu_seconds();
  }

  void check_terminated() {
    const int sig = terminated_by_ ? terminated_by_->load() : 0;
    if (!sig) return;
    // mpirun ends the whole job this way when a rank dies (OpenMPI's default). What is
    // recorded stays recorded; say what was in flight, and how to finish. The other ranks
    // may be gone: nothing more is sent or awaited.
    err_ << "mpi: rank 0 received signal " << sig << " (the launcher ends the job: a rank died, "
         << "or it was interrupted); " << in_flight_text(ranks_) << "\n";
    if (started_) {
      err_ << "mpi: every finished trial is in " << (dir_ / "trials.jsonl").string()
           << "; run the same command with --resume to finish\n";
    }
    err_.flush();
    throw JobTerminated{sig};
  }

  bool cancelled() const { return cancel_ && cancel_->load(); }
  bool work_left() const { return todo_ && next_ < todo_->size() && !cancelled(); }
  bool nothing_in_flight() const {
    for (const RankState& r : ranks_) {
      if (!r.in_flight.empty()) return false;
    }
    return true;
  }

  std::vector<TrialRef> hand_out(int rank, size_t wanted) {
    std::vector<TrialRef> refs;
    while (refs.size() < wanted && work_left()) {
      const TrialRef& ref = (*todo_)[next_++];
      log_->line(std::to_string(rank) + " " + ref.id);
      ranks_[static_cast<size_t>(rank)].in_flight.emplace(ref.id, ref);
      refs.push_back(ref);
    }
    return refs;
  }

  void record(int rank, const std::string& id, std::optional<FinishedTrial>&& done) {
    RankState& state = ranks_[static_cast<size_t>(rank)];
    state.in_flight.erase(id);
    if (done) {
      ++state.trials;
      if (on_finished_) (*on_finished_)(std::move(*done));
    } else if (rank != 0) {
      ++cancelled_elsewhere_;
    }
  }

  void assign(int rank, const std::vector<TrialRef>& refs) {
    send_text(encode_assignment(refs), rank, kTagAssign);
  }

  // A rank waiting for work gets the round's trials once there are some, and the word that there
  // are none once the queue is finishing.
  bool answer_waiting_ranks() {
    bool busy = false;
    for (size_t rank = 1; rank < pending_.size(); ++rank) {
      if (pending_[rank] == 0) continue;
      if (work_left()) {
        assign(static_cast<int>(rank), hand_out(static_cast<int>(rank), pending_[rank]));
      } else if (finished_) {
        assign(static_cast<int>(rank), {});
      } else {
        continue;
      }
      pending_[rank] = 0;
      busy = true;
    }
    return busy;
  }

  bool handle_messages() {
    bool busy = false;
    int flag = 0;
    MPI_Status status;
    check_mpi(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status),
              "MPI_Iprobe");
    // At most 256 messages in a row, so that rank 0's own slots are refilled in between.
    for (int handled = 0; flag && handled < 256; ++handled) {
      busy = true;
      const int source = status.MPI_SOURCE;
      RankState& state = ranks_[static_cast<size_t>(source)];
      switch (status.MPI_TAG) {
        case kTagRequest: {
          const int32_t wanted = receive_value<int32_t>(status, MPI_INT32_T);
          pending_[static_cast<size_t>(source)] =
              std::min<size_t>(static_cast<size_t>(std::max(wanted, 1)), kMaxAssign);
          answer_waiting_ranks();
          break;
        }
        case kTagResult: {
          // A rank has trials only within a round, so its results arrive within one.
          if (suite_ == nullptr)
            throw std::runtime_error("a trial's result arrived between rounds");
          DecodedResult r = decode_result(receive_text(status));
          record(source, trial_id(suite_->scenarios.at(r.scenario).name, r.index),
                 std::move(r.done));
          break;
        }
        case kTagBye:
          receive_value<int64_t>(status, MPI_INT64_T);
          state.finished = true;
          break;
        case kTagFailed: {
          err_ << "mpi: rank " << source << " cannot run trials: " << receive_text(status) << "\n";
          state.finished = true;
          pending_[static_cast<size_t>(source)] = 0;
          break;
        }
        default:
          throw std::runtime_error("unexpected MPI message tag " + std::to_string(status.MPI_TAG));
      }
      check_mpi(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status),
                "MPI_Iprobe");
    }
    return busy;
  }

  const MpiSession& mpi_;
  const bool verbose_;
  std::ostream& err_;
  const std::atomic<int>* terminated_by_;
  std::vector<RankState> ranks_;
  std::vector<size_t> pending_;  ///< per rank: the trials it asked for and still waits for
  std::unique_ptr<QueueLog> log_;
  bool started_ = false;                 ///< the setup went out: the ranks serve trials
  std::unique_ptr<TrialExecutor> pool_;  ///< rank 0's workers, during a round only
  const SuiteSpec* suite_ = nullptr;     ///< the round's suite, during a round only
  fs::path dir_;
  const std::vector<TrialRef>* todo_ = nullptr;  ///< the round's trials (none between rounds)
  size_t next_ = 0;
  const FinishedCallback* on_finished_ = nullptr;
  const std::atomic<bool>* cancel_ = nullptr;
  bool finished_ = false;
  size_t cancelled_elsewhere_ = 0;
  double cpu_start_s_ = 0.0;
};

/// A rank other than 0: reads the suite, checks it is rank 0's, then asks for trials while
/// it has idle slots and sends each result back.
RunReport serve(const MpiSession& mpi, const RunOptions& options, const RunnerFactory& factory,
                const std::atomic<bool>* cancel, const std::atomic<int>* terminated_by) {
  RunReport report;
  std::string setup_text;
  broadcast_text(setup_text, mpi.rank());
  const json setup = json::parse(setup_text);
  if (!setup.value("run", false)) return report;  // rank 0 listed, or refused the input

  std::optional<SuiteSpec> suite;
  std::unique_ptr<TrialRunner> runner;
  try {
    SuiteReadOptions read_options;
    read_options.terrain_dirs = options.terrain_dirs;
    suite = read_suite_file(options.suite_file, read_options);
    if (suite->hash != setup.value("suite_hash", "")) {
      throw core::InputError("its suite file " + options.suite_file.string() + " has hash " +
                             suite->hash + ", rank 0's has " + setup.value("suite_hash", "?") +
                             " (the same path must hold the same suite on every node)");
    }
    runner = factory(*suite);
  } catch (const std::exception& e) {
    // Rank 0 prints why and goes on without this rank. The exit code stays 0: mpirun ends the
    // whole job as soon as one process exits with another.
    send_text(e.what(), 0, kTagFailed);
    return report;
  }
  SchedulerOptions scheduler;
  scheduler.jobs = options.jobs > 0 ? options.jobs : default_jobs();
  scheduler.wall_time_limit_s = setup.value("wall_time_limit_s", 0.0);
  scheduler.record_trajectories = setup.value("record_trajectories", false);
  scheduler.cancel = cancel;

  TrialExecutor pool(*suite, *runner, scheduler);
  bool request_pending = false, no_more = false;
  PollBackoff backoff;
  for (;;) {
    // Rank 0 may be gone: stop the trials in flight and leave.
    if (const int sig = terminated_by ? terminated_by->load() : 0) throw JobTerminated{sig};
    bool busy = false;
    for (auto& done : pool.take_finished(std::chrono::microseconds(0))) {
      if (done.finished) ++report.trials_run;
      send_text(encode_result(done.ref, done.finished), 0, kTagResult);
      busy = true;
    }
    if (cancel && cancel->load()) no_more = true;
    const size_t free = pool.free_workers();
    if (!no_more && !request_pending && free > 0) {
      const int32_t wanted = static_cast<int32_t>(free);
      check_mpi(MPI_Send(&wanted, 1, MPI_INT32_T, 0, kTagRequest, MPI_COMM_WORLD), "MPI_Send");
      request_pending = true;
    }
    int flag = 0;
    MPI_Status status;
    check_mpi(MPI_Iprobe(0, kTagAssign, MPI_COMM_WORLD, &flag, &status), "MPI_Iprobe");
    if (flag) {
      busy = true;
      std::vector<TrialRef> refs = decode_assignment(receive_text(status), *suite);
      request_pending = false;
      if (refs.empty()) no_more = true;
      for (TrialRef& ref : refs) pool.submit(std::move(ref));
    }
    if (no_more && !request_pending && pool.idle()) break;
    const std::chrono::microseconds wait = backoff.next(busy);
    if (!busy) {
      for (auto& done : pool.take_finished(wait)) {
        if (done.finished) ++report.trials_run;
        send_text(encode_result(done.ref, done.finished), 0, kTagResult);
      }
    }
  }
  const int64_t ran = static_cast<int64_t>(report.trials_run);
  check_mpi(MPI_Send(&ran, 1, MPI_INT64_T, 0, kTagBye, MPI_COMM_WORLD), "MPI_Send");
  return report;
}

/// A rank other than 0 for the whole job: serves until rank 0 has no more work. A rank that
/// fails ends the job (rank 0 would wait for it forever).
RunReport serve_or_abort(MpiSession& mpi, const RunOptions& options, const RunnerFactory& factory,
                         const std::atomic<bool>* cancel, const std::atomic<int>* terminated_by,
                         std::ostream& err) {
  try {
    return serve(mpi, options, factory, cancel, terminated_by);
  } catch (const JobTerminated& t) {
    mpi.abandon();
    RunReport report;
    report.exit_code = 128 + t.signal;
    return report;
  } catch (const std::exception& e) {
    err << "crawlbench: rank " << mpi.rank() << " failed: " << e.what() << "\n";
    err.flush();
    MPI_Abort(MPI_COMM_WORLD, static_cast<int>(core::ExitCode::kInternalError));
    RunReport failed;
    failed.exit_code = static_cast<int>(core::ExitCode::kInternalError);
    return failed;
  }
}

/// Rank 0's executor for run_suite and run_frontier: each call is one round of the queue. Any
/// failure but the launcher's SIGTERM ends the job: the other ranks wait for rank 0.
study::RunExecutor queue_executor(WorkQueue& queue, std::ostream& err) {
  return [&queue, &err](const SuiteSpec& suite, const std::vector<TrialRef>& todo,
                        const TrialRunner& runner, const SchedulerOptions& scheduler,
                        const fs::path& dir, const FinishedCallback& on_finished) {
    try {
      queue.run_round(suite, todo, runner, scheduler, dir, on_finished);
    } catch (const JobTerminated&) {
      throw;
    } catch (const std::exception& e) {
      err << "crawlbench: rank 0 failed: " << e.what() << "\n";
      err.flush();
      MPI_Abort(MPI_COMM_WORLD, static_cast<int>(core::ExitCode::kInternalError));
    }
  };
}

}  // namespace

std::vector<QueueAssignment> handed_out(const fs::path& queue_log,
                                        const std::set<std::string>& unrecorded) {
  std::vector<QueueAssignment> out;
  std::ifstream in(queue_log);
  std::map<std::string, int> last_rank;
  std::vector<std::string> order;
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    QueueAssignment a;
    if (line.empty() || line[0] == '#' || !(fields >> a.rank >> a.trial_id)) continue;
    if (!unrecorded.count(a.trial_id)) continue;
    if (!last_rank.count(a.trial_id)) order.push_back(a.trial_id);
    last_rank[a.trial_id] = a.rank;
  }
  for (const std::string& id : order) out.push_back({last_rank[id], id});
  return out;
}

namespace {

/// One MPI job of `body` (run_suite or run_frontier given options whose executor is the work
/// queue) as rank 0, or of serving trials as any other rank: the refusals, the signals and the
/// endings a run and a search share.
template <typename Report, typename Body>
Report run_as_job(const RunOptions& options, const RunnerFactory& factory, std::ostream& err,
                  const std::atomic<bool>* cancel, const std::atomic<int>* terminated_by,
                  Body body) {
  if (options.isolate) {
    throw core::InputError("--mpi and --isolate cannot be combined (a rank runs its trials in " +
                           std::string("threads)"));
  }
  MpiSession mpi;
  if (mpi.rank() != 0) {
    const RunReport served = serve_or_abort(mpi, options, factory, cancel, terminated_by, err);
    Report report;
    report.exit_code = served.exit_code;
    report.trials_run = served.trials_run;
    return report;
  }
  RunOptions o = options;
  WorkQueue queue(mpi, options.progress != ProgressMode::kQuiet, err, terminated_by);
  o.extra_context["mpi"] = {{"ranks", mpi.size()}, {"thread_level", "MPI_THREAD_FUNNELED"}};
  o.executor = queue_executor(queue, err);
  Report report;
  try {
    report = body(o);
    queue.finish();  // also after --list, which runs nothing: the ranks are let go
  } catch (const JobTerminated& t) {
    // Ended by the launcher: the trials in flight were stopped, what is recorded stays. The
    // other ranks may be dead, so MPI is not finalised (that would wait for them).
    mpi.abandon();
    Report ended;
    ended.exit_code = 128 + t.signal;
    return ended;
  } catch (...) {
    queue.finish();  // refused input, or a resume that does not match: the ranks are let go
    throw;
  }
  if (queue.cancelled_elsewhere() && report.exit_code == 0) {
    err << "mpi: " << queue.cancelled_elsewhere() << " trial(s) were cancelled on other ranks; run "
        << "again with --resume to finish\n";
    report.exit_code = static_cast<int>(core::ExitCode::kInterrupted);
  }
  return report;
}

}  // namespace

RunReport run_suite_mpi(const RunOptions& options, const RunnerFactory& factory, std::ostream& out,
                        std::ostream& err, const std::atomic<bool>* cancel,
                        const std::atomic<int>* terminated_by) {
  return run_as_job<RunReport>(
      options, factory, err, cancel, terminated_by,
      [&](const RunOptions& o) { return run_suite(o, factory, out, err, cancel); });
}

study::FrontierReport run_frontier_mpi(const study::FrontierOptions& options,
                                       const RunnerFactory& factory, std::ostream& out,
                                       std::ostream& err, const std::atomic<bool>* cancel,
                                       const std::atomic<int>* terminated_by) {
  return run_as_job<study::FrontierReport>(
      options.run, factory, err, cancel, terminated_by, [&](const RunOptions& o) {
        study::FrontierOptions search = options;
        search.run = o;
        return study::run_frontier(search, factory, out, err, cancel);
      });
}

}  // namespace crawlbench::distributed
