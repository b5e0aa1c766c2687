// The real physics trial through the binary under mpirun: `crawlbench run --mpi` with two ranks
// gives the trial records of a local run, apart from the wall-time fields. (Threads and merged
// shards against a local run: run_determinism_test.cpp.)

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

int shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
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

TEST(MpiRunDeterminism, TwoRanksGiveTheRecordsOfALocalRun) {
  const fs::path dir =
      fs::temp_directory_path() / ("crawlbench_mpi_determinism_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path suite = dir / "suite.yaml";
  std::ofstream(suite) << "kind: suite\nname: mpi_determinism\nseed: 11\n"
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
  const std::string run = std::string(CRAWLBENCH_BINARY) + " run " + suite.string() + " -q -j 1 ";
  ASSERT_EQ(shell(run + "-o " + (dir / "local").string() + " > /dev/null 2>&1"), 0);
  // As root OpenMPI refuses to start unless told that this is meant.
  const std::string log = (dir / "mpi.log").string();
  ASSERT_EQ(shell(std::string(CRAWLBENCH_MPIRUN) + " --oversubscribe --allow-run-as-root -np 2 " +
                  run + "--mpi -o " + (dir / "mpi").string() + " > " + log + " 2>&1"),
            0)
      << read_text(log);
  const std::vector<nlohmann::json> local = records(dir / "local");
  ASSERT_EQ(local.size(), 4u);
  for (const nlohmann::json& r : local) {
    EXPECT_NE(r["outcome"], "error") << r.dump();
    EXPECT_GT(r["metrics"]["steps"].get<int>(), 100) << "the physics ran";
  }
  EXPECT_EQ(records(dir / "mpi"), local);
  // Rank 1 ran some of them: its records came back through rank 0.
  EXPECT_NE(read_text(dir / "mpi" / "mpi_queue.log").find("\n1 "), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
