// Cost of pictures and replay frames (src/report): one Embree render of the crawler on a
// 0.20 m step per iteration, at the replay's default size and the report's picture size.
#include <benchmark/benchmark.h>

#include "core/rng.hpp"
#include "report/recorded_trial.hpp"
#include "report/renderer.hpp"
#include "terrain/terrain_spec.hpp"

namespace {

using namespace crawlbench;

void BM_RenderFrame(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const int height = width * 9 / 16;
  const int supersample = static_cast<int>(state.range(1));
  core::Rng rng(1);
  const terrain::TerrainMesh mesh = terrain::generate_terrain(terrain::StepSpec{}, rng);
  const robot::RobotModel model =
      robot::load_robot(CRAWLBENCH_SOURCE_DIR "/assets/crawler/robot.yaml");
  report::SceneRenderer renderer(sensors::make_embree_device(), mesh, model);
  batch::TrajectoryRow row;
  row.p_WR = core::Vec3(1.0, 0.0, 0.085);
  double x = 1.0;
  for (auto _ : state) {
    row.p_WR.x() = x;
    x += 0.01;  // a new pose every frame, as in a replay
    const auto X_WL = report::link_poses_W(model, row);
    benchmark::DoNotOptimize(renderer.render(report::orbit_camera(row.p_WR, 2.6, 1.0, 0.4), X_WL,
                                             width, height, supersample));
  }
  state.counters["rays_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * width * height * supersample * supersample,
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderFrame)
    ->Args({960, 1})
    ->Args({640, 2})
    ->Args({320, 1})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
