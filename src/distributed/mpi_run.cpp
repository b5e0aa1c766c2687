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
  bool told_no_more = false;
  bool finished = false;  ///< said bye or failed; sends nothing more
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

/// Rank 0's executor: the work queue. Runs until every trial is recorded (or, after a cancel,
/// until the trials in flight have come back) and every other rank has said bye.
void coordinate(const MpiSession& mpi, const std::string& setup, const SuiteSpec& suite,
                const std::vector<TrialRef>& todo, const TrialRunner& runner,
                const SchedulerOptions& options, const fs::path& dir,
                const FinishedCallback& on_finished, bool verbose, std::ostream& err,
                const std::atomic<int>* terminated_by, size_t* cancelled_elsewhere) {
  // On --resume, the trials the previous run had handed out but not recorded are named.
  const fs::path log_file = dir / "mpi_queue.log";
  {
    std::set<std::string> todo_ids;
    for (const TrialRef& r : todo) todo_ids.insert(r.id);
    const std::vector<QueueAssignment> before = handed_out(log_file, todo_ids);
    if (!before.empty()) {
      err << "mpi: " << before.size()
          << " trial(s) were handed out but not recorded when the previous run stopped; "
          << "running them again:";
      for (const QueueAssignment& a : before)
        err << " " << a.trial_id << " (rank " << a.rank << ")";
      err << "\n";
    }
  }
  QueueLog log(log_file);
  log.line("# " + core::utc_timestamp() + " run with " + std::to_string(mpi.size()) +
           " ranks; lines: <rank> <trial id> handed out");

  std::string setup_text = setup;
  broadcast_text(setup_text, 0);

  std::vector<RankState> ranks(static_cast<size_t>(mpi.size()));
  size_t next = 0;
  auto cancelled = [&] { return options.cancel && options.cancel->load(); };
  auto work_left = [&] { return next < todo.size() && !cancelled(); };
  auto hand_out = [&](int rank, size_t wanted) {
    std::vector<TrialRef> refs;
    while (refs.size() < wanted && work_left()) {
      const TrialRef& ref = todo[next++];
      log.line(std::to_string(rank) + " " + ref.id);
      ranks[static_cast<size_t>(rank)].in_flight.emplace(ref.id, ref);
      refs.push_back(ref);
    }
    return refs;
  };
  auto record = [&](int rank, const std::string& id, std::optional<FinishedTrial>&& done) {
    RankState& state = ranks[static_cast<size_t>(rank)];
    state.in_flight.erase(id);
    if (done) {
      ++state.trials;
      on_finished(std::move(*done));
    } else if (rank != 0) {
      ++*cancelled_elsewhere;
    }
  };

  TrialExecutor pool(suite, runner, options);
  const double cpu_start_s = thread_cpu_seconds();
  PollBackoff backoff;
  try {
    for (;;) {
      if (const int sig = terminated_by ? terminated_by->load() : 0) {
        // mpirun ends the whole job this way when a rank dies (OpenMPI's default). What is
        // recorded stays recorded; say what was in flight, and how to finish. The other ranks
        // may be gone: nothing more is sent or awaited.
        err << "mpi: rank 0 received signal " << sig << " (the launcher ends the job: a rank died, "
            << "or it was interrupted); " << in_flight_text(ranks) << "\n"
            << "mpi: every finished trial is in " << (dir / "trials.jsonl").string()
            << "; run the same command with --resume to finish\n";
        err.flush();
        throw JobTerminated{sig};
      }
      bool busy = false;
      // Local slots first: they cost nothing to fill.
      for (auto& done : pool.take_finished(std::chrono::microseconds(0))) {
        record(0, done.ref.id, std::move(done.finished));
        busy = true;
      }
      for (const TrialRef& ref : hand_out(0, pool.free_workers())) {
        pool.submit(ref);
        busy = true;
      }
      int flag = 0;
      MPI_Status status;
      check_mpi(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status),
                "MPI_Iprobe");
      // At most 256 messages in a row, so that rank 0's own slots are refilled in between.
      for (int handled = 0; flag && handled < 256; ++handled) {
        busy = true;
        const int source = status.MPI_SOURCE;
        RankState& state = ranks[static_cast<size_t>(source)];
        switch (status.MPI_TAG) {
          case kTagRequest: {
            const int32_t wanted = receive_value<int32_t>(status, MPI_INT32_T);
            std::vector<uint64_t> pairs;
            for (const TrialRef& ref : hand_out(source, std::min<size_t>(wanted, kMaxAssign))) {
              pairs.push_back(ref.scenario);
              pairs.push_back(ref.index);
            }
            if (pairs.empty()) state.told_no_more = true;
            check_mpi(MPI_Send(pairs.data(), static_cast<int>(pairs.size()), MPI_UINT64_T, source,
                               kTagAssign, MPI_COMM_WORLD),
                      "MPI_Send");
            break;
          }
          case kTagResult: {
            DecodedResult r = decode_result(receive_text(status));
            record(source, trial_id(suite.scenarios.at(r.scenario).name, r.index),
                   std::move(r.done));
            break;
          }
          case kTagBye:
            receive_value<int64_t>(status, MPI_INT64_T);
            state.finished = true;
            break;
          case kTagFailed: {
            err << "mpi: rank " << source << " cannot run trials: " << receive_text(status) << "\n";
            state.finished = true;
            break;
          }
          default:
            throw std::runtime_error("unexpected MPI message tag " +
                                     std::to_string(status.MPI_TAG));
        }
        check_mpi(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status),
                  "MPI_Iprobe");
      }
      bool all_done = !work_left() && pool.idle();
      for (size_t rank = 1; rank < ranks.size(); ++rank)
        all_done = all_done && ranks[rank].finished;
      if (all_done) break;
      const std::chrono::microseconds wait = backoff.next(busy);
      if (!busy) {
        for (auto& done : pool.take_finished(wait)) {
          record(0, done.ref.id, std::move(done.finished));
        }
      }
    }
  } catch (const std::exception& e) {
    err << "mpi: the work queue failed: " << e.what() << "; " << in_flight_text(ranks) << "\n";
    throw;
  }
  for (size_t rank = 1; rank < ranks.size(); ++rank) {
    // A rank that failed after taking trials (it cannot, today: it fails before asking) would
    // leave them here; say so rather than lose them silently.
    if (!ranks[rank].in_flight.empty()) {
      err << "mpi: rank " << rank << " ended with " << ranks[rank].in_flight.size()
          << " trial(s) unrecorded; --resume runs them\n";
    }
  }
  // Where scaling ends: the main thread of rank 0 takes every record. Its CPU time per trial
  // (an upper bound: it includes idle polling) says how many trials/s it could take at most.
  const double cpu_s = thread_cpu_seconds() - cpu_start_s;
  uint64_t total = 0;
  std::ostringstream per_rank;
  for (size_t rank = 0; rank < ranks.size(); ++rank) {
    total += ranks[rank].trials;
    per_rank << (rank ? ", " : "") << rank << ": " << ranks[rank].trials;
  }
  if (verbose) {
    err << "mpi: " << ranks.size() << " ranks, trials per rank " << per_rank.str()
        << "; rank 0's queue thread used " << cpu_s << " s of CPU";
    if (total) err << " (" << 1e6 * cpu_s / static_cast<double>(total) << " us per trial)";
    err << "\n";
  }
}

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
      int count = 0;
      MPI_Get_count(&status, MPI_UINT64_T, &count);
      std::vector<uint64_t> pairs(static_cast<size_t>(count));
      check_mpi(MPI_Recv(pairs.data(), count, MPI_UINT64_T, 0, kTagAssign, MPI_COMM_WORLD,
                         MPI_STATUS_IGNORE),
                "MPI_Recv");
      request_pending = false;
      if (pairs.empty()) no_more = true;
      for (size_t i = 0; i + 1 < pairs.size(); i += 2) {
        TrialRef ref;
        ref.scenario = static_cast<size_t>(pairs[i]);
        ref.index = pairs[i + 1];
        ref.id = trial_id(suite->scenarios.at(ref.scenario).name, ref.index);
        pool.submit(std::move(ref));
      }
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

RunReport run_suite_mpi(const RunOptions& options, const RunnerFactory& factory, std::ostream& out,
                        std::ostream& err, const std::atomic<bool>* cancel,
                        const std::atomic<int>* terminated_by) {
  if (options.isolate) {
    throw core::InputError("--mpi and --isolate cannot be combined (a rank runs its trials in " +
                           std::string("threads)"));
  }
  MpiSession mpi;
  // Ended by the launcher: the trials in flight were stopped, what is recorded stays. The
  // other ranks may be dead, so MPI is not finalised (that would wait for them).
  auto terminated = [&](const JobTerminated& t) {
    mpi.abandon();
    RunReport report;
    report.exit_code = 128 + t.signal;
    return report;
  };
  if (mpi.rank() != 0) {
    try {
      return serve(mpi, options, factory, cancel, terminated_by);
    } catch (const JobTerminated& t) {
      return terminated(t);
    } catch (const std::exception& e) {
      err << "crawlbench: rank " << mpi.rank() << " failed: " << e.what() << "\n";
      err.flush();
      MPI_Abort(MPI_COMM_WORLD, static_cast<int>(core::ExitCode::kInternalError));
      RunReport failed;
      failed.exit_code = static_cast<int>(core::ExitCode::kInternalError);
      return failed;
    }
  }

  bool released = false;
  size_t cancelled_elsewhere = 0;
  RunOptions o = options;
  o.extra_context["mpi"] = {{"ranks", mpi.size()}, {"thread_level", "MPI_THREAD_FUNNELED"}};
  o.executor = [&](const SuiteSpec& suite, const std::vector<TrialRef>& todo,
                   const TrialRunner& runner, const SchedulerOptions& scheduler,
                   const fs::path& dir, const FinishedCallback& on_finished) {
    const json setup = {{"run", true},
                        {"suite_hash", suite.hash},
                        {"wall_time_limit_s", scheduler.wall_time_limit_s},
                        {"record_trajectories", scheduler.record_trajectories}};
    released = true;
    try {
      coordinate(mpi, setup.dump(), suite, todo, runner, scheduler, dir, on_finished,
                 options.progress != ProgressMode::kQuiet, err, terminated_by,
                 &cancelled_elsewhere);
    } catch (const JobTerminated&) {
      throw;
    } catch (const std::exception& e) {
      // The other ranks wait for rank 0: without it they would hang. End the job.
      err << "crawlbench: rank 0 failed: " << e.what() << "\n";
      err.flush();
      MPI_Abort(MPI_COMM_WORLD, static_cast<int>(core::ExitCode::kInternalError));
    }
  };
  auto release = [&] {
    if (released) return;
    released = true;
    std::string stop = json{{"run", false}}.dump();
    broadcast_text(stop, 0);
  };
  RunReport report;
  try {
    report = run_suite(o, factory, out, err, cancel);
  } catch (const JobTerminated& t) {
    return terminated(t);
  } catch (...) {
    release();  // the input was refused before any trial: let the other ranks go
    throw;
  }
  release();  // --list runs nothing
  if (cancelled_elsewhere && report.exit_code == 0) {
    err << "mpi: " << cancelled_elsewhere << " trial(s) were cancelled on other ranks; run "
        << "again with --resume to finish\n";
    report.exit_code = static_cast<int>(core::ExitCode::kInterrupted);
  }
  return report;
}

}  // namespace crawlbench::distributed
