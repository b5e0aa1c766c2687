// One perception + control tick of the Kanazawa 2025 controller on one core, with a cloud of
// about 20k points (a 0.3 m step 0.3 m ahead, sampled every 17 mm over ±1.2 m, plus its riser).
// Target: well under 1 ms per tick (the paper runs at 20 Hz).

#include <benchmark/benchmark.h>

#include "../../perception/synthetic_terrain.hpp"
#include "control/kanazawa_controller.hpp"
#include "control/kanazawa_equations.hpp"
#include "perception/terrain_map.hpp"

namespace crawlbench {
namespace {

core::PointCloud bench_cloud() {
  const auto step = [](double x, double) { return x >= 0.3 ? 0.3 : 0.0; };
  const core::Pose X_WR =
      core::make_pose(core::Vec3(0, 0, 0.082), core::deg_to_rad(2), core::deg_to_rad(-5), 0.0);
  return test::height_field_cloud(step, X_WR, 1.2, 0.017, 0.0037);
}

void BM_PerceptionAndControlTick(benchmark::State& state) {
  const core::PointCloud cloud = bench_cloud();
  control::KanazawaController controller{control::KanazawaParams{}};
  control::ControlInput in;
  in.cloud = &cloud;
  in.command = {0.2, 0.1};
  in.roll_rad = core::deg_to_rad(2);
  in.pitch_rad = core::deg_to_rad(-5);
  for (auto _ : state) {
    in.time_s += 0.05;
    benchmark::DoNotOptimize(controller.tick(in));
  }
  state.counters["points"] = static_cast<double>(cloud.points_R.size());
}
BENCHMARK(BM_PerceptionAndControlTick)->Unit(benchmark::kMicrosecond);

void BM_BuildMap(benchmark::State& state) {
  const core::PointCloud cloud = bench_cloud();
  const perception::GridMapParams params;
  for (auto _ : state) {
    benchmark::DoNotOptimize(perception::build_map(cloud, core::deg_to_rad(2), core::deg_to_rad(-5),
                                                   core::Vec3::Zero(), perception::DilationShape{},
                                                   params));
  }
}
BENCHMARK(BM_BuildMap)->Unit(benchmark::kMicrosecond);

void BM_ReferenceLayers(benchmark::State& state) {
  const core::PointCloud cloud = bench_cloud();
  const perception::GridMapParams params;
  perception::GridMap map =
      perception::build_map(cloud, 0, 0, core::Vec3::Zero(), perception::DilationShape{}, params);
  for (auto _ : state) {
    perception::compute_reference_layers(map, params);
    benchmark::DoNotOptimize(map);
  }
}
BENCHMARK(BM_ReferenceLayers)->Unit(benchmark::kMicrosecond);

void BM_Algorithm1FourFlippers(benchmark::State& state) {
  const core::PointCloud cloud = bench_cloud();
  const perception::GridMap map = perception::build_map(
      cloud, 0, 0, core::Vec3::Zero(), perception::DilationShape{}, perception::GridMapParams{});
  const control::PoseControlParams p;
  const control::Kinematics k;
  control::FlipperPoseInB pose;
  for (auto _ : state) {
    for (control::Flipper f : control::kFlippers) {
      benchmark::DoNotOptimize(control::search_flipper(map, pose, f, k, p));
    }
  }
}
BENCHMARK(BM_Algorithm1FourFlippers)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace crawlbench

BENCHMARK_MAIN();
