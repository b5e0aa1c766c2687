// `crawlbench frontier` end to end with the synthetic runner, whose trials succeed while the
// step is below a capability drawn uniformly in [0.15, 0.45] m per trial: P(success | h) =
// (0.45 − h)/0.3, so 90 % is crossed at h = 0.18 m. Determinism across -j, resume, refusals.

#include "study/frontier.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "app/frontier_command.hpp"
#include "batch/records.hpp"
#include "core/error.hpp"
#include "synthetic_runner.hpp"

namespace crawlbench::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kSuite = R"(kind: suite
name: synthetic
seed: 77
success:
  goal: {x_min_m: 2.0}
  time_limit_s: 8
  tilt_limit_deg: 60
  stuck: {distance_m: 0.05, window_s: 3}
command: {v_mps: 0.5}
physics: {dt_s: 0.02}
scenarios:
  - name: step
    terrain: {type: synthetic, height_m: {uniform: [0.05, 0.5]}}
    start: {x_m: 0, y_m: 0, yaw_deg: {uniform: [-5, 5]}}
    trials: 10
  - name: swept
    terrain: {type: synthetic, height_m: {grid: [0.1, 0.2]}, behaviour: normal}
    command: {v_mps: {grid: [0.4, 0.5]}}
    trials: 2
)";

class Frontier : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("crawlbench_frontier_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "suite.yaml") << kSuite;
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  FrontierOptions options(const std::string& out, int jobs = 2) const {
    FrontierOptions o;
    o.run.suite_file = dir_ / "suite.yaml";
    o.run.output_dir = dir_ / out;
    o.run.jobs = jobs;
    o.run.progress = ProgressMode::kQuiet;
    o.scenario = "step";
    o.searched = parse_search_parameter("terrain.height_m");
    o.budget = 64;
    o.batch = 8;
    return o;
  }
  FrontierReport run(const FrontierOptions& o) {
    std::ostringstream out, err;
    const batch::RunnerFactory factory = [](const batch::SuiteSpec&) {
      return std::make_unique<batch::testing::SyntheticRunner>();
    };
    FrontierReport report = run_frontier(o, factory, out, err);
    printed_ = out.str();
    return report;
  }
  std::vector<std::string> stable_lines(const std::string& out) const {
    std::vector<std::string> lines;
    for (const json& r : batch::read_records(dir_ / out / "trials.jsonl")) {
      lines.push_back(batch::without_wall_time(r).dump());
    }
    return lines;
  }
  fs::path dir_;
  std::string printed_;
};

TEST_F(Frontier, FindsTheCrossingOfAKnownCurveAndRecordsItLikeARun) {
  FrontierOptions o = options("search");
  o.budget = 96;
  const FrontierReport report = run(o);
  ASSERT_EQ(report.lines.size(), 1u);
  const analysis::ThresholdEstimate& e = report.lines[0].estimate;
  EXPECT_EQ(report.lines[0].trials, 96u);
  EXPECT_EQ(report.trials_run, 96u);
  EXPECT_LT(e.lower, e.upper);
  // The true curve is linear, not logistic: the estimate is close, not exact.
  EXPECT_NEAR(e.median, 0.18, 0.04);
  EXPECT_LT(e.upper - e.lower, 0.15);
  EXPECT_FALSE(e.below_range || e.above_range);
  EXPECT_NE(printed_.find("terrain.height_m = "), std::string::npos) << printed_;
  // The range came from the scenario's uniform; every trial stays inside it.
  const std::vector<json> records = batch::read_records(dir_ / "search" / "trials.jsonl");
  ASSERT_EQ(records.size(), 96u);
  for (const json& r : records) {
    const double h = r["search"]["terrain.height_m"].get<double>();
    EXPECT_GE(h, 0.05);
    EXPECT_LE(h, 0.5);
    EXPECT_EQ(r["parameters"]["terrain.height_m"].get<double>(), h);
    EXPECT_TRUE(r["parameters"].contains("start.yaw_deg")) << "the other draws stay";
  }
  const json frontier = batch::read_json_file(dir_ / "search" / "frontier.json");
  EXPECT_EQ(frontier["lines"][0]["trials"], 96);
  EXPECT_EQ(frontier["lines"][0]["estimate"]["median"].get<double>(), e.median);
  EXPECT_EQ(frontier["lines"][0]["curve"].size(), 41u);
  EXPECT_TRUE(frontier["complete"].get<bool>());
  EXPECT_TRUE(fs::exists(dir_ / "search" / "summary.json"));
  EXPECT_TRUE(fs::exists(dir_ / "search" / "frontier.md"));
  EXPECT_EQ(batch::read_json_file(dir_ / "search" / "run.json")["frontier"]["scenario"], "step");
  // A recorded trial resolves again, from its record, to what was run (what the report and
  // replay do: src/report/recorded_trial.cpp).
  const json& last = records.back();
  const batch::SuiteSpec suite = batch::read_suite_file(dir_ / "suite.yaml");
  batch::TrialRef ref{0, last["trial_index"].get<uint64_t>(), last["trial_id"], {}};
  for (const auto& [key, value] : last["search"].items()) {
    ref.overrides.push_back({key, value.get<double>()});
  }
  EXPECT_EQ(batch::make_trial(suite, ref).scenario_hash, last["scenario_hash"]);
}

TEST_F(Frontier, SameTrialsAndEstimateWithOneAndFourWorkers) {
  const FrontierReport one = run(options("j1", 1));
  const FrontierReport four = run(options("j4", 4));
  EXPECT_EQ(stable_lines("j1"), stable_lines("j4"));
  EXPECT_EQ(one.lines[0].estimate.median, four.lines[0].estimate.median);
  EXPECT_EQ(one.lines[0].estimate.lower, four.lines[0].estimate.lower);
}

TEST_F(Frontier, AResumedSearchReusesItsTrialsAndEndsAsAnUninterruptedOne) {
  const FrontierReport whole = run(options("whole"));
  run(options("cut"));
  // Keep the first 21 records, as a kill in the third batch would.
  const std::vector<json> records = batch::read_records(dir_ / "cut" / "trials.jsonl");
  std::string kept;
  for (size_t i = 0; i < 21; ++i) kept += batch::record_line(records[i]);
  std::ofstream(dir_ / "cut" / "trials.jsonl", std::ios::trunc) << kept;
  FrontierOptions resumed = options("cut");
  resumed.run.resume = true;
  const FrontierReport report = run(resumed);
  EXPECT_EQ(report.trials_reused, 21u);
  EXPECT_EQ(report.trials_run, 64u - 21u);
  EXPECT_EQ(report.lines[0].estimate.median, whole.lines[0].estimate.median);
  auto sorted = [](std::vector<std::string> lines) {
    std::sort(lines.begin(), lines.end());
    return lines;
  };
  EXPECT_EQ(sorted(stable_lines("cut")), sorted(stable_lines("whole")));
  // Nothing left to run the second time.
  EXPECT_EQ(run(resumed).trials_run, 0u);
}

TEST_F(Frontier, RefusesToResumeAnotherSearch) {
  run(options("first"));
  FrontierOptions other = options("first");
  other.run.resume = true;
  other.target = 0.8;
  try {
    run(other);
    FAIL() << "resumed a search for another target";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frontier"), std::string::npos) << e.what();
  }
}

TEST_F(Frontier, SaysWhatIsWrongWithTheScenarioOrTheParameter) {
  const auto message = [&](FrontierOptions o) -> std::string {
    try {
      run(o);
    } catch (const core::InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  FrontierOptions o = options("bad");
  o.scenario = "stairs";
  EXPECT_NE(message(o).find("its scenarios: step, swept"), std::string::npos) << message(o);
  o = options("bad");
  o.searched = parse_search_parameter("terrain.width_m=0.1:0.2");
  EXPECT_NE(message(o).find("has no key 'terrain.width_m'"), std::string::npos) << message(o);
  o = options("bad");
  o.searched = parse_search_parameter("command.v_mps");
  EXPECT_NE(message(o).find("give the range"), std::string::npos) << message(o);
  o = options("bad");
  o.scenario = "swept";
  EXPECT_NE(message(o).find("sweeps 'command.v_mps'"), std::string::npos) << message(o);
  EXPECT_THROW(parse_search_parameter("terrain.height_m=0.1"), core::InputError);
  EXPECT_THROW(parse_search_parameter("terrain.height_m=a:b"), core::InputError);
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "run.json")) << "refused before any file is written";
}

TEST_F(Frontier, ASecondParameterGivesOneSearchPerSlice) {
  FrontierOptions o = options("contour");
  o.across = parse_search_parameter("command.v_mps=0.3:0.6");
  o.slices = 3;
  o.budget = 24;
  const FrontierReport report = run(o);
  ASSERT_EQ(report.lines.size(), 3u);
  EXPECT_EQ(*report.lines[0].across_value, 0.3);
  EXPECT_EQ(*report.lines[2].across_value, 0.6);
  for (const FrontierLine& line : report.lines) EXPECT_EQ(line.trials, 24u);
  EXPECT_EQ(batch::read_records(dir_ / "contour" / "trials.jsonl").size(), 72u);
  // The band holds the whole contour at 95 %: each slice's interval at 1 - 0.05/3.
  const json frontier = batch::read_json_file(dir_ / "contour" / "frontier.json");
  EXPECT_EQ(frontier["across"]["band"], "simultaneous");
  EXPECT_NEAR(frontier["across"]["slice_confidence"].get<double>(), 1.0 - 0.05 / 3, 1e-12);
  // Pointwise intervals: the same trials (the design does not depend on the level), each
  // interval at 95 % alone, so none wider.
  o.run.output_dir = dir_ / "pointwise";
  o.simultaneous_band = false;
  const FrontierReport pointwise = run(o);
  EXPECT_EQ(stable_lines("pointwise"), stable_lines("contour"));
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_LE(pointwise.lines[i].estimate.upper - pointwise.lines[i].estimate.lower,
              report.lines[i].estimate.upper - report.lines[i].estimate.lower);
  }
}

TEST_F(Frontier, TheCommandLineReadsTheRangesTheTrendAndTheBudget) {
  CLI::App app("crawlbench");
  app::CommandResult result;
  app::add_frontier_command(app, result, [](const batch::SuiteSpec&) {
    return std::make_unique<batch::testing::SyntheticRunner>();
  });
  const std::string suite = (dir_ / "suite.yaml").string();
  const std::string out = (dir_ / "cli").string();
  std::vector<std::string> args = {"crawlbench",
                                   "frontier",
                                   suite,
                                   "--scenario",
                                   "step",
                                   "--param",
                                   "terrain.height_m=0.1:0.4",
                                   "--param",
                                   "command.v_mps=0.3:0.5",
                                   "--slices",
                                   "2",
                                   "--budget",
                                   "8",
                                   "--target",
                                   "0.8",
                                   "--trend",
                                   "falling",
                                   "-q",
                                   "-o",
                                   out};
  std::reverse(args.begin(), args.end());
  args.pop_back();  // CLI11 takes the arguments reversed, without the program name
  testing::internal::CaptureStdout();
  app.parse(args);
  const std::string printed = testing::internal::GetCapturedStdout();
  EXPECT_EQ(result.exit_code, core::ExitCode::kOk);
  const json frontier = batch::read_json_file(dir_ / "cli" / "frontier.json");
  EXPECT_EQ(frontier["parameter"]["range"], json::array({0.1, 0.4}));
  EXPECT_EQ(frontier["across"]["range"], json::array({0.3, 0.5}));
  EXPECT_EQ(frontier["target"], 0.8);
  EXPECT_EQ(frontier["lines"].size(), 2u);
  EXPECT_NE(printed.find("command.v_mps = 0.5: terrain.height_m = "), std::string::npos) << printed;
}

}  // namespace
}  // namespace crawlbench::study
