// The real physics trial through the binary: the same suite with -j1, with -j2, as two merged
// shards and (when MPI is built) under mpirun with two ranks gives the same trial records,
// apart from the wall-time fields; and an external controller's reused child gives the records
// of fresh ones.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/command_run.hpp"
#include "common/files.hpp"

namespace crawlbench {
namespace {

using crawlbench::testing::read_text;

namespace fs = std::filesystem;

// The records of a run, without the fields that measure the machine rather than the trial.
std::vector<nlohmann::json> records(const fs::path& dir) {
  std::vector<nlohmann::json> out;
  std::ifstream in(dir / "trials.jsonl");
  for (std::string line; std::getline(in, line);) {
    nlohmann::json record = nlohmann::json::parse(line);
    record.erase("wall_time_s");
    record.erase("real_time_factor");
    record.erase("compute");  // tick times and calibration: the machine, not the trial
    out.push_back(record);
  }
  return out;
}

// Four short real trials (flat and a 0.10 m step, drawn speeds and yaws) and their records
// from a plain -j1 run, the reference every other way of running them must reproduce.
class RunDeterminism : public ::testing::Test {
 protected:
  fs::path dir_ =
      fs::temp_directory_path() / ("crawlbench_determinism_" + std::to_string(::getpid()));
  std::string suite_;

  void SetUp() override {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    suite_ = (dir_ / "suite.yaml").string();
    std::ofstream(suite_) << "kind: suite\nname: determinism\nseed: 11\n"
                          << "robot: " << CRAWLBENCH_SOURCE_DIR << "/assets/crawler/robot.yaml\n"
                          << R"(controller: kanazawa2025
map_source: oracle
command: {type: constant, v_mps: {uniform: [0.15, 0.25]}}
success: {goal: {x_min_m: 0.5}, time_limit_s: 4}
scenarios:
  - name: flat
    terrain: {type: flat}
    start: {yaw_deg: {uniform: [-5, 5]}}
    trials: 3
  - name: step
    terrain: {type: step, height_m: 0.1, distance_m: 0.3, length_m: 1.0}
    trials: 1
  # Wood debris, every piece loose: pushed, tipped and put to sleep by the solver.
  - name: loose_rubble
    terrain: {type: rubble, distance_m: 0.7, length_m: 1.0, field_width_m: 1.0, density: 0.3,
              size_min_m: 0.08, size_max_m: 0.2, height_min_m: 0.02, height_max_m: 0.06,
              material_density_kg_m3: 600}
    success: {goal: {x_min_m: 1.5}, time_limit_s: 5}
    trials: 2
)";
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `crawlbench run SUITE -q <arguments> -o DIR/<name>`; returns the exit code.
  int run(const std::string& arguments, const std::string& name) {
    const testing::CommandRun r = testing::run_crawlbench("run " + suite_ + " -q " + arguments +
                                                          " -o " + (dir_ / name).string());
    if (r.exit_code != 0) ADD_FAILURE() << r.output;
    return r.exit_code;
  }

  std::vector<nlohmann::json> reference() {
    if (run("-j 1", "j1") != 0) return {};
    std::vector<nlohmann::json> j1 = records(dir_ / "j1");
    EXPECT_EQ(j1.size(), 6u);
    for (const nlohmann::json& r : j1) {
      EXPECT_NE(r["outcome"], "error") << r.dump();
      EXPECT_GT(r["metrics"]["steps"].get<int>(), 100) << "the physics ran";
    }
    return j1;
  }
};

TEST_F(RunDeterminism, ThreadsAndShardsGiveIdenticalRecords) {
  const std::vector<nlohmann::json> j1 = reference();
  ASSERT_EQ(j1.size(), 6u);
  ASSERT_EQ(run("-j 2", "j2"), 0);
  ASSERT_EQ(run("-j 1 --shard 0/2", "s0"), 0);
  ASSERT_EQ(run("-j 1 --shard 1/2", "s1"), 0);
  const testing::CommandRun merge =
      testing::run_crawlbench("merge " + (dir_ / "s0").string() + " " + (dir_ / "s1").string() +
                              " -o " + (dir_ / "merged").string());
  ASSERT_EQ(merge.exit_code, 0) << merge.output;
  EXPECT_EQ(records(dir_ / "j2"), j1);
  EXPECT_EQ(records(dir_ / "merged"), j1);
}

// A worker reuses its external child across its trials (the child's `reset` starts each): with
// -j 1 one child runs every trial, with --isolate every trial starts a fresh one. The records
// must not tell which.
TEST_F(RunDeterminism, AReusedExternalChildGivesTheRecordsOfFreshOnes) {
  std::ofstream(suite_) << "kind: suite\nname: external_reuse\nseed: 5\n"
                        << "robot: " << CRAWLBENCH_SOURCE_DIR << "/assets/crawler/robot.yaml\n"
                        << "controller: {command: [python3, " << CRAWLBENCH_SOURCE_DIR
                        << "/tests/examples/external/leveling_controller.py]}\n"
                        << R"(map_source: oracle
command: {type: constant, v_mps: 0.2}
success: {goal: {x_min_m: 0.4}, time_limit_s: 3}
scenarios:
  - name: step
    terrain: {type: step, height_m: {uniform: [0.04, 0.1]}, distance_m: 0.3, length_m: 1.0}
    start: {yaw_deg: {uniform: [-10, 10]}}
    trials: 4
)";
  ASSERT_EQ(run("-j 1", "reused"), 0);
  ASSERT_EQ(run("-j 2 --isolate", "fresh"), 0);
  const std::vector<nlohmann::json> reused = records(dir_ / "reused");
  ASSERT_EQ(reused.size(), 4u);
  for (const nlohmann::json& r : reused) {
    EXPECT_NE(r["outcome"], "error") << r.dump();
    EXPECT_GT(r["metrics"]["steps"].get<int>(), 100) << "the physics ran";
  }
  EXPECT_EQ(records(dir_ / "fresh"), reused);
}

#ifdef CRAWLBENCH_MPIRUN
TEST_F(RunDeterminism, TwoMpiRanksGiveTheRecordsOfALocalRun) {
  const std::vector<nlohmann::json> j1 = reference();
  ASSERT_EQ(j1.size(), 6u);
  // As root OpenMPI refuses to start unless told that this is meant.
  const testing::CommandRun mpi = testing::run_command(
      std::string(CRAWLBENCH_MPIRUN) + " --oversubscribe --allow-run-as-root -np 2 " +
      CRAWLBENCH_BINARY + " run " + suite_ + " -q -j 1 --mpi -o " + (dir_ / "mpi").string());
  ASSERT_EQ(mpi.exit_code, 0) << mpi.output;
  EXPECT_EQ(records(dir_ / "mpi"), j1);
  // Rank 1 ran some of them: its records came back through rank 0.
  EXPECT_NE(read_text(dir_ / "mpi" / "mpi_queue.log").find("\n1 "), std::string::npos);
}
#endif

}  // namespace
}  // namespace crawlbench
