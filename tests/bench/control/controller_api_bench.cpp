// Per-tick cost of the controller API: the same rule (imu_leveling) called directly, as a
// built-in behind the public interface, as a dlopen'ed plugin (the example plugin) and as an
// external Python process over JSON lines (the example controller), with and without the
// 22.6k-point cloud; and the Kanazawa controller direct vs behind the interface (the adapter
// copies the cloud). Ratios to the direct call, CPU and wall time, are printed at the end,
// from this same run.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>

#include "../../perception/synthetic_terrain.hpp"
#include "control/baselines.hpp"
#include "control/kanazawa_controller.hpp"
#include "hosting/api_adapter.hpp"
#include "hosting/external_controller.hpp"
#include "hosting/plugin_controller.hpp"

namespace crawlbench {
namespace {

const core::PointCloud& bench_cloud() {
  static const core::PointCloud cloud = [] {
    const auto step = [](double x, double) { return x >= 0.3 ? 0.3 : 0.0; };
    const core::Pose X_WR =
        core::make_pose(core::Vec3(0, 0, 0.082), core::deg_to_rad(2), core::deg_to_rad(-5), 0.0);
    return test::height_field_cloud(step, X_WR, 1.2, 0.017, 0.0037);
  }();
  return cloud;
}

const api::Kinematics kKinematics = hosting::to_api(control::Kinematics{});

api::TickInput api_input(double t, bool with_cloud) {
  api::TickInput in{};
  in.time_s = t;
  in.roll_rad = core::deg_to_rad(2);
  in.pitch_rad = core::deg_to_rad(-5);
  in.command_v_mps = 0.2;
  in.command_omega_radps = 0.1;
  in.kinematics = &kKinematics;
  if (with_cloud) {
    in.cloud_xyz_R = bench_cloud().points_R.front().data();
    in.cloud_size = bench_cloud().points_R.size();
  }
  return in;
}

void run_api(benchmark::State& state, api::Controller& controller, bool with_cloud) {
  controller.reset();
  double t = 0.0;
  for (auto _ : state) {
    t += 0.05;
    api::TickInput in = api_input(t, with_cloud);
    api::TickOutput out{};
    controller.tick(in, out);
    benchmark::DoNotOptimize(out);
  }
}

void BM_Leveling_Direct(benchmark::State& state) {
  control::ImuLevelingController controller{control::ImuLevelingParams{}};
  control::ControlInput in;
  in.roll_rad = core::deg_to_rad(2);
  in.pitch_rad = core::deg_to_rad(-5);
  for (auto _ : state) {
    in.time_s += 0.05;
    benchmark::DoNotOptimize(controller.tick(in));
  }
}
BENCHMARK(BM_Leveling_Direct)->Unit(benchmark::kMicrosecond);

void BM_Leveling_Builtin(benchmark::State& state) {
  hosting::BuiltinController controller(
      std::make_unique<control::ImuLevelingController>(control::ImuLevelingParams{}));
  run_api(state, controller, false);
}
BENCHMARK(BM_Leveling_Builtin)->Unit(benchmark::kMicrosecond);

void BM_Leveling_Plugin(benchmark::State& state) {
  hosting::PluginController controller(hosting::PluginLibrary::open(LEVELING_PLUGIN), {});
  run_api(state, controller, state.range(0) != 0);
}
BENCHMARK(BM_Leveling_Plugin)->Arg(0)->Arg(1)->ArgName("cloud")->Unit(benchmark::kMicrosecond);

/// Arg: 0 nothing more, 1 the cloud, 2 the elevation grid (41 x 21 cells).
void BM_Leveling_External(benchmark::State& state) {
  hosting::ExternalSpec spec;
  spec.command = {"/usr/bin/python3", LEVELING_PY};
  if (state.range(0) == 1) spec.command.push_back("--cloud");
  if (state.range(0) == 2) spec.command.push_back("--elevation-map");
  hosting::ExternalChildPool children;
  hosting::ExternalController controller(spec, children);
  run_api(state, controller, state.range(0) != 0);
}
BENCHMARK(BM_Leveling_External)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("input")
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(0.5);

/// The elevation grid alone (what a plugin or external controller that asks for it adds).
void BM_ElevationMapBuild(benchmark::State& state) {
  hosting::ElevationMapBuilder builder;
  const api::TickInput in = api_input(0.0, true);
  for (auto _ : state) benchmark::DoNotOptimize(builder.build(in));
}
BENCHMARK(BM_ElevationMapBuild)->Unit(benchmark::kMicrosecond);

void BM_Kanazawa_Direct(benchmark::State& state) {
  control::KanazawaController controller{control::KanazawaParams{}};
  control::ControlInput in;
  in.cloud = &bench_cloud();
  in.command = {0.2, 0.1};
  in.roll_rad = core::deg_to_rad(2);
  in.pitch_rad = core::deg_to_rad(-5);
  for (auto _ : state) {
    in.time_s += 0.05;
    benchmark::DoNotOptimize(controller.tick(in));
  }
}
BENCHMARK(BM_Kanazawa_Direct)->Unit(benchmark::kMicrosecond);

void BM_Kanazawa_Builtin(benchmark::State& state) {
  hosting::BuiltinController controller(
      std::make_unique<control::KanazawaController>(control::KanazawaParams{}));
  run_api(state, controller, true);
}
BENCHMARK(BM_Kanazawa_Builtin)->Unit(benchmark::kMicrosecond);

/// The console output, then each benchmark's time per tick over its family's direct call:
/// CPU time (this process: what a built-in or plugin costs) and wall time (what an external
/// controller costs: its work is in its own process; noisy on a loaded machine).
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.run_type != Run::RT_Iteration) continue;
      times_[run.benchmark_name()] = {run.GetAdjustedCPUTime(), run.GetAdjustedRealTime()};
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\nper tick, against the direct call of the same rule (this run):\n");
    std::printf("  %-46s %12s %8s %12s %10s %14s\n", "benchmark", "CPU us", "CPU x", "wall us",
                "wall x", "wall overhead");
    for (const auto& [name, time] : times_) {
      const std::string family = name.substr(0, name.find('_', 3));  // BM_Leveling, BM_Kanazawa
      const auto direct = times_.find(family + "_Direct");
      if (direct == times_.end() || direct->second.cpu <= 0 || direct->second.wall <= 0) continue;
      std::printf("  %-46s %12.2f %8.1f %12.2f %10.1f %+14.2f\n", name.c_str(), time.cpu,
                  time.cpu / direct->second.cpu, time.wall, time.wall / direct->second.wall,
                  time.wall - direct->second.wall);
    }
  }

 private:
  struct Times {
    double cpu = 0, wall = 0;
  };
  std::map<std::string, Times> times_;
};

}  // namespace
}  // namespace crawlbench

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  crawlbench::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
