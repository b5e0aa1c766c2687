// Per-tick cost of the controller API: the same rule (imu_leveling) called directly, as a
// built-in behind the public interface, as a dlopen'ed plugin (the example plugin) and as an
// external Python process over JSON lines (the example controller), with and without the
// 22.6k-point cloud; and the Kanazawa controller direct vs behind the interface (the adapter
// copies the cloud). Ratios of wall time to the direct call are printed at the end, from this
// same run (wall time: the external child's work is not in this process's CPU time).

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>

#include "../../perception/synthetic_terrain.hpp"
#include "control/api_adapter.hpp"
#include "control/baselines.hpp"
#include "control/external_controller.hpp"
#include "control/kanazawa_controller.hpp"
#include "control/plugin_controller.hpp"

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

const api::Kinematics kKinematics = control::to_api(control::Kinematics{});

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
  control::BuiltinController controller(
      std::make_unique<control::ImuLevelingController>(control::ImuLevelingParams{}));
  run_api(state, controller, false);
}
BENCHMARK(BM_Leveling_Builtin)->Unit(benchmark::kMicrosecond);

void BM_Leveling_Plugin(benchmark::State& state) {
  control::PluginController controller(control::PluginLibrary::open(LEVELING_PLUGIN), {});
  run_api(state, controller, state.range(0) != 0);
}
BENCHMARK(BM_Leveling_Plugin)->Arg(0)->Arg(1)->ArgName("cloud")->Unit(benchmark::kMicrosecond);

void BM_Leveling_External(benchmark::State& state) {
  control::ExternalSpec spec;
  spec.command = {"/usr/bin/python3", LEVELING_PY};
  if (state.range(0) != 0) spec.command.push_back("--cloud");
  control::ExternalController controller(spec);
  run_api(state, controller, state.range(0) != 0);
}
BENCHMARK(BM_Leveling_External)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("cloud")
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(0.5);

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
  control::BuiltinController controller(
      std::make_unique<control::KanazawaController>(control::KanazawaParams{}));
  run_api(state, controller, true);
}
BENCHMARK(BM_Kanazawa_Builtin)->Unit(benchmark::kMicrosecond);

/// The console output, then each benchmark's time per tick over its family's direct call.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      // Wall time: an external controller's work is in its own process, not in our CPU time.
      if (run.run_type == Run::RT_Iteration)
        times_[run.benchmark_name()] = run.GetAdjustedRealTime();
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\nper-tick wall time relative to the direct call of the same rule (this run):\n");
    for (const auto& [name, time] : times_) {
      const std::string family = name.substr(0, name.find('_', 3));  // BM_Leveling, BM_Kanazawa
      const auto direct = times_.find(family + "_Direct");
      if (direct == times_.end() || direct->second <= 0) continue;
      std::printf("  %-46s %10.2f us  %9.1fx  overhead %+10.2f us\n", name.c_str(), time,
                  time / direct->second, time - direct->second);
    }
  }

 private:
  std::map<std::string, double> times_;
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
