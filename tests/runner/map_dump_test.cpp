// `crawlbench run --dump-maps`: the controller's map and decisions at chosen times, from a real
// trial (the paper's 0.20 m step, oracle map, about 2 s) and through the command line.

#include "runner/map_dump.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "batch/selection.hpp"
#include "batch/suite.hpp"
#include "common/command_run.hpp"
#include "common/files.hpp"
#include "core/error.hpp"
#include "perception/grid_map.hpp"

namespace crawlbench::runner {

using batch::expand_trials;
using batch::make_trial;
using batch::Outcome;
using batch::read_suite_file;
using batch::SuiteSpec;
using batch::trial_id;
using batch::TrialContext;
using batch::TrialRef;
using batch::TrialResult;
using batch::TrialSelection;
namespace {

using crawlbench::testing::read_text;

namespace fs = std::filesystem;
using crawlbench::testing::run_crawlbench;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("crawlbench_map_dump_" + name);
  fs::remove_all(dir);
  return dir;
}

TEST(ParseDumpTimes, ListsOfNonNegativeSeconds) {
  EXPECT_EQ(parse_dump_times("2.5"), std::vector<double>({2.5}));
  EXPECT_EQ(parse_dump_times("0,6,9.75"), std::vector<double>({0, 6, 9.75}));
  for (const char* bad : {"", "x", "1,,2", "-1", "3s", "nan", "1e999"}) {
    EXPECT_THROW(parse_dump_times(bad), core::InputError) << bad;
  }
  try {
    parse_dump_times("1,abc");
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'abc'"), std::string::npos) << e.what();
  }
}

TEST(MapDumper, WritesTheMapAndTheDecisionsOfTheTickAtEachTime) {
  const fs::path out = fresh_dir("runner");
  const fs::path file = fs::path(CRAWLBENCH_SOURCE_DIR) / "configs/suites/paper.yaml";
  const SuiteSpec suite = read_suite_file(file);
  TrialSelection selection;
  selection.trial_id = "step_020#0";
  const std::vector<TrialRef> refs = expand_trials(suite, selection);
  ASSERT_EQ(refs.size(), 1u);
  // 4.01 s falls between two 20 Hz ticks; 4.02 s lies before the next one: one dump for both.
  auto dumper = std::make_shared<MapDumper>(out, std::vector<double>{4.02, 0.0, 4.01, 1000.0});
  const SimulationRunner runner(suite.file.parent_path(), map_dump_observer(dumper));
  const TrialResult result = runner.run(make_trial(suite, refs.front()), TrialContext{});
  ASSERT_EQ(result.outcome, Outcome::kSuccess) << result.message;
  EXPECT_EQ(dumper->written(), 2u);  // 1000 s is after the trial's end

  const fs::path start = out / "maps" / "step_020__0" / "t0.00";
  const fs::path later = out / "maps" / "step_020__0" / "t4.01";
  ASSERT_TRUE(fs::exists(start / "tick.json"));
  ASSERT_TRUE(fs::exists(later / "tick.json"));
  EXPECT_FALSE(fs::exists(out / "maps" / "step_020__0" / "t4.02"));
  for (perception::Layer layer : perception::kAllLayers) {
    const std::string name(perception::layer_name(layer));
    EXPECT_TRUE(fs::exists(later / ("map_" + name + ".png"))) << name;
  }
  // map.csv: a header naming every layer and one row per cell of the ±0.8 × ±0.4 m grid.
  std::ifstream csv(later / "map.csv");
  std::string header, line;
  std::getline(csv, header);
  for (perception::Layer layer : perception::kAllLayers) {
    EXPECT_NE(header.find(std::string(perception::layer_name(layer))), std::string::npos);
  }
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 41 * 21);

  const nlohmann::json tick = nlohmann::json::parse(read_text(later / "tick.json"));
  EXPECT_EQ(tick["trial_id"], "step_020#0");
  EXPECT_DOUBLE_EQ(tick["requested_time_s"].get<double>(), 4.01);
  EXPECT_GE(tick["time_s"].get<double>(), 4.01);
  EXPECT_LT(tick["time_s"].get<double>(), 4.01 + 0.05);  // the next 20 Hz tick
  // At 4 s the robot (0.2 m/s from x = 0) is at the step's edge (x = 1 m), partly up.
  EXPECT_GT(tick["p_WR_m"][0].get<double>(), 0.6);
  EXPECT_LT(tick["p_WR_m"][0].get<double>(), 1.1);
  EXPECT_TRUE(tick["mode"] == "driving" || tick["mode"] == "traversing") << tick["mode"];
  ASSERT_EQ(tick["algorithm1"].size(), 4u);
  for (int f = 0; f < 4; ++f) {
    const nlohmann::json& search = tick["algorithm1"][f];
    if (search["unknown"].get<bool>()) continue;  // held its previous target
    EXPECT_DOUBLE_EQ(tick["joint_targets_rad"][f].get<double>(),
                     search["joint_angle_rad"].get<double>())
        << f;
  }
  EXPECT_TRUE(tick["pose_target_B"].contains("pitch_rad"));
  EXPECT_TRUE(tick["reference_points_B"].contains("h_ref_front_m"));
  EXPECT_GT(tick["contacts"].size(), 0u);
  const nlohmann::json first = nlohmann::json::parse(read_text(start / "tick.json"));
  EXPECT_DOUBLE_EQ(first["time_s"].get<double>(), 0.0);
  fs::remove_all(out);
}

TEST(RunDumpMaps, CommandLineWritesTheDumpsAndRefusesBadTimes) {
  const fs::path out = fresh_dir("cli");
  const std::string suite = std::string(CRAWLBENCH_SOURCE_DIR) + "/configs/suites/paper.yaml";
  const auto ok = run_crawlbench("run " + suite + " --trial 'step_020#0' -q -o " + out.string() +
                                 " --dump-maps 1,2");
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("maps: 2 dumps in"), std::string::npos) << ok.output;
  EXPECT_TRUE(fs::exists(out / "maps" / "step_020__0" / "t1.00" / "map_h_ref.png"));
  EXPECT_TRUE(fs::exists(out / "maps" / "step_020__0" / "t2.00" / "tick.json"));
  EXPECT_TRUE(fs::exists(out / "trials.jsonl"));  // the run itself is as without the option

  const auto bad = run_crawlbench("run " + suite + " --trial 'step_020#0' -q -o " +
                                  (out / "bad").string() + " --dump-maps 1,soon");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("'soon' is not a simulated time"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(out / "bad" / "trials.jsonl"));
  fs::remove_all(out);
}

}  // namespace
}  // namespace crawlbench::runner
