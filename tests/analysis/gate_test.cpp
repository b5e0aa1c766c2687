// The gate on hand-made records (each rule, paired and unpaired regression tests, baselines),
// its junit.xml checked against the JUnit schema (tests/analysis/junit.xsd, with xmllint) and
// read by a JUnit consumer (python3-junitparser), and the SQLite history on runs of the
// synthetic runner (queried with the sqlite3 shell).

#include "analysis/gate.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "analysis/history.hpp"
#include "analysis/junit.hpp"
#include "app/gate_command.hpp"
#include "batch/compute.hpp"
#include "batch/records.hpp"
#include "study/run.hpp"
#include "synthetic_runner.hpp"

namespace crawlbench::analysis {

using batch::GateConfig;
using batch::GateRule;
using batch::kReferenceCalibrationUs;
using batch::RunnerFactory;
using batch::SuiteSpec;
using batch::trial_id;
using study::ProgressMode;
using study::run_suite;
using study::RunOptions;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

json context(const std::vector<std::string>& order, const std::string& suite = "s") {
  return {{"suite", suite},
          {"suite_hash", "abc"},
          {"seed", 7},
          {"scenario_order", order},
          {"started_at", "2026-01-31T12:00:00Z"},
          {"host", "testhost"},
          {"statistics", {{"confidence", 0.95}, {"reliability_confidence", 0.9}, {"bins", 5}}}};
}

/// One record; `seed` defaults to one derived from the index, as if both runs shared seeds.
json record(const std::string& scenario, uint64_t index, const std::string& outcome,
            double tilt_deg = 20.0, int collisions = 0, std::optional<uint64_t> seed = {}) {
  return {{"trial_id", scenario + "#" + std::to_string(index)},
          {"suite", "s"},
          {"scenario", scenario},
          {"trial_index", index},
          {"seed", seed.value_or(1000 + index)},
          {"parameters", {{"command.v_mps", 0.2 + 0.001 * double(index)}}},
          {"outcome", outcome},
          {"message", ""},
          {"metrics",
           {{"max_tilt_rad", tilt_deg * kRadPerDeg},
            {"max_abs_pitch_rad", tilt_deg * kRadPerDeg},
            {"max_abs_roll_rad", 0.0},
            {"hull_collisions", collisions}}},
          {"wall_time_s", 1.5}};
}

/// `n` trials of `scenario`, the first `successes` succeeding, the rest tipped over.
std::vector<json> trials(const std::string& scenario, size_t n, size_t successes,
                         double tilt_deg = 20.0, int collisions = 0, uint64_t seed_offset = 0) {
  std::vector<json> out;
  for (size_t i = 0; i < n; ++i) {
    out.push_back(record(scenario, i, i < successes ? "success" : "tipped_over", tilt_deg,
                         collisions,
                         seed_offset ? std::optional<uint64_t>(seed_offset + i) : std::nullopt));
  }
  return out;
}

GateRun run_of(std::vector<std::vector<json>> groups, const std::string& source = "run") {
  std::vector<json> records;
  std::vector<std::string> order;
  for (auto& g : groups) {
    order.push_back(g.front()["scenario"]);
    records.insert(records.end(), g.begin(), g.end());
  }
  GateRun r = gate_run_from_records(context(order), records);
  r.source = source;
  return r;
}

const GateCheck& check(const GateReport& report, const std::string& scenario,
                       const std::string& rule) {
  for (const GateCheck& c : report.checks) {
    if (c.scenario == scenario && c.rule == rule) return c;
  }
  throw std::runtime_error("no check " + rule + " on " + scenario);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

GateConfig rules(GateRule rule) {
  GateConfig c;
  c.rules.push_back(std::move(rule));
  return c;
}

TEST(Gate, PassesOnAGoodRun) {
  GateRule rule;
  rule.min_success_rate = 0.9;
  rule.min_success_lower_bound = 0.7;  // Wilson 95 % lower bound of 10/10 is 0.7225
  rule.max_p95_tilt_deg = 30;
  rule.max_collision_rate = 0.5;
  rule.max_errors = 0;
  const GateReport r = evaluate_gate(rules(rule), run_of({trials("step", 10, 10)}), nullptr);
  EXPECT_TRUE(r.passed) << gate_text(r);
  EXPECT_EQ(r.checks.size(), 5u);
  EXPECT_EQ(r.failed(), 0u);
  EXPECT_TRUE(contains(check(r, "step", "min_success_rate").detail, "1.000 (10/10) >= 0.900"));
  EXPECT_TRUE(contains(check(r, "step", "min_success_lower_bound").detail, "0.722"));
  EXPECT_TRUE(contains(check(r, "step", "max_p95_tilt_deg").detail, "20.0 deg <= 30.0 deg"));
  EXPECT_TRUE(contains(gate_text(r), "gate: PASS (0 of 5 checks failed)"));
}

TEST(Gate, EachRuleFailsWithItsNumbers) {
  GateRule rule;
  rule.min_success_rate = 0.9;
  rule.min_success_lower_bound = 0.6;
  rule.max_p95_tilt_deg = 15;
  rule.max_collision_rate = 0.5;
  rule.max_errors = 0;
  std::vector<json> step = trials("step", 10, 7, 20.0, 1);
  step[9]["outcome"] = "error";
  const GateReport r = evaluate_gate(rules(rule), run_of({step}), nullptr);
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.failed(), 5u) << gate_text(r);
  EXPECT_TRUE(contains(check(r, "step", "min_success_rate").detail, "0.700 (7/10) < 0.900"));
  // Wilson 95 % interval of 7/10: [0.3968, 0.8922].
  EXPECT_TRUE(contains(check(r, "step", "min_success_lower_bound").detail, "0.397"));
  EXPECT_TRUE(contains(check(r, "step", "max_p95_tilt_deg").detail, "20.0 deg > 15.0 deg"));
  EXPECT_TRUE(contains(check(r, "step", "max_collision_rate").detail, "1.000 > 0.500"));
  EXPECT_TRUE(contains(check(r, "step", "max_errors").detail, "errors 1 > 0"));
  EXPECT_TRUE(contains(gate_text(r), "FAIL  step"));
}

TEST(Gate, RulesApplyByGlob) {
  GateRule rule;
  rule.scenarios = "step_*";
  rule.min_success_rate = 0.5;
  const GateReport r = evaluate_gate(
      rules(rule),
      run_of({trials("step_020", 4, 4), trials("step_040", 4, 1), trials("stairs", 4, 0)}),
      nullptr);
  EXPECT_EQ(r.checks.size(), 2u);  // stairs is not a step_*
  EXPECT_TRUE(check(r, "step_020", "min_success_rate").passed);
  EXPECT_FALSE(check(r, "step_040", "min_success_rate").passed);
}

TEST(Gate, AGlobThatMatchesNothingFails) {
  GateRule rule;
  rule.scenarios = "stairs_*";
  rule.min_success_rate = 0.5;
  const GateReport r = evaluate_gate(rules(rule), run_of({trials("step", 4, 4)}), nullptr);
  EXPECT_FALSE(r.passed);
  EXPECT_FALSE(check(r, "stairs_*", "rule.matches").passed);
}

TEST(Gate, PairedRegressionIsSignificant) {
  const GateRun baseline = run_of({trials("step", 10, 10)}, "base");
  const GateRun candidate = run_of({trials("step", 10, 0)}, "cand");
  const GateReport r = evaluate_gate(GateConfig{}, candidate, &baseline);
  EXPECT_FALSE(r.passed);
  const GateCheck& c = check(r, "step", "regression.success");
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(c.numbers["test"], "mcnemar_exact");
  EXPECT_EQ(c.numbers["regressed"], 10);
  EXPECT_NEAR(c.numbers["p_value"].get<double>(), 1.0 / 1024.0, 1e-15);
  EXPECT_TRUE(contains(c.detail, "success 0/10 vs baseline 10/10")) << c.detail;
  EXPECT_TRUE(contains(c.detail, "10 regressed, 0 improved")) << c.detail;
  EXPECT_TRUE(contains(c.detail, "significant regression")) << c.detail;
}

TEST(Gate, ARegressionNamesTheWaysOfFailingThatGrew) {
  // Baseline: 2 of 10 tip over backwards. Candidate: the same 2, and 6 more roll onto their
  // right side: the rollover mechanism grew from 0 to 6, the backwards one did not.
  const auto end = [](double roll, double pitch) {
    return json{{"roll_rad", roll},
                {"pitch_rad", pitch},
                {"mode", "traversing"},
                {"recent_contacts", json::array({"main_belt"})}};
  };
  std::vector<json> base = trials("step", 10, 8), cand = trials("step", 10, 2);
  for (size_t i = 8; i < 10; ++i) {
    base[i]["metrics"]["end"] = end(0.0, -1.4);
    cand[i]["metrics"]["end"] = end(0.0, -1.4);
  }
  for (size_t i = 2; i < 8; ++i) cand[i]["metrics"]["end"] = end(1.4, 0.1);
  const GateRun baseline = run_of({base}, "base");
  const GateRun candidate = run_of({cand}, "cand");
  const GateReport report = evaluate_gate(GateConfig{}, candidate, &baseline);
  const GateCheck& c = check(report, "step", "regression.success");
  EXPECT_FALSE(c.passed);
  EXPECT_TRUE(contains(c.detail,
                       "failures that grew: tipped over onto its right, in traversing mode 0 -> 6"))
      << c.detail;
  EXPECT_FALSE(contains(c.detail, "backwards")) << c.detail;
  ASSERT_EQ(c.numbers["grown_failure_mechanisms"].size(), 1u);
  EXPECT_EQ(c.numbers["grown_failure_mechanisms"][0]["trials"], 6);
  // A baseline file keeps the mechanisms, so the gate names them against it as well.
  EXPECT_EQ(baseline_json(baseline)["scenarios"][0]["failure_clusters"][0]["trials"], 2);
}

TEST(Gate, PairsCountOnlyDiscordantTrials) {
  // Baseline: trials 0-6 succeed; candidate: 3-9 succeed. b = 3 (0, 1, 2), c = 3 (7, 8, 9):
  // the rates are equal, p = P(X >= 3 | Bin(6, 1/2)) = 42/64.
  const GateRun baseline = run_of({trials("step", 10, 7)});
  std::vector<json> shifted = trials("step", 10, 10);
  for (size_t i : {0, 1, 2}) shifted[i]["outcome"] = "stuck";
  const GateRun candidate = run_of({shifted});
  const GateReport r = evaluate_gate(GateConfig{}, candidate, &baseline);
  const GateCheck& c = check(r, "step", "regression.success");
  EXPECT_TRUE(c.passed);
  EXPECT_NEAR(c.numbers["p_value"].get<double>(), 42.0 / 64.0, 1e-15);
}

TEST(Gate, ConfidenceSetsTheLevel) {
  // b = 3, c = 0: p = 1/8. Not significant at 0.95, significant at 0.8 (alpha 0.2).
  const GateRun baseline = run_of({trials("step", 10, 10)});
  const GateRun candidate = run_of({trials("step", 10, 7)});
  EXPECT_TRUE(evaluate_gate(GateConfig{}, candidate, &baseline).passed);
  GateOptions loose;
  loose.confidence = 0.8;
  const GateReport r = evaluate_gate(GateConfig{}, candidate, &baseline, loose);
  EXPECT_FALSE(r.passed);
  EXPECT_TRUE(contains(check(r, "step", "regression.success").detail,
                       "p = 0.125 (mid-p 0.0625) < 0.2: significant regression"))
      << check(r, "step", "regression.success").detail;
  GateOptions bad;
  bad.confidence = 1.0;
  EXPECT_THROW(evaluate_gate(GateConfig{}, candidate, &baseline, bad), core::InputError);
}

TEST(Gate, OtherSeedsAreComparedUnpaired) {
  const GateRun baseline = run_of({trials("step", 10, 10)});
  const GateRun candidate = run_of({trials("step", 10, 0, 20.0, 0, 5000)});
  const GateReport r = evaluate_gate(GateConfig{}, candidate, &baseline);
  const GateCheck& c = check(r, "step", "regression.success");
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(c.numbers["test"], "fisher_exact");
  EXPECT_NEAR(c.numbers["p_value"].get<double>(), 1.0 / 184756.0, 1e-18);
  EXPECT_TRUE(contains(c.detail, "has seed 5000, the baseline's 1000")) << c.detail;
  ASSERT_FALSE(r.notes.empty());
}

// A changed robot mesh or plugin keeps the pairing (an A/B of that change), but the report says
// which input files differ from the baseline's.
TEST(Gate, NamesTheInputFilesThatDifferFromTheBaseline) {
  GateRun baseline = run_of({trials("step", 10, 10)});
  GateRun candidate = run_of({trials("step", 10, 10)});
  baseline.context["inputs"] = {{{"file", "/r/robot.yaml"}, {"hash", "aa"}, {"bytes", 3}},
                                {{"file", "/r/chassis.obj"}, {"hash", "bb"}, {"bytes", 3}}};
  candidate.context["inputs"] = {{{"file", "/r/robot.yaml"}, {"hash", "aa"}, {"bytes", 3}},
                                 {{"file", "/r/chassis.obj"}, {"hash", "cc"}, {"bytes", 3}}};
  const GateReport r = evaluate_gate(GateConfig{}, candidate, &baseline);
  EXPECT_EQ(check(r, "step", "regression.success").numbers["test"], "mcnemar_exact");
  ASSERT_EQ(std::count_if(r.notes.begin(), r.notes.end(),
                          [](const std::string& n) { return contains(n, "input differs"); }),
            1);
  EXPECT_TRUE(std::any_of(r.notes.begin(), r.notes.end(), [](const std::string& n) {
    return contains(n, "/r/chassis.obj: changed (hash bb -> cc)");
  }));
}

TEST(Gate, OtherPerturbationsAreComparedUnpaired) {
  const GateRun baseline = run_of({trials("step", 4, 4)});
  std::vector<json> other = trials("step", 4, 4);
  other[2]["parameters"]["command.v_mps"] = 0.5;
  const GateRun candidate = run_of({other});
  const GateReport r = evaluate_gate(GateConfig{}, candidate, &baseline);
  EXPECT_EQ(check(r, "step", "regression.success").numbers["test"], "fisher_exact");
  EXPECT_TRUE(r.passed);
}

TEST(Gate, TiltAndCollisionsByTolerance) {
  GateConfig config;
  config.tilt_tolerance_deg = 2.0;
  config.collision_tolerance = 0.05;
  const GateRun baseline = run_of({trials("a", 5, 5, 20.0, 0), trials("b", 5, 5, 20.0, 1)});
  const GateRun candidate = run_of({trials("a", 5, 5, 21.5, 0), trials("b", 5, 5, 23.0, 2)});
  const GateReport r = evaluate_gate(config, candidate, &baseline);
  EXPECT_TRUE(check(r, "a", "regression.p95_tilt").passed);
  EXPECT_TRUE(check(r, "a", "regression.collision_rate").passed);
  const GateCheck& tilt = check(r, "b", "regression.p95_tilt");
  EXPECT_FALSE(tilt.passed);
  EXPECT_TRUE(contains(tilt.detail, "23.0 deg vs baseline 20.0 deg + tolerance 2.0 deg"));
  EXPECT_TRUE(contains(tilt.detail, "exceeded by 1.0 deg")) << tilt.detail;
  const GateCheck& collisions = check(r, "b", "regression.collision_rate");
  EXPECT_FALSE(collisions.passed);
  EXPECT_TRUE(contains(collisions.detail, "2.000 vs baseline 1.000 + tolerance 0.050"));
}

TEST(Gate, AScenarioMissingFromTheRunFails) {
  const GateRun baseline = run_of({trials("a", 3, 3), trials("b", 3, 3)});
  const GateRun candidate = run_of({trials("a", 3, 3), trials("c", 3, 3)});
  const GateReport r = evaluate_gate(GateConfig{}, candidate, &baseline);
  EXPECT_FALSE(r.passed);
  EXPECT_FALSE(check(r, "b", "baseline.scenario_present").passed);
  EXPECT_TRUE(contains(gate_text(r), "c: not in the baseline"));
}

TEST(Gate, SaysWhenItCannotTestTiltOrCollisionsForARegression) {
  // Records without metrics (every trial an error, say) give no tilt or collision figures: the
  // gate says it did not test them rather than passing in silence.
  const GateRun baseline = run_of({trials("a", 3, 3)});
  std::vector<json> bare = trials("a", 3, 3);
  for (json& r : bare) r.erase("metrics");
  const GateRun candidate = run_of({bare});
  const GateReport r = evaluate_gate(GateConfig{}, candidate, &baseline);
  const std::string text = gate_text(r);
  EXPECT_TRUE(contains(text, "a: no tilt regression test (no tilt measured in this run)")) << text;
  EXPECT_TRUE(
      contains(text, "a: no collision regression test (no collisions measured in this run)"))
      << text;
}

/// Adds each trial's compute block: tick CPU p50 `p50_us` x (1, 1.1, 1.2 by index: the terrain
/// and path change a trial's cost), p99 twice that, on a worker whose calibration took
/// `calibration_us` (CPU and wall).
std::vector<json> with_ticks(std::vector<json> records, double p50_us, double calibration_us) {
  for (size_t i = 0; i < records.size(); ++i) {
    const double p50 = p50_us * (1.0 + 0.1 * static_cast<double>(i % 3));
    records[i]["metrics"]["sim_time_s"] = 10.0;
    records[i]["compute"] = {{"ticks", 200},
                             {"tick_cpu_us", {{"p50", p50}, {"p99", 2 * p50}, {"max", 3 * p50}}},
                             {"tick_wall_us", {{"p50", p50}, {"p99", 2 * p50}, {"max", 3 * p50}}},
                             {"includes_child_cpu", false},
                             {"calibration_cpu_us", calibration_us},
                             {"calibration_wall_us", calibration_us},
                             {"trial_cpu_s", 1.5}};
  }
  return records;
}

TEST(GateCompute, TheTickBudgetIsTheLargestPerTrialP99) {
  GateRule rule;
  rule.max_tick_p99_ms = 2.0;
  // p99s 1.6, 1.76, 1.92 ms: within 2 ms; then p50 1000 us: p99s up to 2.4 ms.
  GateReport r =
      evaluate_gate(rules(rule), run_of({with_ticks(trials("step", 6, 6), 800, 400)}), nullptr);
  EXPECT_TRUE(r.passed) << gate_text(r);
  EXPECT_TRUE(
      contains(check(r, "step", "max_tick_p99_ms").detail, "1.920 ms (this machine) <= 2.000 ms"))
      << gate_text(r);
  r = evaluate_gate(rules(rule), run_of({with_ticks(trials("step", 6, 6), 1000, 400)}), nullptr);
  EXPECT_FALSE(r.passed);
  EXPECT_DOUBLE_EQ(check(r, "step", "max_tick_p99_ms").numbers["value"].get<double>(), 2.4);
  // No tick timed (records without compute): the rule fails, it does not pass unseen.
  r = evaluate_gate(rules(rule), run_of({trials("step", 6, 6)}), nullptr);
  EXPECT_FALSE(r.passed);
  EXPECT_TRUE(contains(check(r, "step", "max_tick_p99_ms").detail, "no tick times measured"));
}

TEST(GateCompute, ThreeTimesSlowerFailsTheSlowdownRuleTheSameCostPasses) {
  GateRule rule;
  rule.max_tick_slowdown = 1.5;
  const GateRun baseline = run_of({with_ticks(trials("step", 10, 10), 400, 400)}, "base");
  // 3x the cost on the same machine: all 10 paired ratios above 1.5, p = 2^-10.
  GateReport r = evaluate_gate(rules(rule), run_of({with_ticks(trials("step", 10, 10), 1200, 400)}),
                               &baseline);
  const GateCheck& slower = check(r, "step", "max_tick_slowdown");
  EXPECT_FALSE(slower.passed) << gate_text(r);
  EXPECT_EQ(slower.numbers["test"], "sign_exact");
  EXPECT_NEAR(slower.numbers["p_value"].get<double>(), 1.0 / 1024.0, 1e-15);
  EXPECT_NEAR(slower.numbers["value"].get<double>(), 3.0, 1e-12);
  EXPECT_TRUE(contains(slower.detail, "ratio 3.00, allowed 1.50")) << slower.detail;
  EXPECT_TRUE(contains(slower.detail, "10 of 10 slower than 1.50x")) << slower.detail;
  // The same cost: passes.
  r = evaluate_gate(rules(rule), run_of({with_ticks(trials("step", 10, 10), 400, 400)}), &baseline);
  EXPECT_TRUE(r.passed) << gate_text(r);
  EXPECT_DOUBLE_EQ(check(r, "step", "max_tick_slowdown").numbers["p_value"].get<double>(), 1.0);
  // The same controller on a machine twice as slow: raw ticks 2x, so is the calibration.
  r = evaluate_gate(rules(rule), run_of({with_ticks(trials("step", 10, 10), 800, 800)}), &baseline);
  EXPECT_TRUE(r.passed) << gate_text(r);
  EXPECT_NEAR(check(r, "step", "max_tick_slowdown").numbers["value"].get<double>(), 1.0, 1e-12);
  // 3x on a machine twice as fast: still 3x once normalised.
  r = evaluate_gate(rules(rule), run_of({with_ticks(trials("step", 10, 10), 600, 200)}), &baseline);
  EXPECT_FALSE(r.passed) << gate_text(r);
}

TEST(GateCompute, UnpairedRunsUseMannWhitney) {
  GateRule rule;
  rule.max_tick_slowdown = 1.5;
  const GateRun baseline = run_of({with_ticks(trials("step", 6, 6), 400, 400)}, "base");
  // Other seeds: unpaired. All 6 candidate values / 1.5 above all 6 baseline values: the one
  // assignment of C(12, 6) = 924 with U = 36.
  const GateRun candidate = run_of({with_ticks(trials("step", 6, 6, 20.0, 0, 5000), 1200, 400)});
  const GateReport r = evaluate_gate(rules(rule), candidate, &baseline);
  const GateCheck& c = check(r, "step", "max_tick_slowdown");
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(c.numbers["test"], "mann_whitney_exact");
  EXPECT_DOUBLE_EQ(c.numbers["statistic"].get<double>(), 36.0);
  EXPECT_NEAR(c.numbers["p_value"].get<double>(), 1.0 / 924.0, 1e-15);
}

TEST(GateCompute, SlowdownWithoutPerTrialTimesIsNotPassedUnseen) {
  GateRule rule;
  rule.max_tick_slowdown = 1.5;
  const GateRun candidate = run_of({with_ticks(trials("step", 6, 6), 1200, 400)});
  // No baseline: a note (the first run of a history has none), no check.
  GateReport r = evaluate_gate(rules(rule), candidate, nullptr);
  EXPECT_TRUE(r.passed);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_TRUE(contains(r.notes.back(), "max_tick_slowdown")) << r.notes.back();
  // A baseline without tick times (recorded before they existed): the check fails.
  const GateRun old = run_of({trials("step", 6, 6)}, "old");
  r = evaluate_gate(rules(rule), candidate, &old);
  EXPECT_FALSE(check(r, "step", "max_tick_slowdown").passed);
  EXPECT_TRUE(contains(check(r, "step", "max_tick_slowdown").detail,
                       "no per-trial tick times in the baseline"));
}

TEST(GateCompute, RealTimeFactorIsNormalisedByEachWorkersCalibration) {
  GateRule rule;
  rule.min_real_time_factor = 12.0;
  // 10 s simulated in 1.5 s of CPU per trial: 6.67x. A calibration twice the reference (a
  // machine twice as slow): 13.3x on the reference machine.
  GateReport r =
      evaluate_gate(rules(rule),
                    run_of({with_ticks(trials("step", 4, 4), 400, 2 * kReferenceCalibrationUs),
                            with_ticks(trials("flat", 4, 4), 400, 2 * kReferenceCalibrationUs)}),
                    nullptr);
  const GateCheck& c = check(r, "*", "min_real_time_factor");
  EXPECT_TRUE(c.passed) << gate_text(r);
  EXPECT_NEAR(c.numbers["value"].get<double>(), 10.0 / 1.5 * 2.0, 1e-9);
  EXPECT_DOUBLE_EQ(c.numbers["sim_time_s"].get<double>(), 80.0);
  // On the reference machine itself the same numbers are 6.67x: fails.
  r = evaluate_gate(rules(rule),
                    run_of({with_ticks(trials("step", 4, 4), 400, kReferenceCalibrationUs)}),
                    nullptr);
  EXPECT_FALSE(check(r, "*", "min_real_time_factor").passed) << gate_text(r);
}

class GateFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("crawlbench_gate_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }
  static std::string read(const fs::path& file) {
    std::ifstream in(file);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  /// Runs a shell command, returns its exit code and its output (stdout and stderr).
  static std::pair<int, std::string> shell(const std::string& command) {
    FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
    std::string output;
    std::array<char, 4096> buffer{};
    size_t n = 0;
    while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
      output.append(buffer.data(), n);
    const int status = ::pclose(pipe);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
  }
  fs::path dir_;
};

TEST_F(GateFiles, BaselineFileRoundTripKeepsPairing) {
  const GateRun baseline = run_of({trials("step", 6, 6)});
  write(dir_ / "baseline.json", baseline_json(baseline).dump(1));
  const GateRun read_back = read_gate_run(dir_ / "baseline.json");
  EXPECT_TRUE(read_back.has_trials);
  ASSERT_EQ(read_back.scenarios.size(), 1u);
  EXPECT_EQ(read_back.scenarios[0].trial_list.size(), 6u);
  const GateRun candidate = run_of({trials("step", 6, 0)});
  const GateReport r = evaluate_gate(GateConfig{}, candidate, &read_back);
  EXPECT_EQ(check(r, "step", "regression.success").numbers["test"], "mcnemar_exact");
  EXPECT_NEAR(check(r, "step", "regression.success").numbers["p_value"].get<double>(), 1.0 / 64.0,
              1e-15);
}

TEST_F(GateFiles, BaselineFileKeepsTheTickTimesToPairOn) {
  const GateRun baseline = run_of({with_ticks(trials("step", 6, 6), 400, 400)});
  write(dir_ / "baseline.json", baseline_json(baseline).dump(1));
  const GateRun read_back = read_gate_run(dir_ / "baseline.json");
  GateRule rule;
  rule.max_tick_slowdown = 1.5;
  const GateReport r =
      evaluate_gate(rules(rule), run_of({with_ticks(trials("step", 6, 6), 1200, 400)}), &read_back);
  const GateCheck& c = check(r, "step", "max_tick_slowdown");
  EXPECT_EQ(c.numbers["test"], "sign_exact");
  EXPECT_NEAR(c.numbers["p_value"].get<double>(), 1.0 / 64.0, 1e-15);
}

// A baseline file's seeds pair the trials; one that is no 64-bit unsigned integer is a damaged
// file, named with its trial, not a number to convert (1e20 to uint64_t is undefined; the
// results fuzz target found it).
TEST_F(GateFiles, BaselineFileWithASeedBeyondTwoToThe64IsRefused) {
  json baseline = baseline_json(run_of({trials("step", 3, 3)}));
  for (const json& seed : {json::parse("84114577742317806967"), json(-1), json(2.5), json("7")}) {
    baseline["trials"][1]["seed"] = seed;
    write(dir_ / "baseline.json", baseline.dump(1));
    try {
      read_gate_run(dir_ / "baseline.json");
      ADD_FAILURE() << "seed " << seed.dump() << " was read";
    } catch (const core::FileError& e) {
      EXPECT_TRUE(contains(e.what(), "trial 'step#1': \"seed\" must be an integer in [0, 2^64)"))
          << e.what();
    } catch (const core::InputError& e) {
      ADD_FAILURE() << "seed " << seed.dump() << ": " << e.what();
    }
  }
  baseline["trials"][1]["seed"] = json::parse("18446744073709551615");  // 2^64 - 1 is a seed
  write(dir_ / "baseline.json", baseline.dump(1));
  EXPECT_EQ(read_gate_run(dir_ / "baseline.json").scenarios[0].trial_list[1].seed,
            18446744073709551615u);
}

TEST_F(GateFiles, SummaryJsonBaselineIsUnpaired) {
  json summary = baseline_json(run_of({trials("step", 6, 6)}));
  summary.erase("trials");
  summary.erase("kind");
  write(dir_ / "summary.json", summary.dump());
  const GateRun b = read_gate_run(dir_ / "summary.json");
  EXPECT_FALSE(b.has_trials);
  const GateReport r = evaluate_gate(GateConfig{}, run_of({trials("step", 6, 0)}), &b);
  const GateCheck& c = check(r, "step", "regression.success");
  EXPECT_EQ(c.numbers["test"], "fisher_exact");
  EXPECT_NEAR(c.numbers["p_value"].get<double>(), 1.0 / 924.0, 1e-15);  // 1/C(12, 6)
}

TEST_F(GateFiles, BadBaselineIsBadInput) {
  write(dir_ / "x.json", "{\"a\": 1}");
  EXPECT_THROW(read_gate_run(dir_ / "x.json"), core::InputError);
  write(dir_ / "y.json", "{not json");
  EXPECT_THROW(read_gate_run(dir_ / "y.json"), core::InputError);
  EXPECT_THROW(read_gate_run(dir_ / "missing"), core::InputError);
}

/// A failing report with characters that need escaping, for the junit tests.
GateReport failing_report(GateRun& candidate) {
  candidate = run_of({trials("step_<040>", 10, 2), trials("flat & easy", 10, 10)});
  GateConfig config;
  GateRule rule;
  rule.min_success_rate = 0.9;
  rule.max_errors = 0;
  config.rules.push_back(rule);
  GateRule none;
  none.scenarios = "stairs_*";
  none.min_success_rate = 0.5;
  config.rules.push_back(none);
  const GateRun baseline = run_of({trials("step_<040>", 10, 10), trials("flat & easy", 10, 10)});
  return evaluate_gate(config, candidate, &baseline);
}

TEST_F(GateFiles, JunitValidatesAgainstTheSchema) {
  GateRun candidate;
  const GateReport report = failing_report(candidate);
  write(dir_ / "junit.xml", junit_xml(report, candidate));
  const std::string xsd = std::string(CRAWLBENCH_SOURCE_DIR) + "/tests/analysis/junit.xsd";
  const auto [code, output] =
      shell("xmllint --noout --schema " + xsd + " " + (dir_ / "junit.xml").string());
  EXPECT_EQ(code, 0) << output << "\n" << read(dir_ / "junit.xml");
  EXPECT_TRUE(contains(output, "validates")) << output;

  // The schema is not vacuous: a testcase without its name, a stray element and a count
  // that is not a number are each refused.
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"<testcase name=\"flat &amp; easy\"", "<testcase"},
           {"<properties>", "<properties><bogus/>"},
           {"tests=\"3\"", "tests=\"three\""}}) {
    std::string text = junit_xml(report, candidate);
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    write(dir_ / "broken.xml", text);
    EXPECT_NE(shell("xmllint --noout --schema " + xsd + " " + (dir_ / "broken.xml").string()).first,
              0)
        << "accepted with " << to;
  }
}

TEST_F(GateFiles, JunitIsReadByAJUnitConsumer) {
  GateRun candidate;
  const GateReport report = failing_report(candidate);
  write(dir_ / "junit.xml", junit_xml(report, candidate));
  // junitparser (python3-junitparser) reads JUnit XML as the CI reporters do.
  write(dir_ / "read.py", R"(import sys
from junitparser import JUnitXml, Failure
xml = JUnitXml.fromfile(sys.argv[1])
for suite in xml:
    print("suite", suite.name, suite.tests, suite.failures, suite.errors)
    for case in suite:
        failures = [r for r in case.result if isinstance(r, Failure)]
        print("case", case.name, case.classname, "failed" if failures else "passed")
        for f in failures:
            print("failure", f.type, "|", f.message)
)");
  const auto [code, output] = shell("/usr/bin/python3 " + (dir_ / "read.py").string() + " " +
                                    (dir_ / "junit.xml").string());
  ASSERT_EQ(code, 0) << output;
  EXPECT_TRUE(contains(output, "suite s 3 2 0")) << output;
  EXPECT_TRUE(contains(output, "case step_<040> crawlbench.s failed")) << output;
  EXPECT_TRUE(contains(output, "case flat & easy crawlbench.s passed")) << output;
  EXPECT_TRUE(contains(output, "case stairs_* crawlbench.s failed")) << output;
  EXPECT_TRUE(contains(output,
                       "failure min_success_rate regression.success | min_success_rate: "
                       "success rate 0.200 (2/10) < 0.900"))
      << output;
  EXPECT_TRUE(contains(output, "McNemar exact one-sided p = 0.00391")) << output;  // 2^-8
}

TEST_F(GateFiles, MarkdownListsFailuresFirst) {
  GateRun candidate;
  const GateReport report = failing_report(candidate);
  const std::string md = gate_markdown(report);
  EXPECT_TRUE(contains(md, "## crawlbench gate: FAIL")) << md;
  const size_t fail = md.find("❌"), pass = md.find("✅");
  ASSERT_NE(fail, std::string::npos);
  ASSERT_NE(pass, std::string::npos);
  EXPECT_LT(fail, pass);
  EXPECT_TRUE(contains(md, "| ❌ | step_<040> | `min_success_rate` | success rate 0.200 (2/10)"))
      << md;
}

RunnerFactory synthetic() {
  return [](const SuiteSpec&) { return std::make_unique<batch::testing::SyntheticRunner>(); };
}

/// A suite for the synthetic runner: `height` 0.1 m is climbed by every trial, 0.5 m by none.
std::string synthetic_suite(double height, const std::string& rules) {
  return R"(kind: suite
name: synth
seed: 11
success:
  goal: {x_min_m: 2.0}
  time_limit_s: 8
  tilt_limit_deg: 60
command: {v_mps: {uniform: [0.45, 0.55]}}
physics: {dt_s: 0.01}
)" + rules +
         R"(scenarios:
  - name: step
    terrain: {type: synthetic, height_m: )" +
         std::to_string(height) + R"(}
    trials: 8
)";
}

TEST_F(GateFiles, RunGateWritesItsFilesAndKeepsHistory) {
  const std::string rules =
      "gate:\n  rules:\n    - {scenarios: step, min_success_rate: 0.5, max_errors: 0}\n";
  write(dir_ / "good.yaml", synthetic_suite(0.1, rules));
  write(dir_ / "bad.yaml", synthetic_suite(0.5, rules));
  auto run = [&](const std::string& suite, const std::string& out) {
    RunOptions o;
    o.suite_file = dir_ / suite;
    o.output_dir = dir_ / out;
    o.jobs = 2;
    o.progress = ProgressMode::kQuiet;
    std::ostringstream sink;
    run_suite(o, synthetic(), sink, sink);
  };
  run("good.yaml", "good1");
  run("good.yaml", "good2");
  run("bad.yaml", "bad");
  const fs::path db = dir_ / "history.sqlite";
  std::ostringstream out, err;
  auto gate = [&](const std::string& results, bool from_db, const fs::path& baseline = {}) {
    app::GateInvocation inv;
    inv.results = dir_ / results;
    inv.db = db;
    inv.baseline_from_db = from_db;
    inv.baseline = baseline;
    out.str("");
    return app::run_gate(inv, out, err);
  };

  // First gate: no passing run yet, rules only.
  EXPECT_EQ(gate("good1", true), 0) << out.str();
  EXPECT_TRUE(contains(out.str(), "no passing run of suite 'synth'")) << out.str();
  for (const char* f : {"gate.json", "gate.md", "junit.xml"}) {
    EXPECT_TRUE(fs::exists(dir_ / "good1" / f)) << f;
  }
  // Second: the first is the baseline; the same seeds, so paired.
  EXPECT_EQ(gate("good2", true), 0) << out.str();
  EXPECT_TRUE(contains(out.str(), "#run 1")) << out.str();
  EXPECT_TRUE(contains(out.str(), "paired on 8 trials")) << out.str();
  // The 0.5 m step: every trial fails. Against the last passing run (good2): a regression.
  EXPECT_EQ(gate("bad", true), 1) << out.str();
  EXPECT_TRUE(contains(out.str(), "#run 2")) << out.str();
  EXPECT_TRUE(contains(out.str(), "8 regressed, 0 improved; McNemar exact one-sided p = 0.00391"))
      << out.str();
  // Gating a run again does not append it twice.
  EXPECT_EQ(gate("good2", false), 0) << out.str();

  const auto [code, rows] =
      shell("sqlite3 -separator ' ' " + db.string() +
            " \"SELECT run_id, suite, trials, successes, gate_verdict FROM runs ORDER BY run_id;"
            " SELECT count(*) FROM trials; SELECT count(*) FROM gates;"
            " SELECT scenario, success_rate FROM scenarios WHERE run_id = 3;"
            " SELECT outcome, count(*) FROM trials WHERE run_id = 3 GROUP BY outcome;"
            " PRAGMA user_version;\"");
  ASSERT_EQ(code, 0) << rows;
  EXPECT_EQ(rows,
            "1 synth 8 8 pass\n2 synth 8 8 pass\n3 synth 8 0 fail\n24\n4\nstep 0.0\n"
            "tipped_over 8\n1\n")
      << rows;

  // The markdown goes to $GITHUB_STEP_SUMMARY (appended) unless --markdown names a file.
  app::GateInvocation inv;
  inv.results = dir_ / "bad";
  inv.github_step_summary = (dir_ / "step_summary.md").string();
  write(dir_ / "step_summary.md", "earlier step\n");
  EXPECT_EQ(app::run_gate(inv, out, err), 1);
  const std::string summary = read(dir_ / "step_summary.md");
  EXPECT_EQ(summary.rfind("earlier step\n## crawlbench gate: FAIL", 0), 0u) << summary;

  // --update-baseline writes only when the gate passes.
  inv.results = dir_ / "good1";
  inv.update_baseline = dir_ / "baseline.json";
  EXPECT_EQ(app::run_gate(inv, out, err), 0);
  ASSERT_TRUE(fs::exists(dir_ / "baseline.json"));
  inv.results = dir_ / "bad";
  inv.update_baseline = dir_ / "baseline2.json";
  EXPECT_EQ(app::run_gate(inv, out, err), 1);
  EXPECT_FALSE(fs::exists(dir_ / "baseline2.json"));
  // ... and the file is a baseline a later gate pairs on.
  inv.update_baseline.clear();
  inv.baseline = dir_ / "baseline.json";
  out.str("");
  EXPECT_EQ(app::run_gate(inv, out, err), 1);
  EXPECT_TRUE(contains(out.str(), "paired on 8 trials")) << out.str();
}

TEST_F(GateFiles, AppendingARunAgainReplacesIt) {
  write(dir_ / "s.yaml", synthetic_suite(0.1, ""));
  RunOptions o;
  o.suite_file = dir_ / "s.yaml";
  o.output_dir = dir_ / "r";
  o.progress = ProgressMode::kQuiet;
  o.selection.trials = 3;
  std::ostringstream sink;
  run_suite(o, synthetic(), sink, sink);
  const fs::path db = dir_ / "h.sqlite";
  int64_t first = 0;
  {
    History history(db);
    first = history.append_run(dir_ / "r");
  }
  // Resumed with more trials: the same run.json in the same folder, so the same row.
  o.selection.trials.reset();
  o.resume = true;
  run_suite(o, synthetic(), sink, sink);
  {
    History history(db);
    EXPECT_EQ(history.append_run(dir_ / "r"), first);
  }
  const auto [code, rows] =
      shell("sqlite3 " + db.string() +
            " \"SELECT count(*), max(trials) FROM runs; SELECT count(*) FROM trials;\"");
  EXPECT_EQ(rows, "1|8\n8\n") << rows;
  // A database of another schema version is refused, not misread.
  shell("sqlite3 " + db.string() + " \"PRAGMA user_version = 7\"");
  EXPECT_THROW(History{db}, core::FileError);
}

TEST_F(GateFiles, TheReadmeShowsTheSchemaAsCreated) {
  const std::string readme = read(fs::path(CRAWLBENCH_SOURCE_DIR) / "src/analysis/README.md");
  const size_t section = readme.find("## History (SQLite)");
  ASSERT_NE(section, std::string::npos);
  const size_t begin = readme.find("```sql\n", section);
  ASSERT_NE(begin, std::string::npos);
  const size_t end = readme.find("```", begin + 7);
  auto trim = [](std::string t) {
    while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.pop_back();
    while (!t.empty() && std::isspace(static_cast<unsigned char>(t.front()))) t.erase(0, 1);
    return t;
  };
  EXPECT_EQ(trim(readme.substr(begin + 7, end - begin - 7)), trim(kHistorySchema));
}

TEST_F(GateFiles, RunGateRefusesBadInput) {
  app::GateInvocation inv;
  std::ostringstream out, err;
  inv.results = dir_ / "nothing";
  EXPECT_THROW(app::run_gate(inv, out, err), core::InputError);
  write(dir_ / "s.yaml", synthetic_suite(0.1, ""));
  RunOptions o;
  o.suite_file = dir_ / "s.yaml";
  o.output_dir = dir_ / "r";
  o.progress = ProgressMode::kQuiet;
  run_suite(o, synthetic(), out, err);
  inv.results = dir_ / "r";
  // No rules and no baseline: nothing to check.
  EXPECT_THROW(app::run_gate(inv, out, err), core::InputError);
  inv.baseline_from_db = true;  // without --db
  EXPECT_THROW(app::run_gate(inv, out, err), core::InputError);
}

}  // namespace
}  // namespace crawlbench::analysis
