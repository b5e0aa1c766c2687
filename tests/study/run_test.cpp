// The batch and study layers end to end with the synthetic test runner (no physics): determinism
// across -j and shards, resume after SIGKILL, SIGINT, errors that do not stop the batch, isolation,
// and real faults: a full file system, SIGKILL during a file write, two runs in one folder.

#include "study/run.hpp"

#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include "analysis/gate.hpp"
#include "app/merge_command.hpp"
#include "app/run_command.hpp"
#include "batch/records.hpp"
#include "batch/scheduler.hpp"
#include "batch/selection.hpp"
#include "common/command_run.hpp"
#include "common/files.hpp"
#include "core/files.hpp"
#include "synthetic_runner.hpp"

namespace crawlbench::study {

using analysis::baseline_json;
using analysis::read_gate_run;
using batch::expand_trials;
using batch::FinishedTrial;
using batch::read_records;
using batch::read_suite_file;
using batch::run_trials;
using batch::RunnerFactory;
using batch::SchedulerOptions;
using batch::SuiteSpec;
using batch::Trial;
using batch::trial_id;
using batch::TrialContext;
using batch::TrialResult;
using batch::TrialRunner;
using batch::TrialSelection;
using batch::without_wall_time;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

RunnerFactory synthetic() {
  return [](const SuiteSpec&) { return std::make_unique<batch::testing::SyntheticRunner>(); };
}

constexpr const char* kSuite = R"(kind: suite
name: synthetic
seed: 2024
success:
  goal: {x_min_m: 2.0}
  time_limit_s: 8
  tilt_limit_deg: 60
  stuck: {distance_m: 0.05, window_s: 3}
command: {v_mps: 0.5}
physics: {dt_s: 0.01}
statistics: {confidence: 0.95, reliability_confidence: 0.9, bins: 3}
scenarios:
  - name: step
    terrain: {type: synthetic, height_m: {grid: [0.1, 0.25, 0.4]}}
    trials: 6
  - name: random
    terrain: {type: synthetic, height_m: {uniform: [0.1, 0.4]}}
    robot: {mass_kg: {normal: [47, 2], clip: [40, 55]}}
    trials: 12
)";

class Batch : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("crawlbench_batch_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path write_suite(const std::string& text, const std::string& name = "suite.yaml") {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  RunReport run(const fs::path& suite, const fs::path& out, int jobs, TrialSelection selection = {},
                bool isolate = false, bool resume = false, RecordMode record = RecordMode::kNone) {
    RunOptions o;
    o.suite_file = suite;
    o.output_dir = out;
    o.jobs = jobs;
    o.selection = selection;
    o.isolate = isolate;
    o.resume = resume;
    o.record = record;
    o.progress = ProgressMode::kQuiet;
    std::ostringstream out_text, err_text;
    return run_suite(o, synthetic(), out_text, err_text);
  }
  fs::path dir_;
};

/// trials.jsonl lines without the wall-time fields.
std::vector<std::string> stable_lines(const fs::path& dir) {
  std::vector<std::string> lines;
  for (const json& r : read_records(dir / "trials.jsonl")) {
    lines.push_back(without_wall_time(r).dump());
  }
  return lines;
}

TEST_F(Batch, SameRecordsWithOneTwoThreadsAndTwoMergedShards) {
  const fs::path suite = write_suite(kSuite);
  run(suite, dir_ / "j1", 1);
  const RunReport two = run(suite, dir_ / "j2", 2);
  EXPECT_EQ(two.jobs, 2);
  EXPECT_GT(two.peak_resident_bytes, size_t{1} << 20);  // the process's peak, in bytes
  EXPECT_LT(two.peak_resident_bytes, size_t{1} << 40);
  run(suite, dir_ / "s0", 2, {"", {}, "", 0, 2});
  run(suite, dir_ / "s1", 1, {"", {}, "", 1, 2});
  // A duplicate shard is dropped by the merge.
  std::ostringstream out, err;
  merge_results({dir_ / "s0", dir_ / "s1", dir_ / "s1"}, dir_ / "merged", out, err);
  const auto j1 = stable_lines(dir_ / "j1");
  ASSERT_EQ(j1.size(), 30u);
  EXPECT_EQ(j1, stable_lines(dir_ / "j2"));
  EXPECT_EQ(j1, stable_lines(dir_ / "merged"));
  EXPECT_NE(err.str().find("dropped"), std::string::npos);
  EXPECT_LT(stable_lines(dir_ / "s0").size(), 30u);
  // The study is not trivial: some trials succeed and some tip over.
  const json summary = json::parse(std::ifstream(dir_ / "j1" / "summary.json"));
  const size_t successes = summary["overall"]["successes"];
  EXPECT_GT(successes, 0u);
  EXPECT_LT(successes, 30u);
  // Every output file is there.
  for (const char* f :
       {"trials.jsonl", "trials.csv", "summary.json", "summary.md", "suite.yaml", "run.json"}) {
    EXPECT_TRUE(fs::exists(dir_ / "merged" / f)) << f;
  }
  // Success rate against the swept step height is binned.
  bool found = false;
  for (const json& s : summary["scenarios"]) {
    for (const json& p : s["parameters"]) {
      if (s["scenario"] == "step" && p["parameter"] == "terrain.height_m") {
        found = true;
        EXPECT_EQ(p["bins"].size(), 3u);
      }
    }
  }
  EXPECT_TRUE(found);
}

TEST_F(Batch, MergeRefusesShardsOfDifferentSuites) {
  const fs::path a = write_suite(kSuite, "a.yaml");
  std::string other = kSuite;
  other.replace(other.find("seed: 2024"), 10, "seed: 2025");
  const fs::path b = write_suite(other, "b.yaml");
  run(a, dir_ / "a", 2, {"step", {}, "", 0, 1});
  run(b, dir_ / "b", 2, {"step", {}, "", 0, 1});
  std::ostringstream out, err;
  EXPECT_THROW(merge_results({dir_ / "a", dir_ / "b"}, dir_ / "m", out, err), core::InputError);
}

// A file the trials read (the synthetic runner's terrain.file, standing for a robot mesh or a
// plugin): its content is part of the run's identity. Changed under a run, --resume and
// merge refuse, naming it; run.json lists it with its hash.
TEST_F(Batch, ResumeAndMergeRefuseAnInputFileThatChanged) {
  const fs::path part = dir_ / "part.stl";
  std::ofstream(part) << "solid part\nendsolid part\n";
  std::string text = kSuite;
  text.replace(text.find("{type: synthetic, height_m: {grid"), 17,
               "{type: synthetic, file: " + part.string() + ",");
  const fs::path suite = write_suite(text);
  run(suite, dir_ / "a", 2, {"step", {}, "", 0, 2});
  const json context = json::parse(std::ifstream(dir_ / "a" / "run.json"));
  ASSERT_EQ(context["inputs"].size(), 1u);
  EXPECT_EQ(context["inputs"][0]["file"], part.string());
  EXPECT_EQ(context["inputs"][0]["bytes"], 25);
  // Unchanged: resume and merge go ahead.
  run(suite, dir_ / "a", 2, {"step", {}, "", 0, 2}, false, true);
  std::ofstream(part) << "solid part\nendsolid PART\n";  // same size, other content
  run(suite, dir_ / "b", 2, {"step", {}, "", 1, 2});
  try {
    run(suite, dir_ / "a", 2, {"step", {}, "", 0, 2}, false, true);
    ADD_FAILURE() << "resume across a changed input was accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(part.string() + ": changed"), std::string::npos)
        << e.what();
  }
  std::ostringstream out, err;
  try {
    merge_results({dir_ / "a", dir_ / "b"}, dir_ / "m", out, err);
    ADD_FAILURE() << "merge across a changed input was accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(part.string() + ": changed"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "m" / "trials.jsonl"));
}

// A damaged or hand-edited run.json is bad input naming the field (exit 2), not a type_error
// escaping as an internal error or a bin count converted from 1e300.
TEST_F(Batch, ARunJsonOfTheWrongShapeIsAFileError) {
  const fs::path suite = write_suite(kSuite);
  run(suite, dir_ / "a", 2, {"step", {}, "", 0, 1});
  const json good = json::parse(std::ifstream(dir_ / "a" / "run.json"));
  EXPECT_NO_THROW(write_summaries(dir_ / "a"));
  const auto with = [&](const std::function<void(json&)>& change) {
    json context = good;
    change(context);
    std::ofstream(dir_ / "a" / "run.json") << context.dump();
  };
  const auto expect_file_error = [&](const std::string& field) {
    try {
      write_summaries(dir_ / "a");
      ADD_FAILURE() << "accepted a run.json with a bad " << field;
    } catch (const core::FileError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  with([](json& c) { c["statistics"]["bins"] = 1e300; });
  expect_file_error("statistics.bins");
  with([](json& c) { c["statistics"]["bins"] = -1; });
  expect_file_error("statistics.bins");
  with([](json& c) { c["statistics"]["confidence"] = "high"; });
  expect_file_error("statistics.confidence");
  with([](json& c) { c["statistics"] = 5; });
  expect_file_error("\"statistics\"");
  with([](json& c) { c["scenario_order"] = json::array({1, 2}); });
  expect_file_error("\"scenario_order\"");
  with([](json& c) { c = json::array(); });
  expect_file_error("JSON object");
  // Every reader of run.json checks it: the summary, resume, merge and the gate.
  const auto refused_by_every_reader = [&](const std::string& field) {
    expect_file_error(field);
    std::ostringstream out, err;
    const std::vector<std::pair<std::string, std::function<void()>>> readers = {
        {"resume",
         [&] {
           run(suite, dir_ / "a", 2, {"step", {}, "", 0, 1}, false, true);
         }},
        {"merge", [&] { merge_results({dir_ / "a"}, dir_ / "merged", out, err); }},
        {"gate", [&] { read_gate_run(dir_ / "a"); }}};
    for (const auto& [name, read] : readers) {
      try {
        read();
        ADD_FAILURE() << name << " accepted a run.json with a bad " << field;
      } catch (const core::FileError& e) {
        EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << name << ": " << e.what();
      }
    }
  };
  with([](json& c) { c["suite"] = 5; });
  refused_by_every_reader("\"suite\" must be a string, got 5");
  with([](json& c) { c["suite_hash"] = json::array(); });
  refused_by_every_reader("\"suite_hash\" must be a string");
  with([](json& c) { c["seed"] = -3; });
  refused_by_every_reader("\"seed\" must be a non-negative integer");
  with([](json& c) { c["inputs"] = json::array({{{"file", 1}}}); });
  refused_by_every_reader("\"inputs\" must be a list of {file, hash, bytes}");
  with([](json& c) { c["selection"]["shard"] = 2; });
  refused_by_every_reader("\"selection.shard\" must be a string");
  // The context inside a summary.json or a baseline file, and a baseline's trials.
  std::ofstream(dir_ / "a" / "run.json") << good.dump();
  write_summaries(dir_ / "a");
  json summary = json::parse(std::ifstream(dir_ / "a" / "summary.json"));
  summary["context"]["revision"] = 12;
  std::ofstream(dir_ / "bad_summary.json") << summary.dump();
  try {
    read_gate_run(dir_ / "bad_summary.json");
    ADD_FAILURE() << "the gate accepted a summary.json with a bad context";
  } catch (const core::FileError& e) {
    EXPECT_NE(std::string(e.what()).find("context: \"revision\" must be a string"),
              std::string::npos)
        << e.what();
  }
  json baseline = baseline_json(read_gate_run(dir_ / "a"));
  baseline["trials"].push_back(1);
  std::ofstream(dir_ / "bad_baseline.json") << baseline.dump();
  try {
    read_gate_run(dir_ / "bad_baseline.json");
    ADD_FAILURE() << "the gate accepted a baseline with a trial that is not an object";
  } catch (const core::FileError& e) {
    EXPECT_NE(std::string(e.what()).find("a trial must be an object"), std::string::npos)
        << e.what();
  }
}

TEST_F(Batch, RunAndMergeCommandsParseTheirOptions) {
  const fs::path suite = write_suite(kSuite);
  auto cli = [&](std::vector<std::string> args) {
    CLI::App app;
    app::CommandResult result;
    app::add_run_command(app, result, synthetic());
    app::add_merge_command(app, result);
    args.insert(args.begin(), "crawlbench");
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    app.parse(static_cast<int>(argv.size()), argv.data());
    return result.exit_code;
  };
  const std::string s = suite.string();
  EXPECT_EQ(cli({"run", s, "-o", (dir_ / "a").string(), "--shard", "0/2", "--trials", "2", "-q"}),
            core::ExitCode::kOk);
  EXPECT_EQ(cli({"run", s, "-o", (dir_ / "b").string(), "--shard", "1/2", "--trials", "2", "-q",
                 "-j", "1"}),
            core::ExitCode::kOk);
  EXPECT_EQ(
      cli({"merge", (dir_ / "a").string(), (dir_ / "b").string(), "-o", (dir_ / "m").string()}),
      core::ExitCode::kOk);
  EXPECT_EQ(read_records(dir_ / "m" / "trials.jsonl").size(), 8u);  // 3 grid points x 2 + 2
  // --db appends the merged run (all 8 trials) to the history, as run --db would.
  const fs::path db = dir_ / "history.sqlite";
  EXPECT_EQ(cli({"merge", (dir_ / "a").string(), (dir_ / "b").string(), "-o",
                 (dir_ / "m2").string(), "--db", db.string()}),
            core::ExitCode::kOk);
  const auto rows = crawlbench::testing::run_command(
      "sqlite3 " + db.string() +
      " \"SELECT count(*), max(trials) FROM runs; SELECT count(*) FROM trials;\"");
  EXPECT_EQ(rows.output, "1|8\n8\n");
  EXPECT_THROW(cli({"run", s, "--shard", "2/2"}), core::InputError);
  EXPECT_THROW(cli({"run", (dir_ / "missing.yaml").string(), "--list"}), core::ConfigError);
}

TEST_F(Batch, ARunnerThatRefusesTheSuiteLeavesNoOutputFolder) {
  const fs::path suite = write_suite(kSuite);
  RunOptions o;
  o.suite_file = suite;
  o.output_dir = dir_ / "refused";
  o.progress = ProgressMode::kQuiet;
  std::ostringstream out, err;
  const RunnerFactory refusing = [](const SuiteSpec& s) -> std::unique_ptr<TrialRunner> {
    throw core::InputError("this runner cannot run suite '" + s.name + "'");
  };
  EXPECT_THROW(run_suite(o, refusing, out, err), core::InputError);
  EXPECT_FALSE(fs::exists(dir_ / "refused"));
}

/// Counts how many trials run at the same moment (each sleeps, so this holds under load).
class ConcurrencyProbe : public TrialRunner {
 public:
  TrialResult run(const Trial& trial, const TrialContext& context) const override {
    const int now = ++in_flight_;
    int seen = max_.load();
    while (now > seen && !max_.compare_exchange_weak(seen, now)) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    --in_flight_;
    return batch::testing::SyntheticRunner().run(trial, context);
  }
  int max() const { return max_.load(); }

 private:
  mutable std::atomic<int> in_flight_{0}, max_{0};
};

TEST_F(Batch, JobsSetHowManyTrialsRunAtOnce) {
  const SuiteSpec suite = read_suite_file(write_suite(kSuite));
  const auto refs = expand_trials(suite, {"step", {}, "", 0, 1});
  for (int jobs : {1, 2}) {
    ConcurrencyProbe probe;
    SchedulerOptions options;
    options.jobs = jobs;
    size_t finished = 0;
    std::mutex m;
    run_trials(suite, refs, probe, options, [&](FinishedTrial&&) {
      std::lock_guard<std::mutex> lock(m);
      ++finished;
    });
    EXPECT_EQ(finished, refs.size());
    EXPECT_EQ(probe.max(), jobs);
  }
}

TEST_F(Batch, OneTrialReRunsAloneWithTheSameRecord) {
  const fs::path suite = write_suite(kSuite);
  run(suite, dir_ / "all", 2);
  run(suite, dir_ / "one", 1, {"", {}, "random#7", 0, 1});
  const auto all = read_records(dir_ / "all" / "trials.jsonl");
  const auto one = read_records(dir_ / "one" / "trials.jsonl");
  ASSERT_EQ(one.size(), 1u);
  json expected;
  for (const json& r : all) {
    if (r["trial_id"] == "random#7") expected = r;
  }
  EXPECT_EQ(without_wall_time(expected), without_wall_time(one[0]));
}

TEST_F(Batch, TrialsThatThrowDivergeOrOverrunAreErrorsAndTheRestCompletes) {
  const fs::path suite = write_suite(R"(kind: suite
name: faults
seed: 1
limits: {wall_time_s: 2.0}  # a normal trial takes milliseconds, even under a sanitizer
success: {goal: {x_min_m: 2.0}, time_limit_s: 8}
command: {v_mps: 0.5}
scenarios:
  - {name: ok, terrain: {height_m: 0.1}, trials: 4}
  - {name: throws, terrain: {behaviour: throw}, trials: 2}
  - {name: nan, terrain: {behaviour: nan}, trials: 1}
  - {name: diverges, terrain: {behaviour: diverge}, trials: 1}
  - {name: hangs, terrain: {behaviour: hang}, trials: 1}
  - {name: starts_in_goal, terrain: {height_m: 0.1}, start: {x_m: 3.0}, trials: 1}
)");
  run(suite, dir_ / "out", 2);
  std::map<std::string, std::vector<json>> by;
  for (const json& r : read_records(dir_ / "out" / "trials.jsonl")) by[r["scenario"]].push_back(r);
  ASSERT_EQ(by["ok"].size(), 4u);
  for (const json& r : by["ok"]) EXPECT_EQ(r["outcome"], "success") << r.dump();
  for (const json& r : by["throws"]) {
    EXPECT_EQ(r["outcome"], "error");
    EXPECT_NE(r["message"].get<std::string>().find("synthetic failure"), std::string::npos);
  }
  EXPECT_EQ(by["nan"][0]["outcome"], "error");
  EXPECT_NE(by["nan"][0]["message"].get<std::string>().find("non-finite"), std::string::npos);
  EXPECT_EQ(by["diverges"][0]["outcome"], "error");
  EXPECT_NE(by["diverges"][0]["message"].get<std::string>().find("diverged"), std::string::npos);
  EXPECT_EQ(by["hangs"][0]["outcome"], "error");
  EXPECT_NE(by["hangs"][0]["message"].get<std::string>().find("wall-clock limit"),
            std::string::npos);
  EXPECT_EQ(by["starts_in_goal"][0]["outcome"], "error");
  EXPECT_EQ(by["starts_in_goal"][0]["flags"][0], "started_in_goal");
  // Never NaN in the files.
  std::stringstream text;
  text << std::ifstream(dir_ / "out" / "trials.jsonl").rdbuf();
  EXPECT_EQ(text.str().find("NaN"), std::string::npos);
  EXPECT_EQ(text.str().find("nan,"), std::string::npos);
  const json summary = json::parse(std::ifstream(dir_ / "out" / "summary.json"));
  EXPECT_EQ(summary["overall"]["errors"], 6);
  EXPECT_EQ(summary["overall"]["successes"], 4);
}

TEST_F(Batch, IsolatedWorkersRecordASegfaultAsErrorWithItsSignal) {
  const fs::path suite = write_suite(R"(kind: suite
name: crash
seed: 3
success: {goal: {x_min_m: 2.0}, time_limit_s: 8}
command: {v_mps: 0.5}
scenarios:
  - {name: ok, terrain: {height_m: 0.1}, trials: 3}
  - {name: segv, terrain: {behaviour: segv}, trials: 1}
)");
  run(suite, dir_ / "iso", 2, {}, true, false, RecordMode::kFailures);
  run(suite, dir_ / "ref", 2, {"ok", {}, "", 0, 1});
  std::map<std::string, std::vector<json>> by;
  for (const json& r : read_records(dir_ / "iso" / "trials.jsonl")) by[r["scenario"]].push_back(r);
  ASSERT_EQ(by["segv"].size(), 1u);
  EXPECT_EQ(by["segv"][0]["outcome"], "error");
  EXPECT_NE(by["segv"][0]["message"].get<std::string>().find("signal 11"), std::string::npos)
      << by["segv"][0].dump();
  // Trials that did not crash give the same records as in-process ones.
  std::vector<std::string> iso_ok;
  for (const json& r : by["ok"]) iso_ok.push_back(without_wall_time(r).dump());
  EXPECT_EQ(iso_ok, stable_lines(dir_ / "ref"));
}

TEST_F(Batch, IsolatedWorkerThatIgnoresItsWallLimitIsKilled) {
  const fs::path suite = write_suite(R"(kind: suite
name: spin
seed: 3
limits: {wall_time_s: 0.2}
success: {goal: {x_min_m: 2.0}, time_limit_s: 8}
scenarios:
  - {name: ok, terrain: {height_m: 0.1}, trials: 2}
  - {name: spin, terrain: {behaviour: spin}, trials: 1}
)");
  const auto start = std::chrono::steady_clock::now();
  run(suite, dir_ / "iso", 2, {}, true);
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(took, 5.0);
  const auto records = read_records(dir_ / "iso" / "trials.jsonl");
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[2]["trial_id"], "spin#0");
  EXPECT_EQ(records[2]["outcome"], "error");
  EXPECT_NE(records[2]["message"].get<std::string>().find("worker process was killed"),
            std::string::npos)
      << records[2].dump();
}

TEST_F(Batch, ListPrintsTheExpandedTrialsAndRunsNothing) {
  const fs::path suite = write_suite(kSuite);
  RunOptions o;
  o.suite_file = suite;
  o.output_dir = dir_ / "never";
  o.list = true;
  o.selection.filter = "step";
  std::ostringstream out, err;
  run_suite(o, synthetic(), out, err);
  EXPECT_FALSE(fs::exists(dir_ / "never"));
  EXPECT_NE(out.str().find("18 trials of suite 'synthetic'"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("step#4  seed="), std::string::npos);
  EXPECT_NE(out.str().find("terrain.height_m=0.25"), std::string::npos);
}

TEST_F(Batch, TrajectoriesAreRecordedAt20Hz) {
  const fs::path suite = write_suite(kSuite);
  run(suite, dir_ / "rec", 2, {"step", 1, "", 0, 1}, false, false, RecordMode::kAll);
  std::ifstream in(dir_ / "rec" / "trajectories" / "step__0.csv");
  ASSERT_TRUE(in);
  std::string header, first, second;
  std::getline(in, header);
  std::getline(in, first);
  std::getline(in, second);
  EXPECT_EQ(header.rfind("time_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,angle_LF_rad", 0), 0u);
  EXPECT_EQ(second.rfind("0.05,", 0), 0u) << second;
}

// --- SIGKILL and SIGINT: the run happens in a child process (this test binary, re-executed
// with a filter), so that the kill hits a real process with real worker threads.

TEST(BatchChild, RunForSignalTests) {
  const char* suite = std::getenv("CRAWLBENCH_CHILD_SUITE");
  const char* out = std::getenv("CRAWLBENCH_CHILD_OUT");
  if (!suite || !out) GTEST_SKIP() << "only run as the child of a signal test";
  CLI::App app;
  app::CommandResult result;
  app::add_run_command(app, result, synthetic());
  std::vector<std::string> args = {"crawlbench", "run", suite, "-o", out, "-j", "2", "-q"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  app.parse(static_cast<int>(argv.size()), argv.data());
  std::_Exit(static_cast<int>(result.exit_code));
}

pid_t start_child(const fs::path& suite, const fs::path& out) {
  const pid_t pid = fork();
  if (pid == 0) {
    setenv("CRAWLBENCH_CHILD_SUITE", suite.c_str(), 1);
    setenv("CRAWLBENCH_CHILD_OUT", out.c_str(), 1);
    execl("/proc/self/exe", "batch_test", "--gtest_filter=BatchChild.RunForSignalTests",
          static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  return pid;
}

size_t line_count(const fs::path& file) {
  std::ifstream in(file);
  size_t n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

bool wait_for_lines(const fs::path& file, size_t n, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (line_count(file) >= n) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

std::string slow_suite() {
  std::string s = kSuite;
  s.replace(s.find("physics: {dt_s: 0.01}"), 21, "physics: {dt_s: 0.01, sleep_ms: 60}");
  return s;
}

TEST_F(Batch, SigkillMidwayThenResumeGivesTheSameRecords) {
  const fs::path suite = write_suite(slow_suite());
  const pid_t child = start_child(suite, dir_ / "killed");
  ASSERT_GT(child, 0);
  ASSERT_TRUE(wait_for_lines(dir_ / "killed" / "trials.jsonl", 8, 20.0));
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const size_t before = line_count(dir_ / "killed" / "trials.jsonl");
  EXPECT_LT(before, 30u) << "the run finished before it was killed; the test proves nothing";
  EXPECT_GE(before, 8u);
  // Without --resume the folder is refused; with it the run completes.
  EXPECT_THROW(run(suite, dir_ / "killed", 2), core::InputError);
  const RunReport resumed = run(suite, dir_ / "killed", 2, {}, false, true);
  EXPECT_GE(resumed.trials_skipped, before - 1);  // a line cut by the kill is redone
  run(suite, dir_ / "whole", 2);
  EXPECT_EQ(stable_lines(dir_ / "killed"), stable_lines(dir_ / "whole"));
}

TEST_F(Batch, SigintStopsCleanlyAndWritesTheSummary) {
  const fs::path suite = write_suite(slow_suite());
  const pid_t child = start_child(suite, dir_ / "int");
  ASSERT_TRUE(wait_for_lines(dir_ / "int" / "trials.jsonl", 4, 20.0));
  kill(child, SIGINT);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const auto records = read_records(dir_ / "int" / "trials.jsonl");
  EXPECT_LT(records.size(), 30u);
  const json summary = json::parse(std::ifstream(dir_ / "int" / "summary.json"));
  EXPECT_EQ(summary["overall"]["trials"], records.size());
  EXPECT_TRUE(fs::exists(dir_ / "int" / "summary.md"));
}

// --- Faults, each real: another process, a SIGKILL, a file system that is full.

TEST_F(Batch, ASecondRunIntoAFolderInUseIsRefusedAndTheLockDiesWithItsProcess) {
  const fs::path suite = write_suite(slow_suite());
  const pid_t child = start_child(suite, dir_ / "busy");
  ASSERT_GT(child, 0);
  ASSERT_TRUE(wait_for_lines(dir_ / "busy" / "trials.jsonl", 2, 20.0));
  for (const bool resume : {false, true}) {
    try {
      run(suite, dir_ / "busy", 1, {}, false, resume);
      ADD_FAILURE() << "a second run into a folder in use was not refused (resume " << resume
                    << ")";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("in use by another crawlbench process (crawlbench " +
                                           std::string("run, pid ") + std::to_string(child)),
                std::string::npos)
          << e.what();
    }
  }
  std::ostringstream out, err;
  EXPECT_THROW(merge_results({dir_ / "busy"}, dir_ / "busy", out, err), core::InputError);
  // SIGKILL gives the process no chance to clean up; the kernel still drops its lock.
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const RunReport resumed = run(suite, dir_ / "busy", 2, {}, false, true);
  EXPECT_GT(resumed.trials_skipped, 0u);
  EXPECT_EQ(read_records(dir_ / "busy" / "trials.jsonl").size(), 30u);
}

TEST_F(Batch, SigkillDuringAnAtomicWriteLeavesTheOldFileOrTheNewOne) {
  // Large contents make the write itself most of the child's time, so the kills land inside
  // it: a writer that truncated the file in place would leave it torn in nearly every round.
  const std::string old_content(24 << 20, 'o'), new_content((24 << 20) + 7, 'n');
  const fs::path file = dir_ / "summary.json";
  core::write_file_atomically(file, old_content);
  size_t saw_new = 0;
  for (int round = 0; round < 12; ++round) {
    // The child says after each write it finished; odd rounds kill it only after one, inside a
    // later write, so that renames are seen however slow the machine (under TSan a write took
    // longer than the longest fixed wait).
    int finished_fds[2];
    ASSERT_EQ(::pipe(finished_fds), 0);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      ::close(finished_fds[0]);
      for (;;) {
        core::write_file_atomically(file, new_content);
        if (::write(finished_fds[1], "w", 1) != 1) _exit(1);
      }
    }
    ::close(finished_fds[1]);
    if (round % 2 == 1) {
      pollfd ready{finished_fds[0], POLLIN, 0};
      ASSERT_EQ(::poll(&ready, 1, 120000), 1) << "the child finished no write in 120 s";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2 + 7 * round));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    ::close(finished_fds[0]);
    ASSERT_TRUE(WIFSIGNALED(status));
    const std::string now = crawlbench::testing::read_text(file);
    ASSERT_TRUE(now == old_content || now == new_content)
        << "round " << round << ": a torn file of " << now.size() << " bytes";
    saw_new += now == new_content;
    if (round % 2 == 1) {
      EXPECT_TRUE(now == new_content) << "round " << round << ": a finished write";
    }
    core::write_file_atomically(file, old_content);
  }
  EXPECT_GE(saw_new, 6u);
}

/// A tmpfs of `size` mounted at `dir` for the test's life (needs root, as CI runs).
class SmallFileSystem {
 public:
  SmallFileSystem(const fs::path& dir, const std::string& size) : dir_(dir) {
    fs::create_directories(dir);
    mounted_ = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
    if (!mounted_) reason_ = std::strerror(errno);
  }
  ~SmallFileSystem() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  const std::string& reason() const { return reason_; }

  /// Fills the file system with `filler`, then frees `free_bytes` of it again.
  void fill_leaving(const fs::path& filler, size_t free_bytes) {
    {
      std::ofstream out(filler, std::ios::binary);
      const std::string block(4096, 'x');
      while (out.write(block.data(), block.size())) {
      }
    }
    fs::resize_file(filler, fs::file_size(filler) - free_bytes);
  }

 private:
  fs::path dir_;
  bool mounted_ = false;
  std::string reason_;
};

TEST_F(Batch, AFullDiskStopsTheRunWithWholeRecordsAndResumeFinishesIt) {
  SmallFileSystem disk(dir_ / "disk", "2m");
  if (!disk.mounted()) {
    GTEST_SKIP() << "cannot mount a tmpfs (" << disk.reason() << "); CI runs this as root";
  }
  std::string text = kSuite;
  text.replace(text.find("trials: 6"), 9, "trials: 60");
  text.replace(text.find("trials: 12"), 10, "trials: 120");
  const fs::path suite = write_suite(text);
  const fs::path out = dir_ / "disk" / "run";
  disk.fill_leaving(dir_ / "disk" / "filler", 64 << 10);
  std::string message;
  try {
    run(suite, out, 2);
  } catch (const core::FileError& e) {
    message = e.what();
  }
  ASSERT_FALSE(message.empty()) << "the run did not fill the disk; the test proves nothing";
  EXPECT_NE(message.find("No space left on device"), std::string::npos) << message;
  EXPECT_NE(message.find("run again with --resume"), std::string::npos) << message;
  size_t dropped = 0;
  const std::vector<json> kept = read_records(out / "trials.jsonl", &dropped);
  EXPECT_EQ(dropped, 0u) << "a half-written record was left in trials.jsonl";
  EXPECT_GT(kept.size(), 0u);
  EXPECT_LT(kept.size(), 240u);
  for (const fs::directory_entry& entry : fs::directory_iterator(out)) {
    EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
  }
  // Space is back: the resume runs the rest, and the records are those of an undisturbed run.
  fs::remove(dir_ / "disk" / "filler");
  const RunReport resumed = run(suite, out, 2, {}, false, true);
  EXPECT_EQ(resumed.trials_skipped, kept.size());
  run(suite, dir_ / "whole", 2);
  EXPECT_EQ(stable_lines(out), stable_lines(dir_ / "whole"));
}

}  // namespace
}  // namespace crawlbench::study
