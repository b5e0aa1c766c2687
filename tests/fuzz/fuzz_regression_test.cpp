// Every seed and every kept regression input of each fuzz target, through the target's body:
// none may crash or throw anything but the documented input errors (the body catches those).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "app/config_kinds.hpp"
#include "fuzz/fuzz_targets.hpp"

namespace crawlbench::fuzz {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = CRAWLBENCH_SOURCE_DIR;
const fs::path kRegressions = kSource / "tests/fuzz/regressions";

// libFuzzer's -timeout in scripts/fuzz.sh: an input slower than this is a finding (a hang).
constexpr double kInputTimeLimitS = 5.0;

std::vector<SeedInput> regression_inputs(std::string_view target) {
  std::vector<SeedInput> inputs;
  const fs::path dir = kRegressions / target;
  if (!fs::is_directory(dir)) return inputs;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().filename() != "README.md") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files) {
    inputs.push_back({fs::relative(file, kSource).string(), read_file_bytes(file)});
  }
  return inputs;
}

void run_target(std::string_view name, size_t min_seeds) {
  const Target* target = find_target(name);
  ASSERT_NE(target, nullptr) << name;
  const std::vector<SeedInput> seeds = target->seeds(kSource);
  EXPECT_GE(seeds.size(), min_seeds) << "the seed corpus of " << name << " lost its files";
  std::vector<SeedInput> inputs = seeds;
  for (SeedInput& input : regression_inputs(name)) inputs.push_back(std::move(input));
  for (const SeedInput& input : inputs) {
    SCOPED_TRACE(input.name);
    const auto start = std::chrono::steady_clock::now();
    try {
      target->body(reinterpret_cast<const uint8_t*>(input.bytes.data()), input.bytes.size());
    } catch (const std::exception& e) {
      ADD_FAILURE() << "escaped the body: " << e.what();
    } catch (...) {
      ADD_FAILURE() << "a non-standard exception escaped the body";
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(seconds, kInputTimeLimitS) << "took " << seconds << " s";
  }
}

TEST(FuzzRegression, Config) { run_target("config", 30); }
TEST(FuzzRegression, Robot) { run_target("robot", 3); }
TEST(FuzzRegression, Mesh) { run_target("mesh", 10); }
TEST(FuzzRegression, Heightmap) { run_target("heightmap", 2); }
TEST(FuzzRegression, Results) { run_target("results", 3); }
TEST(FuzzRegression, ExternalReply) { run_target("external_reply", 5); }

TEST(FuzzRegression, EveryTargetIsTested) {
  for (const Target& t : targets()) {
    const std::string name(t.name);
    EXPECT_TRUE(name == "config" || name == "robot" || name == "mesh" || name == "heightmap" ||
                name == "results" || name == "external_reply")
        << "add a TEST for the fuzz target " << name;
  }
}

// A regression folder whose name is no target would never be read.
TEST(FuzzRegression, EveryRegressionFolderNamesATarget) {
  ASSERT_TRUE(fs::is_directory(kRegressions)) << kRegressions;
  for (const auto& entry : fs::directory_iterator(kRegressions)) {
    if (!entry.is_directory()) continue;
    EXPECT_NE(find_target(entry.path().filename().string()), nullptr) << entry.path();
  }
}

// The config target reads every kind `crawlbench validate` knows.
TEST(FuzzRegression, ConfigTargetReadsEveryConfigKind) {
  const std::vector<std::string> fuzzed = fuzzed_config_kinds();
  for (const app::ConfigKind& kind : app::config_kinds()) {
    EXPECT_NE(std::find(fuzzed.begin(), fuzzed.end(), kind.name), fuzzed.end())
        << "the config fuzz target does not read kind '" << kind.name << "'";
  }
}

}  // namespace
}  // namespace crawlbench::fuzz
