// Acceptance of the compute gate (issue 22) on real physics: the example plugin with
// `burn_iterations` (a fixed amount of arithmetic per tick) run by the crawlbench binary, then
// `crawlbench gate --baseline`. Three times the baseline's per-tick work fails
// max_tick_slowdown with p < 0.05; the same work passes; and the same work while a busy loop
// shares the trial's core passes once normalised, though the raw wall time per tick rises.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <iostream>

#include "user_controller_test_util.hpp"

namespace crawlbench::testing {
namespace {

const std::string kSource = CRAWLBENCH_SOURCE_DIR;

// About 0.3 ms of work per tick on the reference machine, 80 ticks per trial.
constexpr long kBaselineBurn = 150'000;

/// Eight 4 s trials over a 0.10 m step at drawn speeds, driven by the leveling plugin; the
/// gate allows a 1.5x slowdown and a 50 ms tick.
std::string suite(long burn_iterations) {
  return "kind: suite\nname: compute_gate\nseed: 11\nrobot: " + kSource +
         "/assets/crawler/robot.yaml\n"
         "map_source: {type: oracle}\n"
         "controller: {plugin: " LEVELING_PLUGIN ", params: {burn_iterations: " +
         std::to_string(burn_iterations) +
         "}}\n"
         "command: {v_mps: {uniform: [0.15, 0.25]}}\n"
         "success: {goal: {x_min_m: 4.0}, time_limit_s: 4}\n"
         "gate:\n  rules:\n    - {max_tick_slowdown: 1.5, max_tick_p99_ms: 50}\n"
         "scenarios:\n"
         "  - name: step\n"
         "    terrain: {type: step, height_m: 0.10, distance_m: 1.0, length_m: 1.5}\n"
         "    trials: 8\n";
}

class ComputeGate : public ::testing::Test {
 protected:
  /// Runs the suite with `burn` into OUT (prefix: e.g. "taskset -c 0"); returns the folder.
  std::string run(const std::string& name, long burn, const std::string& prefix = "") {
    const std::string file = dir_.write(name + ".yaml", suite(burn));
    const std::string out = (dir_.path / name).string();
    const CommandRun r =
        run_command(prefix + " " + CRAWLBENCH_BINARY + " run " + file + " -q -j 1 -o " + out);
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << name << ":\n" << r.output;
    return out;
  }
  CommandRun gate(const std::string& results, const std::string& baseline) {
    return run_command(std::string(CRAWLBENCH_BINARY) + " gate " + results + " --baseline " +
                       baseline);
  }
  /// gate.json's check of `rule`.
  nlohmann::json check(const std::string& results, const std::string& rule) {
    std::ifstream in(results + "/gate.json");
    const nlohmann::json gate = nlohmann::json::parse(in);
    for (const nlohmann::json& c : gate["checks"]) {
      if (c["rule"] == rule) return c;
    }
    ADD_FAILURE() << "no check " << rule << " in " << gate.dump(1);
    return {};
  }
  /// The median over trials of a compute figure ("tick_cpu_us" or "tick_wall_us"; "p50", "p99").
  static double median_of(const std::string& results, const char* figure, const char* at) {
    std::vector<double> v;
    for (const auto& [id, r] : read_records(results)) {
      v.push_back(r["compute"][figure][at].get<double>());
    }
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
  }
  TempDir dir_{"crawlbench_compute_gate"};
};

TEST_F(ComputeGate, ThreeTimesTheWorkPerTickFailsTheSameWorkPasses) {
  const std::string baseline = run("baseline", kBaselineBurn);
  const std::string same = run("same", kBaselineBurn);
  const std::string slower = run("slower", 3 * kBaselineBurn);
  for (const std::string& results : {baseline, same, slower}) {
    const auto records = read_records(results);
    ASSERT_EQ(records.size(), 8u);
    for (const auto& [id, r] : records) {
      ASSERT_NE(r["outcome"], "error") << id << ": " << r["message"];
      ASSERT_TRUE(r["compute"].is_object()) << id;
      EXPECT_GE(r["compute"]["ticks"].get<int>(), 70) << id;
    }
  }
  CommandRun r = gate(same, baseline);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json pass = check(same, "max_tick_slowdown");
  EXPECT_TRUE(pass["passed"].get<bool>()) << pass.dump(1);
  EXPECT_EQ(pass["numbers"]["test"], "sign_exact");

  r = gate(slower, baseline);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const nlohmann::json fail = check(slower, "max_tick_slowdown");
  EXPECT_FALSE(fail["passed"].get<bool>()) << fail.dump(1);
  EXPECT_LT(fail["numbers"]["p_value"].get<double>(), 0.05) << fail.dump(1);
  // The tick budget holds in both: only the slowdown rule fails.
  EXPECT_TRUE(check(slower, "max_tick_p99_ms")["passed"].get<bool>());
  std::cout << "compute gate: normalised p50 ratio same " << pass["numbers"]["value"] << " (p "
            << pass["numbers"]["p_value"] << "), 3x work " << fail["numbers"]["value"] << " (p "
            << fail["numbers"]["p_value"] << ")\n";
}

TEST_F(ComputeGate, ABusyLoopOnTheSameCoreDoesNotFailTheNormalisedSlowdown) {
  const std::string pin = "taskset -c 0";
  const std::string baseline = run("quiet", kBaselineBurn, pin);
  // The neighbour: a shell busy loop on core 0, for the whole candidate run.
  const pid_t loop = ::fork();
  ASSERT_GE(loop, 0);
  if (loop == 0) {
    ::execl("/usr/bin/taskset", "taskset", "-c", "0", "/bin/sh", "-c", "while :; do :; done",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::usleep(200'000);
  const std::string loaded = run("loaded", kBaselineBurn, pin);
  ::kill(loop, SIGKILL);
  ::waitpid(loop, nullptr, 0);

  const CommandRun r = gate(loaded, baseline);
  const nlohmann::json c = check(loaded, "max_tick_slowdown");
  EXPECT_TRUE(c["passed"].get<bool>()) << c.dump(1) << "\n" << r.output;
  // The numbers for the note: raw wall and CPU per tick, the run's real-time factors, loaded
  // vs quiet, and the normalised ratio the gate tested.
  const auto overall = [](const std::string& results) {
    std::ifstream in(results + "/summary.json");
    return nlohmann::json::parse(in)["overall"];
  };
  const nlohmann::json q = overall(baseline), l = overall(loaded);
  std::cout << "busy neighbour on core 0 (loaded vs quiet): tick wall p50 "
            << median_of(loaded, "tick_wall_us", "p50") << " vs "
            << median_of(baseline, "tick_wall_us", "p50") << " us, wall p99 "
            << median_of(loaded, "tick_wall_us", "p99") << " vs "
            << median_of(baseline, "tick_wall_us", "p99") << " us; tick CPU p50 "
            << median_of(loaded, "tick_cpu_us", "p50") << " vs "
            << median_of(baseline, "tick_cpu_us", "p50") << " us; real-time factor "
            << l["real_time_factor"] << " vs " << q["real_time_factor"] << ", normalised "
            << l["compute"]["real_time_factor_norm"] << " vs "
            << q["compute"]["real_time_factor_norm"] << "; normalised tick ratio "
            << c["numbers"]["value"] << ", p " << c["numbers"]["p_value"] << "\n";
}

}  // namespace
}  // namespace crawlbench::testing
