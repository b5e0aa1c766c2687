// The Slurm job scripts of scripts/slurm with the synthetic runner (no physics):
// - driven by hand with the environment Slurm gives an array task (always runs);
// - submitted to a local single-node Slurm (slurmctld + slurmd + munged, started by
//   scripts/slurm/local-cluster.sh): the job array of shards, the merge job that depends on it,
//   and the srun + MPI script. Skipped only where slurm-wlm is not installed or we are not
//   root; CI installs it (scripts/install-deps.sh) and runs as root.
// Each compares the merged records with a local run's, apart from the wall-time fields.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "batch/records.hpp"
#include "common/files.hpp"

namespace crawlbench::distributed {

using batch::read_records;
using batch::without_wall_time;
namespace {

using crawlbench::testing::read_text;

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kSuite = R"(kind: suite
name: slurm_synthetic
seed: 5
success:
  goal: {x_min_m: 2.0}
  time_limit_s: 8
  tilt_limit_deg: 60
command: {v_mps: 0.5}
physics: {dt_s: 0.01}
scenarios:
  - name: step
    terrain: {type: synthetic, height_m: {grid: [0.1, 0.25, 0.4]}}
    trials: 3
  - name: random
    terrain: {type: synthetic, height_m: {uniform: [0.1, 0.4]}}
    trials: 8
)";
constexpr size_t kTrials = 17;

const std::string kScripts = std::string(CRAWLBENCH_SOURCE_DIR) + "/scripts/slurm/";

int shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// What a command printed on stdout (trailing newline removed).
std::string capture(const std::string& command) {
  std::string text;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return text;
  char buffer[4096];
  while (size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) text.append(buffer, n);
  ::pclose(pipe);
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

std::vector<std::string> stable_lines(const fs::path& dir) {
  std::vector<std::string> lines;
  for (const json& r : read_records(dir / "trials.jsonl")) {
    lines.push_back(without_wall_time(r).dump());
  }
  return lines;
}

class SlurmScripts : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("crawlbench_slurm_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    suite_ = dir_ / "suite.yaml";
    std::ofstream(suite_) << kSuite;
    ASSERT_EQ(shell(std::string(SYNTHETIC_CRAWLBENCH) + " run " + suite_.string() + " -q -j 2 -o " +
                    (dir_ / "local").string() + " > /dev/null 2>&1"),
              0);
    local_ = stable_lines(dir_ / "local");
    ASSERT_EQ(local_.size(), kTrials);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path dir_, suite_;
  std::vector<std::string> local_;
};

TEST_F(SlurmScripts, ArrayTasksDrivenByTheirEnvironmentThenMergeGiveTheLocalRecords) {
  const fs::path study = dir_ / "study";
  const std::string env = std::string("CRAWLBENCH=") + SYNTHETIC_CRAWLBENCH + " ";
  // An array --array=3-5: task ids need not start at 0.
  for (int task = 3; task <= 5; ++task) {
    ASSERT_EQ(shell(env + "SLURM_ARRAY_TASK_ID=" + std::to_string(task) +
                    " SLURM_ARRAY_TASK_MIN=3 SLURM_ARRAY_TASK_MAX=5 SLURM_ARRAY_TASK_COUNT=3 " +
                    "SLURM_CPUS_PER_TASK=2 bash " + kScripts + "array.sbatch " + suite_.string() +
                    " " + study.string() + " -q > /dev/null 2>&1"),
              0)
        << "task " << task;
  }
  EXPECT_TRUE(fs::exists(study / "shards" / "0" / "trials.jsonl"));
  EXPECT_TRUE(fs::exists(study / "shards" / "2" / "trials.jsonl"));
  EXPECT_FALSE(fs::exists(study / "shards" / "3"));
  // A task run again (Slurm requeued it) continues its shard instead of failing.
  ASSERT_EQ(shell(env + "SLURM_ARRAY_TASK_ID=4 SLURM_ARRAY_TASK_MIN=3 SLURM_ARRAY_TASK_MAX=5 " +
                  "SLURM_ARRAY_TASK_COUNT=3 bash " + kScripts + "array.sbatch " + suite_.string() +
                  " " + study.string() + " -q > /dev/null 2>&1"),
            0);
  ASSERT_EQ(
      shell(env + "bash " + kScripts + "merge.sbatch " + study.string() + " > /dev/null 2>&1"), 0);
  EXPECT_EQ(stable_lines(study / "merged"), local_);
  const json merged = json::parse(read_text(study / "merged" / "run.json"));
  ASSERT_EQ(merged["merged_from"].size(), 3u);
  EXPECT_EQ(merged["merged_from"][1]["shard"], "1/3");
  // A strided array cannot be a set of shards.
  EXPECT_EQ(shell(env + "SLURM_ARRAY_TASK_ID=0 SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_MAX=4 " +
                  "SLURM_ARRAY_TASK_COUNT=3 bash " + kScripts + "array.sbatch " + suite_.string() +
                  " " + (dir_ / "strided").string() + " > /dev/null 2>&1"),
            2);
}

/// A single-node Slurm for the tests of this suite, or the reason there is none.
class LocalSlurm : public SlurmScripts {
 protected:
  static void SetUpTestSuite() {
    if (shell("command -v slurmctld > /dev/null && command -v slurmd > /dev/null && "
              "command -v munged > /dev/null") != 0) {
      skip_ = "slurm-wlm and munge are not installed here (scripts/install-deps.sh installs them)";
      return;
    }
    if (geteuid() != 0) {
      skip_ = "starting a local slurmd needs root";
      return;
    }
    cluster_ = fs::temp_directory_path() / ("crawlbench_slurm_cluster_" + std::to_string(getpid()));
    // Ports of our own, so that a cluster of another test run does not collide with this one.
    const int port = 20000 + 2 * (getpid() % 10000);
    const std::string conf =
        capture("CRAWLBENCH_SLURM_PORT=" + std::to_string(port) + " bash " + kScripts +
                "local-cluster.sh start " + cluster_.string() + " 2>&1");
    if (conf.empty() || conf.find("slurm.conf") == std::string::npos || !fs::exists(conf)) {
      start_error_ = "local-cluster.sh start failed: " + conf;
      return;
    }
    ::setenv("SLURM_CONF", conf.c_str(), 1);
  }
  static void TearDownTestSuite() {
    if (!cluster_.empty()) {
      shell("bash " + kScripts + "local-cluster.sh stop " + cluster_.string());
      fs::remove_all(cluster_);
    }
  }
  void SetUp() override {
    if (!skip_.empty()) GTEST_SKIP() << skip_;
    ASSERT_TRUE(start_error_.empty()) << start_error_;
    SlurmScripts::SetUp();
  }
  /// Waits until none of `jobs` (space-separated ids) is queued or running.
  static bool wait_for(const std::string& jobs, double timeout_s) {
    std::string list = jobs;
    std::replace(list.begin(), list.end(), ' ', ',');
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      if (capture("squeue -h -j " + list + " 2>/dev/null").empty()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    return false;
  }
  /// "COMPLETED 0:0" for a job that ended well: its state and exit code, as scontrol keeps
  /// them for MinJobAge (300 s) after the end.
  static std::string job_state(const std::string& job) {
    const std::string info = capture("scontrol show job -o " + job + " 2>&1");
    auto field = [&](const std::string& key) {
      const size_t at = info.find(key + "=");
      if (at == std::string::npos) return std::string("?");
      const size_t begin = at + key.size() + 1;
      return info.substr(begin, info.find(' ', begin) - begin);
    };
    return field("JobState") + " " + field("ExitCode");
  }
  static std::string skip_, start_error_;
  static fs::path cluster_;
};
std::string LocalSlurm::skip_, LocalSlurm::start_error_;
fs::path LocalSlurm::cluster_;

TEST_F(LocalSlurm, JobArrayOfShardsAndTheDependentMergeGiveTheLocalRecords) {
  const fs::path study = dir_ / "study";
  const std::string jobs =
      capture(std::string("CRAWLBENCH=") + SYNTHETIC_CRAWLBENCH + " bash " + kScripts +
              "submit.sh " + suite_.string() + " " + study.string() + " 3 -q");
  ASSERT_NE(jobs.find(' '), std::string::npos) << "submit.sh printed: " << jobs;
  ASSERT_TRUE(wait_for(jobs, 60)) << capture("squeue 2>&1");
  EXPECT_EQ(job_state(jobs.substr(jobs.find(' ') + 1)), "COMPLETED 0:0");
  ASSERT_TRUE(fs::exists(study / "merged" / "trials.jsonl"))
      << read_text(study / "logs" / "merge.log") << read_text(study / "logs" / "shard-0.log");
  EXPECT_EQ(stable_lines(study / "merged"), local_);
  for (int shard = 0; shard < 3; ++shard) {
    const json run = json::parse(read_text(study / "shards" / std::to_string(shard) / "run.json"));
    EXPECT_EQ(run["selection"]["shard"], std::to_string(shard) + "/3");
  }
}

TEST_F(LocalSlurm, SrunMpiScriptGivesTheLocalRecords) {
#ifndef CRAWLBENCH_HAVE_MPI
  GTEST_SKIP() << "built without MPI (CRAWLBENCH_WITH_MPI=OFF or no MPI found): no run --mpi";
#endif
  const fs::path out = dir_ / "mpi";
  const std::string log = (dir_ / "mpi.log").string();
  // Polled rather than `sbatch --wait`, whose polling interval grows to 10 s.
  const std::string job =
      capture(std::string("CRAWLBENCH=") + SYNTHETIC_CRAWLBENCH +
              " sbatch --parsable --ntasks=2 --cpus-per-task=1 -o " + log + " " + kScripts +
              "mpi.sbatch " + suite_.string() + " " + out.string() + " -q");
  ASSERT_FALSE(job.empty());
  ASSERT_TRUE(wait_for(job, 60)) << capture("squeue 2>&1");
  ASSERT_EQ(job_state(job), "COMPLETED 0:0") << read_text(log);
  EXPECT_EQ(stable_lines(out), local_);
  EXPECT_EQ(json::parse(read_text(out / "run.json"))["mpi"]["ranks"], 2);
}

}  // namespace
}  // namespace crawlbench::distributed
