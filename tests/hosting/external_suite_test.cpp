// Acceptance of the external-process controller (issue 10): the example Python controller runs
// the paper's 0.20 m step experiment (configs/suites/paper.yaml, oracle map) to a real outcome;
// controllers that exit midway, sleep past the per-tick limit or print invalid JSON end their
// own trials as `error` with the reason, and the trials after them (on the same worker, which
// starts a fresh child) complete.

#include <gtest/gtest.h>

#include "user_controller_test_util.hpp"

namespace crawlbench::testing {
namespace {

const std::string kSource = CRAWLBENCH_SOURCE_DIR;

TEST(ExternalSuite, ThePaperStepRunsToCompletionAndBadControllersEndOnlyTheirTrials) {
  const TempDir dir("crawlbench_external_suite");
  const std::string python = "/usr/bin/python3";  // a pyenv shim may take a second to start
  const std::string bad = python + ", " + kSource + "/tests/hosting/external/misbehaving.py";
  auto scenario = [&](const std::string& name, const std::string& how, double time_limit_s) {
    return "  - name: step_020_" + name +
           "\n"
           "    terrain: {type: step, height_m: 0.20, distance_m: 1.0, length_m: 1.5}\n"
           "    controller: {command: [" +
           (how.empty()
                ? python + ", " + kSource + "/tests/examples/external/leveling_controller.py"
                : bad + ", " + how + ", 1.0") +
           "]}\n"
           "    success: {goal: {x_min_m: 4.0}, time_limit_s: " +
           std::to_string(time_limit_s) + "}\n    trials: 1\n";
  };
  // The paper suite as it is, with the example controller; extra scenarios after it.
  const std::string suite =
      "kind: suite\nname: paper_external\ninclude: " + kSource +
      "/configs/suites/paper.yaml\n"
      "robot: " +
      kSource +
      "/assets/crawler/robot.yaml\n"
      "controller: {command: [" +
      python + ", " + kSource +
      "/tests/examples/external/leveling_controller.py], params: {label_modes: true},\n"
      "             tick_timeout_s: 0.5}\n"
      "scenarios:\n" +
      scenario("exit", "exit", 4) + scenario("sleep", "sleep", 4) +
      scenario("garbage", "garbage", 4) + scenario("after", "", 3);
  const std::string file = dir.write("suite.yaml", suite);
  const std::string out = (dir.path / "out").string();
  // One worker: every failure is followed by a trial on the same worker thread.
  const CommandRun r = run_command(std::string(CRAWLBENCH_BINARY) + " run " + file +
                                   " --filter 'step_020*' -j 1 -q -o " + out);
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.output;
  auto records = read_records(out);
  ASSERT_EQ(records.size(), 5u) << r.output;

  const nlohmann::json& paper = records["step_020#0"];
  EXPECT_NE(paper["outcome"], "error") << paper["message"];
  // A real run: it drove the whole experiment and its mode labels reached the statistics.
  EXPECT_GT(paper["metrics"]["sim_time_s"].get<double>(), 10.0);
  EXPECT_TRUE(paper["metrics"]["time_in_mode_s"].contains("leveling")) << paper["metrics"];
  std::cerr << "step_020 with the example Python controller: " << paper["outcome"] << " after "
            << paper["metrics"]["sim_time_s"] << " s, max pitch "
            << paper["metrics"]["max_abs_pitch_rad"] << " rad\n";

  const std::map<std::string, std::string> reasons = {
      {"step_020_exit#0", "exited with status 3 without replying to tick at t = 1.000 s"},
      {"step_020_sleep#0",
       "did not reply to tick at t = 1.000 s within 0.500 s (tick_timeout_s); killed it"},
      {"step_020_garbage#0", "replied to tick at t = 1.000 s with invalid JSON 'this is not json'"},
  };
  for (const auto& [id, reason] : reasons) {
    const nlohmann::json& record = records[id];
    EXPECT_EQ(record["outcome"], "error") << id;
    const std::string message = record["message"].get<std::string>();
    EXPECT_NE(message.find(reason), std::string::npos) << id << ": " << message;
    EXPECT_NE(message.find("misbehaving.py"), std::string::npos) << message;
    // It ran until the failure: the metrics cover the first second.
    EXPECT_NEAR(record["metrics"]["sim_time_s"].get<double>(), 1.0, 0.01) << id;
  }
  const nlohmann::json& after = records["step_020_after#0"];
  EXPECT_EQ(after["outcome"], "timeout") << after["message"];
  EXPECT_EQ(after["metrics"]["sim_time_s"].get<double>(), 3.0);
}

}  // namespace
}  // namespace crawlbench::testing
