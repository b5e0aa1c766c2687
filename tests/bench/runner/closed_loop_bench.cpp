// The closed loop's speed per core (issue 18): whole physics trials as `crawlbench run` runs
// them (terrain, robot, world, sensors, map, controller, metrics), reported as the real-time
// factor per core: simulated seconds per second of CPU of the whole process (the LiDAR's ray
// casting runs on oneTBB's threads too, so the calling thread's time alone would flatter it).
// Cases: the paper's 0.20 m step (configs/suites/paper.yaml step_020) with the oracle map and
// with lidar_accumulated (paper_lidar.yaml step_020), light rubble (rubble.yaml light, the paper's
// controller) with the oracle; and the physics alone, without sensors or controller: the crawler
// driving at 0.2 m/s on the sim tests' flat ground, 0.2 m step and rubble field, with the belt
// model and as bare Bullet (belt_model: false, same bodies). Compare cases as ratios within one
// run. Run: crawlbench bench closed_loop_bench (or build/tests/bench/runner/closed_loop_bench).
#include <benchmark/benchmark.h>

#include <ctime>
#include <filesystem>
#include <string>

#include "batch/suite.hpp"
#include "batch/trial.hpp"
#include "runner/simulation_runner.hpp"
#include "sim_fixture.hpp"

namespace crawlbench {
namespace {

namespace fs = std::filesystem;

double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct TrialCase {
  const char* label;
  const char* suite;  // under configs/suites/
  const char* scenario;
};

const TrialCase kTrials[] = {
    {"step_020 oracle", "paper.yaml", "step_020"},
    {"step_020 lidar_accumulated", "paper_lidar.yaml", "step_020"},
    {"rubble light oracle", "rubble.yaml", "light"},
};

// One whole trial per iteration (trial 0 of the scenario: for rubble, the paper's controller).
void BM_ClosedLoop(benchmark::State& state) {
  const TrialCase& c = kTrials[state.range(0)];
  const fs::path suite_file = fs::path(CRAWLBENCH_SOURCE_DIR) / "configs" / "suites" / c.suite;
  const batch::SuiteSpec suite = batch::read_suite_file(suite_file);
  size_t scenario = suite.scenarios.size();
  for (size_t i = 0; i < suite.scenarios.size(); ++i) {
    if (suite.scenarios[i].name == c.scenario) scenario = i;
  }
  if (scenario == suite.scenarios.size()) {
    state.SkipWithError((std::string("no scenario ") + c.scenario).c_str());
    return;
  }
  const batch::Trial trial =
      batch::make_trial(suite, {scenario, 0, batch::trial_id(c.scenario, 0), {}});
  const runner::SimulationRunner runner(suite_file.parent_path());
  // A run loads the robot model once for all its trials; listing the trial's inputs loads it
  // here, so the timed trial is one of a batch (the URDF's meshes took 7 % of a step trial).
  benchmark::DoNotOptimize(runner.input_files(trial));
  double simulated_s = 0.0, cpu_s = 0.0;
  std::string outcome;
  for (auto _ : state) {
    const double start = process_cpu_s();
    const batch::TrialResult result = runner.run(trial, batch::TrialContext{});
    cpu_s += process_cpu_s() - start;
    simulated_s += result.metrics.sim_time_s;
    outcome = batch::to_string(result.outcome);
  }
  state.counters["rtf_per_core"] = simulated_s / cpu_s;
  state.counters["sim_s"] = simulated_s / static_cast<double>(state.iterations());
  state.SetLabel(std::string(c.label) + " (" + outcome + ")");
}
BENCHMARK(BM_ClosedLoop)->DenseRange(0, 2)->Iterations(1)->Unit(benchmark::kSecond);

// The physics alone: 10 simulated seconds of driving per iteration.
void BM_PhysicsAlone(benchmark::State& state) {
  const int terrain = static_cast<int>(state.range(0));
  sim::PhysicsConfig config;
  config.belt_model = state.range(1) != 0;
  const terrain::TerrainMesh mesh = terrain == 0   ? sim::testing::flat()
                                    : terrain == 1 ? sim::testing::step(0.2, 0.9)
                                                   : sim::testing::rubble();
  constexpr double kDriven_s = 10.0;
  double cpu_s = 0.0;
  for (auto _ : state) {
    sim::World world(sim::testing::crawler(), mesh, config,
                     terrain == 2 ? core::make_pose(core::Vec3(1.6, 0, 0.25), 0, 0, 0.3)
                                  : sim::testing::start_pose());
    world.advance(0.5);  // settle
    world.set_velocity_command(0.2, 0.0);
    const double start = process_cpu_s();
    world.advance(kDriven_s);
    cpu_s += process_cpu_s() - start;
  }
  state.counters["rtf_per_core"] = kDriven_s * static_cast<double>(state.iterations()) / cpu_s;
  state.SetLabel(std::string(terrain == 0   ? "flat"
                             : terrain == 1 ? "step 0.2 m"
                                            : "rubble") +
                 (config.belt_model ? ", belt model" : ", bare Bullet"));
}
BENCHMARK(BM_PhysicsAlone)
    ->ArgsProduct({{0, 1, 2}, {1, 0}})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace crawlbench

BENCHMARK_MAIN();
