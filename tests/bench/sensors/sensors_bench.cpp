// Speed of the sensors layer on one core. Reports rays/s of the full LiDAR model (pattern,
// noise, dropout, self-filter, packets of 16, points into R), of bare rtcIntersect1 and of
// Bullet's rayTest on the same scene and rays (and of bare coherent rtcIntersect16 packets, to
// show the model's own overhead), their ratios (targets: full model >= 85 % of
// bare rtcIntersect1, >= 8x Bullet), and scans/s for each preset.
//
//   build/tests/bench/sensors/sensors_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>

#include "bullet_scene.hpp"
#include "sensors/lidar.hpp"
#include "sensors/map_source.hpp"

namespace crawlbench::sensors {
namespace {

using core::Pose;
using core::Vec3;

// One world: the rubble terrain with stairs and the robot (5 links) as instances.
struct World {
  terrain::TerrainMesh terrain = testing::test_terrain(5);
  Pose X_WR = core::make_pose(Vec3(0.2, 0.1, 0.1), 0.05, -0.1, 0.3);
  Pose X_RL = testing::lidar_mount(0.25);
  testing::TestRobot robot = testing::test_robot(X_WR, {0.9, -0.3, 0.2, 0.0});
  std::shared_ptr<EmbreeDevice> device = make_embree_device("threads=1");
  std::unique_ptr<RayScene> scene = testing::embree_scene(device, terrain, robot);
};

World& world() {
  static World w;  // built once for all benchmarks of this program
  return w;
}

// The default sensor's rays of one scan in W (origin, unit directions).
struct Rays {
  Vec3 origin;
  std::vector<Vec3> dirs_W;
  float max_range;
};

Rays default_rays() {
  const Lidar lidar(LidarConfig{}, world().X_RL);
  std::vector<Vec3> dirs_L;
  std::vector<double> times;
  lidar.pattern(0.0, dirs_L, times);
  const Pose X_WL = world().X_WR * world().X_RL;
  Rays r{X_WL.translation(), {}, static_cast<float>(lidar.config().max_range_m)};
  for (const Vec3& d : dirs_L) r.dirs_W.push_back(X_WL.linear() * d);
  return r;
}

void BM_FullSensorModel(benchmark::State& state) {
  const Lidar lidar(LidarConfig{}, world().X_RL);  // default os0-64, with its range noise
  core::Rng rng(1);
  size_t points = 0;
  for (auto _ : state) {
    const core::PointCloud cloud = lidar.scan(*world().scene, world().X_WR, 0.0, rng);
    points += cloud.points_R.size();
    benchmark::DoNotOptimize(cloud.points_R.data());
  }
  state.SetItemsProcessed(state.iterations() * lidar.config().rays_per_scan());
  state.counters["points_per_scan"] = static_cast<double>(points) / state.iterations();
}
BENCHMARK(BM_FullSensorModel)->Unit(benchmark::kMillisecond);

void BM_BareRtcIntersect1(benchmark::State& state) {
  const Rays rays = default_rays();
  const RTCScene scene = world().scene->handle();
  ScopedFlushDenormals flush;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  size_t hits = 0;
  for (auto _ : state) {
    for (const Vec3& d : rays.dirs_W) {
      RTCRayHit rh = make_ray_hit(rays.origin, d, 0.0f, rays.max_range);
      rtcIntersect1(scene, &context, &rh);
      hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    }
  }
  benchmark::DoNotOptimize(hits);
  state.SetItemsProcessed(state.iterations() * rays.dirs_W.size());
}
BENCHMARK(BM_BareRtcIntersect1)->Unit(benchmark::kMillisecond);

// The same rays in coherent packets of 16, with nothing else: what the full model costs on top
// of its own tracing.
void BM_BareRtcIntersect16(benchmark::State& state) {
  const Rays rays = default_rays();
  const RTCScene scene = world().scene->handle();
  ScopedFlushDenormals flush;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  RTCRayHit16 packet;
  alignas(64) int valid[16];
  size_t hits = 0;
  const size_t n = rays.dirs_W.size();
  for (auto _ : state) {
    for (size_t base = 0; base < n; base += 16) {
      for (int j = 0; j < 16; ++j) {
        const size_t i = base + j;
        valid[j] = i < n ? -1 : 0;
        if (i >= n) continue;
        const Vec3& d = rays.dirs_W[i];
        packet.ray.org_x[j] = static_cast<float>(rays.origin.x());
        packet.ray.org_y[j] = static_cast<float>(rays.origin.y());
        packet.ray.org_z[j] = static_cast<float>(rays.origin.z());
        packet.ray.dir_x[j] = static_cast<float>(d.x());
        packet.ray.dir_y[j] = static_cast<float>(d.y());
        packet.ray.dir_z[j] = static_cast<float>(d.z());
        packet.ray.tnear[j] = 0.0f;
        packet.ray.tfar[j] = rays.max_range;
        packet.ray.time[j] = 0.0f;
        packet.ray.mask[j] = std::numeric_limits<unsigned int>::max();
        packet.ray.id[j] = j;
        packet.ray.flags[j] = 0;
        packet.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
        packet.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, scene, &context, &packet);
      for (int j = 0; j < 16; ++j)
        hits += valid[j] && packet.hit.geomID[j] != RTC_INVALID_GEOMETRY_ID;
    }
  }
  benchmark::DoNotOptimize(hits);
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_BareRtcIntersect16)->Unit(benchmark::kMillisecond);

void BM_BulletRayTest(benchmark::State& state) {
  const Rays rays = default_rays();
  const testing::BulletScene bullet(world().terrain, world().robot);
  size_t hits = 0;
  for (auto _ : state) {
    for (const Vec3& d : rays.dirs_W) hits += bullet.ray(rays.origin, d, rays.max_range) >= 0.0;
  }
  benchmark::DoNotOptimize(hits);
  state.SetItemsProcessed(state.iterations() * rays.dirs_W.size());
}
BENCHMARK(BM_BulletRayTest)->Unit(benchmark::kMillisecond);

// Moving the robot's five links and recommitting the top level: paid once per scan.
void BM_UpdateLinksAndCommit(benchmark::State& state) {
  RayScene& scene = *world().scene;
  double x = 0.0;
  for (auto _ : state) {
    x += 1e-4;
    const Pose X_WR = core::make_pose(Vec3(0.2 + x, 0.1, 0.1), 0.05, -0.1, 0.3);
    const auto robot = testing::test_robot(X_WR, {0.9, -0.3, 0.2, 0.0});
    scene.set_robot_link_poses(robot.X_WL);
    scene.commit();
  }
  const auto robot = world().robot;
  scene.set_robot_link_poses(robot.X_WL);
  scene.commit();
}
BENCHMARK(BM_UpdateLinksAndCommit)->Unit(benchmark::kMicrosecond);

// Arg: LidarConfig::range_median_columns (1 = off), to read the filter's cost as a ratio.
void BM_ScanPreset(benchmark::State& state, const std::string& preset) {
  LidarConfig config = lidar_preset(preset);
  config.range_median_columns = static_cast<int>(state.range(0));
  const Lidar lidar(config, world().X_RL);
  core::Rng rng(1);
  for (auto _ : state) {
    const core::PointCloud cloud = lidar.scan(*world().scene, world().X_WR, 0.1, rng);
    benchmark::DoNotOptimize(cloud.points_R.data());
  }
  state.SetItemsProcessed(state.iterations() * lidar.config().rays_per_scan());
  state.counters["scans_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_ScanPreset, vlp16, std::string("vlp16"))
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ScanPreset, os0_64, std::string("os0-64"))
    ->Arg(1)
    ->Arg(5)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ScanPreset, os1_64, std::string("os1-64"))
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ScanPreset, mid360, std::string("mid360"))
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

// One 20 Hz control tick of lidar_accumulated with 2 s of history: a new scan every other tick
// and the fusion of about 20 scans into R.
void BM_AccumulatedTick(benchmark::State& state) {
  const Lidar lidar(LidarConfig{}, world().X_RL);
  AccumulationConfig config;
  config.voxel_size_m = state.range(0) / 1000.0;
  AccumulatedLidarMapSource source(lidar, config);
  core::Rng rng(1);
  auto pose = [](double t) {  // small back-and-forth motion: stays on the scene
    return core::make_pose(Vec3(0.2 + 0.1 * std::sin(t), 0.1, 0.1), 0.05, -0.1, 0.3);
  };
  double t = 0.0;
  for (int i = 0; i < 40; ++i, t += 0.05) source.update({t, pose(t), world().scene.get()}, rng);
  size_t points = 0;
  for (auto _ : state) {
    const core::PointCloud cloud = source.update({t, pose(t), world().scene.get()}, rng);
    points += cloud.points_R.size();
    t += 0.05;
  }
  state.counters["points_per_tick"] = static_cast<double>(points) / state.iterations();
}
// Argument: voxel edge in mm (0: every point kept).
BENCHMARK(BM_AccumulatedTick)->Arg(0)->Arg(20)->Unit(benchmark::kMillisecond);

// Console output plus the rays/s of each run, for the ratios printed at the end.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      const auto it = run.counters.find("items_per_second");
      if (it != run.counters.end()) rate_[run.benchmark_name()] = it->second.value;
    }
  }
  void print_ratios() const {
    const double full = get("BM_FullSensorModel"), bare = get("BM_BareRtcIntersect1"),
                 bare16 = get("BM_BareRtcIntersect16"), bullet = get("BM_BulletRayTest");
    if (full > 0 && bare16 > 0) {
      std::printf("full sensor model / bare rtcIntersect16: %.2f (the model's own overhead)\n",
                  full / bare16);
    }
    if (full > 0 && bare > 0) {
      std::printf("full sensor model / bare rtcIntersect1: %.2f (target >= 0.85)\n", full / bare);
    }
    if (full > 0 && bullet > 0) {
      std::printf("full sensor model / Bullet rayTest:     %.1fx (target >= 8x)\n", full / bullet);
    }
  }

 private:
  double get(const std::string& prefix) const {
    for (const auto& [name, rate] : rate_) {
      if (name.rfind(prefix, 0) == 0) return rate;
    }
    return 0.0;
  }
  std::map<std::string, double> rate_;
};

}  // namespace
}  // namespace crawlbench::sensors

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  crawlbench::sensors::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_ratios();
  benchmark::Shutdown();
  return 0;
}
