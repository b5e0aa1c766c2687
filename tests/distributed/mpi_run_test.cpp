// `crawlbench run --mpi` under mpirun, with the synthetic runner (no physics): the same records
// as a local run; every rank takes trials from the queue; a rank killed with SIGKILL is
// reported with the trials it had in flight, and --resume completes the run.

#include "distributed/mpi_run.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "batch/records.hpp"
#include "common/files.hpp"

namespace crawlbench::distributed {

using batch::read_records;
using batch::trial_id;
using batch::without_wall_time;
namespace {

using crawlbench::testing::read_text;

namespace fs = std::filesystem;
using nlohmann::json;

// Trials of different lengths (sleep_ms), so that the queue has to balance them.
constexpr const char* kSuite = R"(kind: suite
name: mpi_synthetic
seed: 77
success:
  goal: {x_min_m: 2.0}
  time_limit_s: 8
  tilt_limit_deg: 60
command: {v_mps: 0.5}
physics: {dt_s: 0.01, sleep_ms: {choice: [0, 20, 60]}}
scenarios:
  - name: step
    terrain: {type: synthetic, height_m: {grid: [0.1, 0.25, 0.4]}}
    trials: 6
  - name: random
    terrain: {type: synthetic, height_m: {uniform: [0.1, 0.4]}}
    trials: 12
)";

// The launcher line: as root, OpenMPI needs to be told that this is meant.
std::string mpirun(int ranks) {
  return std::string(CRAWLBENCH_MPIRUN) + " --oversubscribe --allow-run-as-root -np " +
         std::to_string(ranks) + " ";
}

int shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// trials.jsonl lines without the wall-time fields, in file order (sorted at the end of a run).
std::vector<std::string> stable_lines(const fs::path& dir) {
  std::vector<std::string> lines;
  for (const json& r : read_records(dir / "trials.jsonl")) {
    lines.push_back(without_wall_time(r).dump());
  }
  return lines;
}

class MpiRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("crawlbench_mpi_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    suite_ = dir_ / "suite.yaml";
    std::ofstream(suite_) << kSuite;
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string run_line(const fs::path& out, const std::string& extra = "") const {
    return std::string(SYNTHETIC_CRAWLBENCH) + " run " + suite_.string() + " -q -o " +
           out.string() + " " + extra;
  }
  fs::path dir_, suite_;
};

TEST_F(MpiRun, TwoRanksGiveTheRecordsOfALocalRun) {
  ASSERT_EQ(shell(run_line(dir_ / "local", "-j 2 --record failures") + " > /dev/null 2>&1"), 0);
  const std::string log = (dir_ / "mpi.log").string();
  ASSERT_EQ(shell(mpirun(2) + run_line(dir_ / "mpi", "-j 2 --mpi --record failures") + " > " + log +
                  " 2>&1"),
            0)
      << read_text(log);
  const std::vector<std::string> local = stable_lines(dir_ / "local");
  ASSERT_EQ(local.size(), 30u);
  EXPECT_EQ(stable_lines(dir_ / "mpi"), local);
  for (const char* f : {"trials.csv", "summary.json", "summary.md", "suite.yaml", "run.json"}) {
    EXPECT_TRUE(fs::exists(dir_ / "mpi" / f)) << f;
  }
  EXPECT_EQ(json::parse(read_text(dir_ / "mpi" / "run.json"))["mpi"]["ranks"], 2);
  // Trajectories travel too (as JSON rows) and are written by rank 0 byte for byte the same.
  size_t trajectories = 0;
  for (const auto& entry : fs::directory_iterator(dir_ / "local" / "trajectories")) {
    ++trajectories;
    const fs::path other = dir_ / "mpi" / "trajectories" / entry.path().filename();
    EXPECT_EQ(read_text(other), read_text(entry.path())) << other;
  }
  EXPECT_GT(trajectories, 0u);
  EXPECT_LT(trajectories, 30u);
  // Both ranks took trials from the queue, and every trial was handed out once.
  std::map<int, int> per_rank;
  std::set<std::string> ids;
  std::ifstream queue(dir_ / "mpi" / "mpi_queue.log");
  for (std::string line; std::getline(queue, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    int rank = -1;
    std::string id;
    fields >> rank >> id;
    ++per_rank[rank];
    EXPECT_TRUE(ids.insert(id).second) << id << " handed out twice";
  }
  EXPECT_EQ(ids.size(), 30u);
  EXPECT_GT(per_rank[0], 0);
  EXPECT_GT(per_rank[1], 0);
}

TEST_F(MpiRun, ListAndRefusedInputReleaseTheOtherRanks) {
  const std::string log = (dir_ / "list.log").string();
  ASSERT_EQ(shell(mpirun(2) + run_line(dir_ / "listed", "--mpi --list") + " > " + log + " 2>&1"),
            0);
  EXPECT_NE(read_text(log).find("30 trials of suite 'mpi_synthetic'"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "listed"));
  // An output folder that holds results without --resume: rank 0 refuses, nobody hangs.
  ASSERT_EQ(shell(run_line(dir_ / "done", "-j 2 --trials 1") + " > /dev/null 2>&1"), 0);
  EXPECT_EQ(shell(mpirun(2) + run_line(dir_ / "done", "--mpi") + " > " + log + " 2>&1"), 2);
  EXPECT_NE(read_text(log).find("already holds results"), std::string::npos) << read_text(log);
}

TEST_F(MpiRun, ARankWithAnotherSuiteIsLeftOutAndTheRunCompletes) {
  // MPMD launch: rank 1 is given a suite file of another content (as on a node whose copy
  // differs). It must refuse to run trials, and rank 0 must run them all.
  std::string other = kSuite;
  other.replace(other.find("seed: 77"), 8, "seed: 78");
  const fs::path other_suite = dir_ / "other.yaml";
  std::ofstream(other_suite) << other;
  ASSERT_EQ(shell(run_line(dir_ / "local", "-j 2") + " > /dev/null 2>&1"), 0);
  const fs::path out = dir_ / "mpi";
  std::string rank1 = run_line(out, "-j 2 --mpi");
  rank1.replace(rank1.find(suite_.string()), suite_.string().size(), other_suite.string());
  const std::string log = (dir_ / "mpi.log").string();
  ASSERT_EQ(shell(std::string(CRAWLBENCH_MPIRUN) + " --oversubscribe --allow-run-as-root -np 1 " +
                  run_line(out, "-j 2 --mpi") + " : -np 1 " + rank1 + " > " + log + " 2>&1"),
            0)
      << read_text(log);
  EXPECT_NE(read_text(log).find("rank 1 cannot run trials"), std::string::npos) << read_text(log);
  EXPECT_EQ(stable_lines(out), stable_lines(dir_ / "local"));
  EXPECT_EQ(read_text(out / "mpi_queue.log").find("\n1 "), std::string::npos);
}

// `crawlbench frontier --mpi`: each round of the search spread over the ranks. The values a
// round tries depend only on the outcomes before it, so the records and the estimate are those of
// a local search; ranks wait between rounds, and a refused resume lets them go.
TEST_F(MpiRun, AFrontierSearchOverTwoRanksIsTheLocalSearch) {
  const auto frontier_line = [&](const fs::path& out, const std::string& extra) {
    return std::string(SYNTHETIC_CRAWLBENCH) + " frontier " + suite_.string() +
           " --scenario random --param terrain.height_m --budget 24 --batch 6 -q -o " +
           out.string() + " " + extra;
  };
  ASSERT_EQ(shell(frontier_line(dir_ / "local", "-j 2") + " > /dev/null 2>&1"), 0);
  const std::string log = (dir_ / "mpi.log").string();
  ASSERT_EQ(shell(mpirun(2) + frontier_line(dir_ / "mpi", "-j 1 --mpi") + " > " + log + " 2>&1"), 0)
      << read_text(log);
  ASSERT_EQ(stable_lines(dir_ / "local").size(), 24u);
  EXPECT_EQ(stable_lines(dir_ / "mpi"), stable_lines(dir_ / "local"));
  const json local = json::parse(read_text(dir_ / "local" / "frontier.json"));
  const json mpi = json::parse(read_text(dir_ / "mpi" / "frontier.json"));
  EXPECT_EQ(mpi["lines"][0]["estimate"], local["lines"][0]["estimate"]);
  EXPECT_EQ(mpi["lines"][0]["rounds"].size(), 4u);
  EXPECT_EQ(json::parse(read_text(dir_ / "mpi" / "run.json"))["mpi"]["ranks"], 2);
  const std::string queue = read_text(dir_ / "mpi" / "mpi_queue.log");
  EXPECT_NE(queue.find("\n1 "), std::string::npos) << "rank 1 took trials\n" << queue;
  // Resumed with another target: refused on rank 0, and rank 1 is let go (no hang).
  EXPECT_EQ(shell(mpirun(2) + frontier_line(dir_ / "mpi", "--mpi --resume --target 0.8") + " > " +
                  log + " 2>&1"),
            2)
      << read_text(log);
}

/// The pid of the rank `rank` of the job writing to `out` (OpenMPI puts the rank into each
/// process's environment), or -1.
pid_t find_rank(const fs::path& out, int rank) {
  const std::string want_env = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = read_text(entry.path() / "cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    if (cmdline.find(SYNTHETIC_CRAWLBENCH) != 0 || cmdline.find(out.string()) == std::string::npos)
      continue;
    std::string environ = read_text(entry.path() / "environ");
    std::istringstream vars(environ);
    for (std::string var; std::getline(vars, var, '\0');) {
      if (var == want_env) return static_cast<pid_t>(std::stoi(name));
    }
  }
  return -1;
}

TEST_F(MpiRun, AKilledRankIsReportedAndResumeCompletesTheRun) {
  // Slow trials of three lengths, two slots per rank: the slots of rank 1 run out of step, so
  // whenever it is killed it has a trial in flight (between two trials of one slot there are
  // a few milliseconds without).
  std::string slow = kSuite;
  slow.replace(slow.find("sleep_ms: {choice: [0, 20, 60]}"), 31,
               "sleep_ms: {choice: [100, 170, 230]}");
  std::ofstream(suite_) << slow;
  const fs::path out = dir_ / "killed";
  const fs::path log = dir_ / "killed.log";
  const pid_t launcher = fork();
  ASSERT_GE(launcher, 0);
  if (launcher == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    const std::string command = "exec " + mpirun(2) + run_line(out, "-j 2 --mpi");
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until a few trials are recorded, then kill rank 1 as a crash would. The deadline only
  // ends a run that never starts: under ASan with its slow unwinder and a loaded machine, two
  // ranks took more than 10 s to record their first four trials.
  pid_t victim = -1;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(180);
  while (std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!fs::exists(out / "trials.jsonl") || read_records(out / "trials.jsonl").size() < 4)
      continue;
    victim = find_rank(out, 1);
    if (victim > 0) break;
  }
  ASSERT_GT(victim, 0) << "rank 1 not found; log:\n" << read_text(log);
  ASSERT_EQ(::kill(victim, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(launcher, &status, 0), launcher);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_NE(WEXITSTATUS(status), 0) << "mpirun reports the dead rank";
  const std::string text = read_text(log);

  // What is recorded stays; the queue log names the trials in flight, at least rank 1's.
  const std::vector<json> recorded = read_records(out / "trials.jsonl");
  EXPECT_GE(recorded.size(), 4u);
  EXPECT_LT(recorded.size(), 30u);
  std::set<std::string> unrecorded;
  {
    std::set<std::string> have;
    for (const json& r : recorded) have.insert(r["trial_id"].get<std::string>());
    std::ifstream queue(out / "mpi_queue.log");
    for (std::string line; std::getline(queue, line);) {
      std::istringstream fields(line);
      int rank = -1;
      std::string id;
      if (line[0] != '#' && fields >> rank >> id && !have.count(id)) unrecorded.insert(id);
    }
  }
  const std::vector<QueueAssignment> in_flight = handed_out(out / "mpi_queue.log", unrecorded);
  bool rank1 = false;
  for (const QueueAssignment& a : in_flight) rank1 = rank1 || a.rank == 1;
  EXPECT_TRUE(rank1) << "the killed rank's trial is among the trials in flight";
  // Rank 0, ended by mpirun with SIGTERM, printed them too, on the line of their rank.
  const size_t line_start = text.find("  rank 1:");
  ASSERT_NE(line_start, std::string::npos) << text;
  const std::string line = text.substr(line_start, text.find('\n', line_start) - line_start);
  for (const QueueAssignment& a : in_flight) {
    if (a.rank == 1) {
      EXPECT_NE(line.find(" " + a.trial_id), std::string::npos) << text;
    }
  }
  EXPECT_NE(text.find("--resume"), std::string::npos) << text;

  // --resume (again under MPI) runs the rest: the records of a local run.
  const std::string resume_log = (dir_ / "resume.log").string();
  ASSERT_EQ(shell(mpirun(2) + run_line(out, "-j 2 --mpi --resume") + " > " + resume_log + " 2>&1"),
            0)
      << read_text(resume_log);
  EXPECT_NE(read_text(resume_log).find("handed out but not recorded"), std::string::npos)
      << read_text(resume_log);
  // Sleeping trials take no CPU: -j 4 keeps the local run short.
  ASSERT_EQ(shell(run_line(dir_ / "local", "-j 4") + " > /dev/null 2>&1"), 0);
  const std::vector<std::string> local = stable_lines(dir_ / "local");
  ASSERT_EQ(local.size(), 30u);
  EXPECT_EQ(stable_lines(out), local);
}

}  // namespace
}  // namespace crawlbench::distributed
