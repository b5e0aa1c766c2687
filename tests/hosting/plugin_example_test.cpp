// Acceptance of the plugin API (issue 10): the example plugin, built as a separate CMake
// project against the *installed* header and package config (as a user would), runs a suite
// and gives the same trial records as the same rule built in (imu_leveling) — and so does the
// example Python controller over the JSON-lines protocol, in isolated worker processes and with
// one child reused across trials.

#include <gtest/gtest.h>

#include "user_controller_test_util.hpp"

namespace crawlbench::testing {
namespace {

const std::string kSource = CRAWLBENCH_SOURCE_DIR;

/// A 0.20 m step approached for 6 s: the leveling rule raises the front flippers on the edge.
/// Two grid points over the gain, so that a swept parameter reaches the plugin too.
std::string suite(const std::string& controller) {
  return "kind: suite\nname: leveling\nseed: 7\nrobot: " + kSource +
         "/assets/crawler/robot.yaml\n"
         "map_source: {type: oracle}\nphysics: {belt_friction: 1.5}\n"
         "controller: " +
         controller +
         "\n"
         "success: {goal: {x_min_m: 4.0}, time_limit_s: 6}\n"
         "scenarios:\n"
         "  - name: step\n"
         "    terrain: {type: step, height_m: 0.20, distance_m: 1.0, length_m: 1.5}\n"
         "    trials: 1\n";
}

TEST(PluginExample, BuiltOutOfTreeAgainstTheInstallGivesTheBuiltinRecords) {
  const TempDir dir("crawlbench_plugin_example");
  const std::string prefix = (dir.path / "prefix").string();
  // 1. Install crawlbench (binary, header, package config) into a fresh prefix.
  CommandRun r =
      run_command("cmake --install " + std::string(CRAWLBENCH_BUILD_DIR) + " --prefix " + prefix);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(std::filesystem::exists(prefix + "/include/crawlbench/controller.hpp"));
  // 2. Configure and build the example plugin as its own project against that prefix only.
  const std::string build = (dir.path / "plugin-build").string();
  r = run_command("cmake -S " + kSource + "/tests/examples/plugin -B " + build +
                  " -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=" + prefix);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_command("cmake --build " + build);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string plugin = build + "/libleveling_plugin.so";
  ASSERT_TRUE(std::filesystem::exists(plugin)) << r.output;

  // 3. The same suite with the built-in rule, the plugin and the Python example, run by the
  // installed crawlbench; -j and --isolate differ between the runs.
  const std::string crawlbench = prefix + "/bin/crawlbench";
  const std::string params = "{gain_per_s: {grid: [1.0, 3.0]}, deadband_deg: 1.0}";
  struct Run {
    std::string name, controller, options;
  };
  const std::vector<Run> runs = {
      {"builtin", "{type: imu_leveling, gain_per_s: {grid: [1.0, 3.0]}, deadband_deg: 1.0}",
       "-j 1"},
      {"plugin", "{plugin: " + plugin + ", params: " + params + "}", "-j 2"},
      {"external",
       "{command: [/usr/bin/python3, " + kSource +
           "/tests/examples/external/leveling_controller.py], params: " + params + "}",
       "-j 2 --isolate"},
      // One worker: both trials on one child, the second after a `reset`.
      {"external_reused",
       "{command: [/usr/bin/python3, " + kSource +
           "/tests/examples/external/leveling_controller.py], params: " + params + "}",
       "-j 1"},
  };
  std::map<std::string, std::map<std::string, nlohmann::json>> records;
  for (const Run& run : runs) {
    const std::string file = dir.write(run.name + ".yaml", suite(run.controller));
    const std::string out = (dir.path / ("out-" + run.name)).string();
    r = run_command(crawlbench + " run " + file + " -q -o " + out + " " + run.options);
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << run.name << ":\n" << r.output;
    records[run.name] = read_records(out);
    ASSERT_EQ(records[run.name].size(), 2u) << run.name;
  }
  for (auto& [name, by_id] : records) {
    for (auto& [id, record] : by_id) {
      EXPECT_NE(record["outcome"], "error") << name << " " << id << ": " << record["message"];
      // Wall-clock fields and tick times differ run to run; the scenario hash is the hash of
      // the trial's resolved document, whose controller block is what differs on purpose.
      for (const char* key : {"wall_time_s", "real_time_factor", "compute", "scenario_hash"}) {
        record.erase(key);
      }
      // The swept gain is `controller.params.gain_per_s` for the plugin and the external
      // controller, `controller.gain_per_s` for the built-in: the same value under two paths.
      nlohmann::json parameters = nlohmann::json::object();
      for (const auto& [path, value] : record["parameters"].items()) {
        std::string key = path;
        if (key.rfind("controller.params.", 0) == 0) key.erase(10, 7);
        parameters[key] = value;
      }
      record["parameters"] = parameters;
    }
  }
  // The leveling rule did move the flippers (the comparison is not of idle controllers).
  EXPECT_GT(records["builtin"]["step#0"]["metrics"]["flipper_travel_total_rad"].get<double>(), 0.2);
  EXPECT_NE(records["builtin"]["step#0"]["metrics"], records["builtin"]["step#1"]["metrics"]);
  EXPECT_EQ(records["plugin"], records["builtin"]);
  EXPECT_EQ(records["external"], records["builtin"]);
  EXPECT_EQ(records["external_reused"], records["builtin"]);
}

}  // namespace
}  // namespace crawlbench::testing
