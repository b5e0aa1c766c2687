// `crawlbench bench` runs this build's benchmark programs: listing, a real run of one cheap
// benchmark with its JSON, and clear errors for what does not exist.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "common/command_run.hpp"

namespace crawlbench {
namespace {

using testing::CommandRun;

CommandRun run(const std::string& arguments) { return testing::run_crawlbench(arguments); }

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

TEST(BenchCommand, ListsEveryProgramOfTheBuildWithItsBenchmarks) {
  const CommandRun r = run("bench --list");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* name : {"terrain_bench", "sim_bench", "sensors_bench", "control_bench",
                           "BM_OracleBuild", "BM_PerceptionAndControlTick"}) {
    EXPECT_TRUE(contains(r.output, name)) << name << " missing from:\n" << r.output;
  }
}

TEST(BenchCommand, RunsOneBenchmarkAndWritesItsNumbers) {
  const std::filesystem::path out = std::filesystem::temp_directory_path() /
                                    ("crawlbench_bench_" + std::to_string(::getpid()) + ".json");
  const CommandRun r =
      run("bench terrain_bench --filter BM_OracleBuild --min-time 0.01 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "BM_OracleBuild")) << r.output;
  EXPECT_TRUE(contains(r.output, "triangles=")) << "counters missing from the table:\n" << r.output;

  std::ifstream in(out);
  ASSERT_TRUE(in) << out;
  const nlohmann::json combined = nlohmann::json::parse(in);
  std::filesystem::remove(out);
  EXPECT_FALSE(combined["revision"].get<std::string>().empty());
  ASSERT_EQ(combined["programs"].size(), 1u);
  const nlohmann::json& program = combined["programs"][0];
  EXPECT_EQ(program["name"], "terrain_bench");
  EXPECT_EQ(program["exit_status"], 0);
  ASSERT_EQ(program["benchmarks"].size(), 1u) << program.dump(2);
  const nlohmann::json& bench = program["benchmarks"][0];
  EXPECT_EQ(bench["name"], "BM_OracleBuild");
  EXPECT_GT(bench["real_time"].get<double>(), 0.0);
  EXPECT_GT(bench["iterations"].get<long>(), 0);
  EXPECT_GT(bench["triangles"].get<double>(), 0.0);
}

TEST(BenchCommand, ComparesWithABaselineRawAndNormalisedByTheCalibration) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("crawlbench_bench_compare_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string base = (dir / "base.json").string();
  const std::string args = "bench terrain_bench --filter BM_OracleBuild --min-time 0.01";
  CommandRun r = run(args + " --out " + base);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(base);
  nlohmann::json baseline = nlohmann::json::parse(in);
  ASSERT_GT(baseline["calibration"]["cpu_us"].get<double>(), 0.0) << baseline.dump(1);
  // A baseline from a machine "twice as fast": its times and its calibration halved, so the
  // raw ratio is about 2 and the normalised one about 1.
  for (nlohmann::json& run_ : baseline["programs"][0]["benchmarks"]) {
    run_["cpu_time"] = run_["cpu_time"].get<double>() / 2;
  }
  baseline["calibration"]["cpu_us"] = baseline["calibration"]["cpu_us"].get<double>() / 2;
  std::ofstream(base) << baseline.dump();
  r = run(args + " --compare " + base);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "normalised by the calibration")) << r.output;
  EXPECT_TRUE(contains(r.output, "terrain_bench BM_OracleBuild")) << r.output;
  EXPECT_TRUE(contains(r.output, "geometric mean")) << r.output;
  // Not a baseline: bad input, naming the file.
  std::ofstream(base) << "{\"a\": 1}";
  r = run(args + " --compare " + base);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "base.json: not a benchmark baseline")) << r.output;
  std::filesystem::remove_all(dir);
}

TEST(BenchCommand, UnknownProgramIsBadInputWithASuggestion) {
  const CommandRun r = run("bench terain_bench");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "did you mean terrain_bench")) << r.output;
}

TEST(BenchCommand, MissingManifestSaysHowToGetOne) {
  const CommandRun r = run("bench --manifest /nonexistent/benchmarks.txt");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "CRAWLBENCH_BUILD_BENCHMARKS")) << r.output;
}

}  // namespace
}  // namespace crawlbench
