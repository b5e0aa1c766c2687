// The run's input files: content hashes on known values, how two lists differ, and which
// files the physics runner names for a trial (robot, meshes, terrain data, a plugin).
#include "batch/inputs.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>

#include "batch/suite.hpp"
#include "runner/simulation_runner.hpp"

namespace crawlbench::batch {

using runner::SimulationRunner;
namespace {

namespace fs = std::filesystem;

fs::path temp_file(const std::string& name, const std::string& content) {
  const fs::path file =
      fs::temp_directory_path() / ("crawlbench_inputs_" + std::to_string(getpid()) + "_" + name);
  std::ofstream(file, std::ios::binary) << content;
  return file;
}

TEST(Inputs, HashesTheBytesWithFnv1a64) {
  // Published FNV-1a 64 test vectors.
  EXPECT_EQ(hash_input_file(temp_file("empty", "")).hash, "cbf29ce484222325");
  EXPECT_EQ(hash_input_file(temp_file("a", "a")).hash, "af63dc4c8601ec8c");
  const InputFile foobar = hash_input_file(temp_file("foobar", "foobar"));
  EXPECT_EQ(foobar.hash, "85944171f73967e8");
  EXPECT_EQ(foobar.bytes, 6u);
  // More than one read chunk (1 MiB): the same as hashing the whole in one go would give.
  std::string big(3u << 20, 'x');
  big[(1u << 20) + 7] = 'y';
  const InputFile a = hash_input_file(temp_file("big", big));
  big[(1u << 20) + 7] = 'x';
  EXPECT_NE(a.hash, hash_input_file(temp_file("big", big)).hash);
  EXPECT_EQ(a.bytes, 3u << 20);
  EXPECT_THROW(hash_input_file("/nonexistent/crawlbench/input"), core::FileError);
}

TEST(Inputs, NamesEveryFileThatDiffers) {
  const std::vector<InputFile> before = {{"/a", "1", 1}, {"/b", "2", 1}, {"/c", "3", 1}};
  const std::vector<InputFile> after = {{"/a", "1", 1}, {"/b", "9", 1}, {"/d", "4", 1}};
  EXPECT_TRUE(input_differences(before, before).empty());
  const std::vector<std::string> lines = input_differences(before, after);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "/b: changed (hash 2 -> 9)");
  EXPECT_EQ(lines[1], "/c: only in the first");
  EXPECT_EQ(lines[2], "/d: only in the second");
  // Round trip through run.json.
  nlohmann::json context;
  context["inputs"] = inputs_json(after);
  EXPECT_TRUE(input_differences(inputs_from_json(context), after).empty());
  EXPECT_TRUE(inputs_from_json(nlohmann::json::object()).empty());  // a run before inputs
}

bool has_file_ending(const std::vector<InputFile>& inputs, const std::string& tail) {
  return std::any_of(inputs.begin(), inputs.end(), [&](const InputFile& i) {
    const std::string f = i.file.string();
    return f.size() >= tail.size() && f.compare(f.size() - tail.size(), tail.size(), tail) == 0;
  });
}

TEST(Inputs, ThePhysicsRunnerNamesTheRobotItsMeshesAndTheTerrainData) {
  const fs::path source = CRAWLBENCH_SOURCE_DIR;
  const fs::path suite_file = temp_file("suite.yaml", R"(kind: suite
name: inputs
seed: 1
success: {goal: {x_min_m: 2.0}, time_limit_s: 10}
scenarios:
  - name: dem
    terrain: dem_hill
    trials: 2
  - name: flat
    terrain: {type: flat}
    trials: 1
)");
  SuiteReadOptions options;
  options.terrain_dirs = {source / "terrains"};
  const SuiteSpec suite = read_suite_file(suite_file, options);
  const SimulationRunner runner(source / "configs" / "suites");
  const std::vector<InputFile> inputs = suite_inputs(suite, runner);
  EXPECT_TRUE(has_file_ending(inputs, "terrains/data/hill_dem.csv"));
  EXPECT_TRUE(has_file_ending(inputs, "assets/crawler/robot.yaml"));
  EXPECT_TRUE(has_file_ending(inputs, "assets/crawler/crawler.urdf"));
  for (const char* mesh : {"chassis.obj", "track_front.obj", "track_mid.obj", "track_rear.obj",
                           "flipper_root.obj", "flipper_tip.obj"}) {
    EXPECT_TRUE(has_file_ending(inputs, std::string("assets/crawler/meshes/") + mesh)) << mesh;
  }
  // Each once, though three trials name them.
  EXPECT_EQ(inputs.size(), 9u);
}

}  // namespace
}  // namespace crawlbench::batch
