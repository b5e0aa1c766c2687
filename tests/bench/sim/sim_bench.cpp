// Physics steps per second per core: the crawler on flat ground, on a step edge and on a rubble
// field, with our belt model and with plain Bullet (same bodies, same contacts: the robot is
// held still so both see the same contact set). The ratio of the two is the cost of the belt
// model. Each case names its time step: steps/s compare across commits only at the same dt
// (1/1000 s was the default before the convergence study chose 1/500 s); simulated seconds per
// second are steps/s times dt. Run: build/tests/bench/sim/sim_bench
#include <benchmark/benchmark.h>

#include "sim_fixture.hpp"

namespace crawlbench::sim {
namespace {

enum Terrain { kFlat = 0, kStep = 1, kRubble = 2 };

World make_world(int terrain, bool belt_model, int iterations, double dt_s) {
  PhysicsConfig config;
  config.belt_model = belt_model;
  config.solver_iterations = iterations;
  config.dt_s = dt_s;
  switch (terrain) {
    case kFlat:
      return World(testing::crawler(), testing::flat(), config, testing::start_pose());
    case kStep:
      // Straddling a 0.2 m step edge: front on top, rear on the ground, tilted.
      return World(testing::crawler(), testing::step(0.2, 0.0), config,
                   core::make_pose(core::Vec3(0.0, 0, 0.33), 0, -0.3, 0));
    default:
      return World(testing::crawler(), testing::rubble(), config,
                   core::make_pose(core::Vec3(1.6, 0, 0.25), 0, 0, 0.3));
  }
}

void BM_Steps(benchmark::State& state) {
  const int terrain = static_cast<int>(state.range(0));
  const bool belt_model = state.range(1) != 0;
  const bool driving = state.range(2) != 0;
  const int iterations = static_cast<int>(state.range(3));
  const int steps_per_s = static_cast<int>(state.range(4));
  const double dt_s = 1.0 / steps_per_s;
  auto start = [&] {
    World world = make_world(terrain, belt_model, iterations, dt_s);
    world.advance(1.0);  // settle
    if (driving) world.set_velocity_command(0.2, 0.1);
    return world;
  };
  // A drive starts again every 5 s of simulated time, so that a long run measures the same
  // stretch of terrain as a short one (and does not drive off its end).
  const int64_t settle_and_drive_steps = 6 * steps_per_s;
  World world = start();
  double contacts = 0;
  for (auto _ : state) {
    if (world.step_count() >= settle_and_drive_steps) {
      state.PauseTiming();
      world = start();
      state.ResumeTiming();
    }
    world.step();
    contacts += static_cast<double>(world.contacts().size());
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["contacts"] = contacts / static_cast<double>(state.iterations());
  state.SetLabel(std::string(terrain == kFlat   ? "flat"
                             : terrain == kStep ? "step"
                                                : "rubble") +
                 (belt_model ? " belts" : " bare") + (driving ? " driving" : " still") +
                 " iter=" + std::to_string(iterations) + " dt=1/" + std::to_string(steps_per_s));
}

// Args: terrain, belt model, driving, solver iterations, steps per simulated second (1/dt).
// Driving at the default 50 iterations and at 25, the lever measured in src/sim/README.md
// ("Fewer iterations").
BENCHMARK(BM_Steps)
    ->ArgsProduct({{kFlat, kStep, kRubble}, {1, 0}, {0}, {50}, {500}})
    ->ArgsProduct({{kFlat, kStep, kRubble}, {1}, {1}, {25, 50}, {500, 1000}})
    ->ArgsProduct({{kFlat}, {1, 0}, {0}, {10}, {500}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace crawlbench::sim

BENCHMARK_MAIN();
