#include "batch/scheduler.hpp"

#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <map>
#include <sstream>
#include <thread>

#include "batch/executor.hpp"
#include "batch/records.hpp"
#include "batch/worker_resources.hpp"
#include "core/rng.hpp"

namespace crawlbench::batch {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

std::string seconds_text(double s) {
  std::ostringstream out;
  out.precision(6);
  out << s;
  return out.str();
}

json error_record_for(const SuiteSpec& suite, const TrialRef& ref, const std::string& message) {
  const ScenarioSpec& sc = suite.scenarios.at(ref.scenario);
  // Resolution is deterministic, so a crashed worker's trial can be resolved again here to
  // fill the record's parameters and hash; if even that fails, the record says so.
  try {
    const Trial trial = make_trial(suite, ref);
    TrialResult r;
    r.outcome = Outcome::kError;
    r.message = message;
    return trial_record(trial, r);
  } catch (const std::exception& e) {
    return unresolved_trial_record(suite.name, sc.name, ref.index,
                                   core::trial_seed(suite.seed, sc.name, ref.index),
                                   message + "; the trial does not resolve: " + e.what());
  }
}

bool write_all(int fd, const std::string& data) {
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

std::string describe_status(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    return "the worker process was killed by signal " + std::to_string(sig) + " (" +
           std::string(strsignal(sig)) + ")";
  }
  if (WIFEXITED(status)) {
    return "the worker process exited with status " + std::to_string(WEXITSTATUS(status)) +
           " without a result";
  }
  return "the worker process ended abnormally";
}

struct Worker {
  TrialRef ref;
  int fd = -1;
  std::string data;
  Clock::time_point start;
  bool killed_for_time = false;
};

void run_isolated(const SuiteSpec& suite, const std::vector<TrialRef>& trials,
                  const TrialRunner& runner, const SchedulerOptions& options,
                  const FinishedCallback& on_finished) {
  const size_t jobs = static_cast<size_t>(options.jobs > 0 ? options.jobs : default_jobs());
  std::map<pid_t, Worker> active;
  size_t next = 0;
  auto cancelled = [&] { return options.cancel && options.cancel->load(); };
  // The parent kills a worker that overruns its wall limit by this much: the cooperative
  // limit inside the worker should have ended it already.
  const double grace_s = std::max(1.0, 0.1 * options.wall_time_limit_s);
  while (next < trials.size() || !active.empty()) {
    while (!cancelled() && next < trials.size() && active.size() < jobs) {
      int pipe_fds[2];
      if (::pipe(pipe_fds) != 0) throw std::runtime_error("pipe() failed");
      const pid_t pid = ::fork();
      if (pid < 0) throw std::runtime_error(std::string("fork() failed: ") + std::strerror(errno));
      if (pid == 0) {
        ::close(pipe_fds[0]);
        ::signal(SIGINT, SIG_IGN);  // the parent decides what Ctrl-C means
        SchedulerOptions child = options;
        child.cancel = nullptr;
        std::optional<FinishedTrial> done;
        {
          // A worker process runs one trial: its resources end with it, before _exit.
          WorkerResources resources;
          done = run_one_trial(suite, trials[next], runner, child, &resources);
        }
        json message = {{"record", done->record},
                        {"trajectory", trajectory_to_json(done->trajectory)}};
        const bool ok =
            write_all(pipe_fds[1], message.dump(-1, ' ', false, json::error_handler_t::replace));
        ::close(pipe_fds[1]);
        ::_exit(ok ? 0 : 3);
      }
      ::close(pipe_fds[1]);
      active[pid] = Worker{trials[next], pipe_fds[0], {}, Clock::now(), false};
      ++next;
    }
    if (cancelled()) {
      for (auto& [pid, w] : active) ::kill(pid, SIGKILL);
    }
    std::vector<pollfd> fds;
    std::vector<pid_t> pids;
    for (auto& [pid, w] : active) {
      if (w.fd >= 0) {
        fds.push_back({w.fd, POLLIN, 0});
        pids.push_back(pid);
      }
    }
    if (!fds.empty()) ::poll(fds.data(), fds.size(), 50);
    for (size_t i = 0; i < fds.size(); ++i) {
      if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      Worker& w = active[pids[i]];
      char buffer[65536];
      const ssize_t n = ::read(w.fd, buffer, sizeof buffer);
      if (n > 0) {
        w.data.append(buffer, static_cast<size_t>(n));
      } else if (n == 0 || (n < 0 && errno != EINTR && errno != EAGAIN)) {
        ::close(w.fd);
        w.fd = -1;
      }
    }
    // Reap finished workers; kill those past their wall limit.
    for (auto it = active.begin(); it != active.end();) {
      Worker& w = it->second;
      const double elapsed = std::chrono::duration<double>(Clock::now() - w.start).count();
      if (options.wall_time_limit_s > 0 && elapsed > options.wall_time_limit_s + grace_s &&
          !w.killed_for_time) {
        ::kill(it->first, SIGKILL);
        w.killed_for_time = true;
      }
      int status = 0;
      if (w.fd >= 0 || ::waitpid(it->first, &status, WNOHANG) == 0) {
        if (w.fd < 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        ++it;
        continue;
      }
      if (!cancelled()) {
        FinishedTrial done;
        bool parsed = false;
        if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
          try {
            const json message = json::parse(w.data);
            done.record = message.at("record");
            done.trajectory = trajectory_from_json(message.at("trajectory"));
            parsed = true;
          } catch (const std::exception&) {
          }
        }
        if (!parsed) {
          const std::string why = w.killed_for_time ? "exceeded the wall-clock limit of " +
                                                          seconds_text(options.wall_time_limit_s) +
                                                          " s; the worker process was killed"
                                                    : describe_status(status);
          done.record = error_record_for(suite, w.ref, why);
          done.record["wall_time_s"] = elapsed;
          done.record["flags"].push_back("isolated_worker_failed");
        }
        try {
          on_finished(std::move(done));
        } catch (...) {
          // Recording failed (a full disk): the run stops, and no worker outlives it.
          for (auto& [pid, other] : active) {
            if (pid == it->first) continue;
            ::kill(pid, SIGKILL);
            ::waitpid(pid, nullptr, 0);
            if (other.fd >= 0) ::close(other.fd);
          }
          throw;
        }
      }
      it = active.erase(it);
    }
  }
}

}  // namespace

json trajectory_to_json(const std::vector<TrajectoryRow>& rows) {
  json a = json::array();
  for (const auto& r : rows) {
    json row = {r.time_s,    r.p_WR.x(), r.p_WR.y(),        r.p_WR.z(),         r.roll_rad,
                r.pitch_rad, r.yaw_rad,  r.joint_angle_rad, r.joint_target_rad, r.mode};
    if (!r.moved_debris.empty()) {
      json debris = json::array();
      for (const DebrisPose& d : r.moved_debris) {
        const core::Vec3 p = d.X_WP.translation();
        const Eigen::Quaterniond q(d.X_WP.linear());
        debris.push_back({d.piece, p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()});
      }
      row.push_back(std::move(debris));
    }
    a.push_back(std::move(row));
  }
  return a;
}

std::vector<TrajectoryRow> trajectory_from_json(const json& a) {
  std::vector<TrajectoryRow> rows;
  for (const auto& e : a) {
    TrajectoryRow r;
    r.time_s = e[0];
    r.p_WR = core::Vec3(e[1], e[2], e[3]);
    r.roll_rad = e[4];
    r.pitch_rad = e[5];
    r.yaw_rad = e[6];
    r.joint_angle_rad = e[7].get<std::array<double, 4>>();
    r.joint_target_rad = e[8].get<std::array<double, 4>>();
    r.mode = e[9].get<std::string>();
    if (e.size() > 10) {
      for (const auto& d : e[10]) {
        DebrisPose pose;
        pose.piece = d[0];
        pose.X_WP.translation() = core::Vec3(d[1], d[2], d[3]);
        pose.X_WP.linear() = Eigen::Quaterniond(d[4].get<double>(), d[5], d[6], d[7])
                                 .normalized()
                                 .toRotationMatrix();
        r.moved_debris.push_back(pose);
      }
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

int default_jobs() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

std::optional<FinishedTrial> run_one_trial(const SuiteSpec& suite, const TrialRef& ref,
                                           const TrialRunner& runner,
                                           const SchedulerOptions& options,
                                           WorkerResources* worker) {
  const Clock::time_point start = Clock::now();
  std::optional<Trial> trial;
  try {
    trial = make_trial(suite, ref);
  } catch (const std::exception& e) {
    FinishedTrial done;
    const ScenarioSpec& sc = suite.scenarios.at(ref.scenario);
    done.record = unresolved_trial_record(suite.name, sc.name, ref.index,
                                          core::trial_seed(suite.seed, sc.name, ref.index),
                                          std::string("the trial does not resolve: ") + e.what());
    return done;
  }
  TrialContext context;
  context.wall_time_limit_s = options.wall_time_limit_s;
  if (options.wall_time_limit_s > 0) {
    context.deadline = start + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(options.wall_time_limit_s));
  }
  context.cancel = options.cancel;
  context.record_trajectory = options.record_trajectories;
  context.worker = worker;
  TrialResult result;
  try {
    result = runner.run(*trial, context);
  } catch (const std::exception& e) {
    result = TrialResult{};
    result.outcome = Outcome::kError;
    result.message = std::string("the trial threw: ") + e.what();
  } catch (...) {
    result = TrialResult{};
    result.outcome = Outcome::kError;
    result.message = "the trial threw an exception of unknown type";
  }
  if (context.cancelled()) return std::nullopt;
  result.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  if (options.wall_time_limit_s > 0 && result.wall_time_s > options.wall_time_limit_s) {
    // Whatever the runner made of it, a trial past its wall limit did not finish in time.
    result.outcome = Outcome::kError;
    result.message =
        "exceeded the wall-clock limit of " + seconds_text(options.wall_time_limit_s) + " s";
  }
  FinishedTrial done;
  done.record = trial_record(*trial, result);
  done.trajectory = std::move(result.trajectory);
  return done;
}

void run_trials(const SuiteSpec& suite, const std::vector<TrialRef>& trials,
                const TrialRunner& runner, const SchedulerOptions& options,
                const FinishedCallback& on_finished) {
  if (options.isolate) {
    run_isolated(suite, trials, runner, options, on_finished);
    return;
  }
  TrialExecutor executor(suite, runner, options);
  for (const TrialRef& ref : trials) executor.submit(ref);
  // Cancelled trials and those stopped before they started come back without a record.
  for (size_t outstanding = trials.size(); outstanding > 0;) {
    for (TrialExecutor::Done& done : executor.take_finished(std::chrono::milliseconds(20))) {
      --outstanding;
      if (done.finished) on_finished(std::move(*done.finished));
    }
  }
}

}  // namespace crawlbench::batch
