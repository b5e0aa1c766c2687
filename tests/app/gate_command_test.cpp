// `crawlbench gate` on real physics, as a CI would run it: the paper's 0.40 m step in 8
// seeded, perturbed trials (tests/app/data/gate_step_040.yaml) with the paper's controller,
// and the same trials with the fixed baseline controller, which gets stuck at the riser.
// The gate passes on the first, fails on the second by its rules (exit 1), and against the
// first as baseline reports the second as a significant regression (McNemar on the paired
// trials). Both runs go into an SQLite history, and the gate takes its baseline from there.
// About 30 s of CPU (8 trials of ~2.5 s, 8 of ~1.4 s), 15 s on two cores; one test, so the
// physics runs once.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "common/command_run.hpp"

namespace {

namespace fs = std::filesystem;

using crawlbench::testing::CommandRun;

CommandRun shell(const std::string& command) { return crawlbench::testing::run_command(command); }

CommandRun crawlbench(const std::string& arguments) {
  // GITHUB_STEP_SUMMARY is cleared so that a CI job's summary does not collect test output.
  return shell("env -u GITHUB_STEP_SUMMARY " + std::string(CRAWLBENCH_BINARY) + " " + arguments);
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

TEST(GateCommand, PaperControllerPassesFixedControllerIsASignificantRegression) {
  const fs::path dir =
      fs::temp_directory_path() / ("crawlbench_gate_command_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string data = std::string(CRAWLBENCH_SOURCE_DIR) + "/tests/app/data/";
  const std::string paper = (dir / "paper").string();
  const std::string fixed = (dir / "fixed").string();
  const std::string db = (dir / "history.sqlite").string();

  const CommandRun run_paper =
      crawlbench("run " + data + "gate_step_040.yaml -o " + paper + " -j 2 -q --db " + db);
  ASSERT_EQ(run_paper.exit_code, 0) << run_paper.output;
  const CommandRun run_fixed =
      crawlbench("run " + data + "gate_step_040_fixed.yaml -o " + fixed + " -j 2 -q --db " + db);
  ASSERT_EQ(run_fixed.exit_code, 0) << run_fixed.output;
  EXPECT_TRUE(contains(run_fixed.output, "history: run 2 in " + db)) << run_fixed.output;

  // The paper's controller climbs every perturbed trial: the rules hold.
  const CommandRun good = crawlbench("gate " + paper + " --db " + db);
  EXPECT_EQ(good.exit_code, 0) << good.output;
  EXPECT_TRUE(contains(good.output, "success rate 1.000 (8/8) >= 0.750")) << good.output;
  EXPECT_TRUE(contains(good.output, "gate: PASS")) << good.output;

  // The fixed controller is stuck at the riser every time: the rules fail, exit 1.
  const CommandRun bad = crawlbench("gate " + fixed);
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_TRUE(contains(bad.output, "success rate 0.000 (0/8) < 0.750")) << bad.output;
  EXPECT_TRUE(contains(bad.output, "gate: FAIL")) << bad.output;
  std::cout << bad.output;

  // Against the paper's controller as baseline: the same seeds and draws, so paired.
  const CommandRun regression = crawlbench("gate " + fixed + " --baseline " + paper);
  EXPECT_EQ(regression.exit_code, 1) << regression.output;
  EXPECT_TRUE(contains(regression.output,
                       "success 0/8 vs baseline 8/8; paired on 8 trials (same seeds): 8 "
                       "regressed, 0 improved; McNemar exact one-sided p = 0.00391"))
      << regression.output;
  EXPECT_TRUE(contains(regression.output, "< 0.05: significant regression")) << regression.output;
  EXPECT_TRUE(contains(regression.output, "FAIL  step_040  regression.p95_tilt"))
      << regression.output;
  std::cout << regression.output;

  // junit.xml of the failing gate: valid against the JUnit schema, one failing testcase.
  const CommandRun schema = shell("xmllint --noout --schema " + std::string(CRAWLBENCH_SOURCE_DIR) +
                                  "/tests/analysis/junit.xsd " + fixed + "/junit.xml");
  EXPECT_EQ(schema.exit_code, 0) << schema.output;
  std::ifstream junit(fixed + "/junit.xml");
  std::stringstream junit_text;
  junit_text << junit.rdbuf();
  EXPECT_TRUE(contains(junit_text.str(), "<testcase name=\"step_040\"")) << junit_text.str();
  EXPECT_TRUE(contains(junit_text.str(), "failures=\"1\"")) << junit_text.str();

  // The baseline from the history: the last passing run of the suite is the paper's.
  const CommandRun from_db = crawlbench("gate " + fixed + " --db " + db + " --baseline-from-db");
  EXPECT_EQ(from_db.exit_code, 1) << from_db.output;
  EXPECT_TRUE(contains(from_db.output, "#run 1")) << from_db.output;
  EXPECT_TRUE(contains(from_db.output, "8 regressed, 0 improved")) << from_db.output;
  const CommandRun query =
      shell("sqlite3 " + db +
            " \"SELECT run_id || ' ' || successes || '/' || trials || ' ' || gate_verdict FROM "
            "runs ORDER BY run_id\"");
  EXPECT_EQ(query.output, "1 8/8 pass\n2 0/8 fail\n") << query.output;

  // Bad input is exit 2.
  EXPECT_EQ(crawlbench("gate " + (dir / "missing").string()).exit_code, 2);
  EXPECT_EQ(crawlbench("gate " + fixed + " --baseline " + db).exit_code, 2);  // not JSON
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(GateCommand, TheExampleCiSuiteIsValid) {
  // scripts/ci/regression_suite.yaml is what the example workflows run: it must stay a valid
  // suite with valid gate rules.
  const CommandRun r = crawlbench("validate " + std::string(CRAWLBENCH_SOURCE_DIR) +
                                  "/scripts/ci/regression_suite.yaml");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

}  // namespace
