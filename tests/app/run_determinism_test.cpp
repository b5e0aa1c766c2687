// The real physics trial through the binary: the same suite with -j1, with -j2 and as two
// merged shards gives the same trial records, apart from the wall-time fields.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

int run(const std::string& arguments) {
  const std::string command =
      std::string(CRAWLBENCH_BINARY) + " " + arguments + " > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The records of a run, without the fields that measure the machine rather than the trial.
std::vector<nlohmann::json> records(const fs::path& dir) {
  std::vector<nlohmann::json> out;
  std::ifstream in(dir / "trials.jsonl");
  for (std::string line; std::getline(in, line);) {
    nlohmann::json record = nlohmann::json::parse(line);
    record.erase("wall_time_s");
    record.erase("real_time_factor");
    out.push_back(record);
  }
  return out;
}

TEST(RunDeterminism, ThreadsAndShardsGiveIdenticalRecords) {
  const fs::path dir =
      fs::temp_directory_path() / ("crawlbench_determinism_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path suite = dir / "suite.yaml";
  std::ofstream(suite) << "kind: suite\nname: determinism\nseed: 11\n"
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
)";
  const std::string s = suite.string();
  ASSERT_EQ(run("run " + s + " -j 1 -q -o " + (dir / "j1").string()), 0);
  ASSERT_EQ(run("run " + s + " -j 2 -q -o " + (dir / "j2").string()), 0);
  ASSERT_EQ(run("run " + s + " -j 1 --shard 0/2 -q -o " + (dir / "s0").string()), 0);
  ASSERT_EQ(run("run " + s + " -j 1 --shard 1/2 -q -o " + (dir / "s1").string()), 0);
  ASSERT_EQ(run("merge " + (dir / "s0").string() + " " + (dir / "s1").string() + " -o " +
                (dir / "merged").string()),
            0);
  const std::vector<nlohmann::json> j1 = records(dir / "j1");
  ASSERT_EQ(j1.size(), 4u);
  for (const nlohmann::json& r : j1) {
    EXPECT_NE(r["outcome"], "error") << r.dump();
    EXPECT_GT(r["metrics"]["steps"].get<int>(), 100) << "the physics ran";
  }
  EXPECT_EQ(records(dir / "j2"), j1);
  EXPECT_EQ(records(dir / "merged"), j1);
  fs::remove_all(dir);
}

}  // namespace
