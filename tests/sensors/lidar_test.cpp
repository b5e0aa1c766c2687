#include "sensors/lidar.hpp"

#include <gtest/gtest.h>
#include <xmmintrin.h>

#include <array>
#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include "sensors/ray_scene.hpp"
#include "test_scenes.hpp"

namespace crawlbench::sensors {
namespace {

using core::Pose;
using core::Vec3;

LidarConfig noiseless(const std::string& preset) {
  LidarConfig c = lidar_preset(preset);
  c.range_noise_stddev_m = 0.0;
  return c;
}

// A custom sensor whose every ray looks down onto a plane: (channels x columns) rays.
LidarConfig downward(int channels, int columns) {
  LidarConfig c = lidar_preset("custom");
  for (int i = 0; i < channels; ++i) {
    c.channel_elevations_rad.push_back(core::deg_to_rad(-80.0 + 70.0 * i / (channels - 1)));
  }
  c.horizontal_resolution_rad = 2.0 * core::kPi / columns;
  c.min_range_m = 0.05;
  c.max_range_m = 50.0;
  return c;
}

TEST(Lidar, RangesToAPlaneAtAKnownDistanceWithinOneMillimetre) {
  auto device = make_embree_device();
  RayScene scene(device, testing::flat_ground(60.0, -0.25));
  scene.commit();
  const double height = 0.6;  // sensor above the plane
  const Pose X_RL = core::make_pose(Vec3(0.1, 0.0, 0.35), 0.0, 0.0, 0.0);
  const Pose X_WR = core::make_pose(Vec3(1.0, -2.0, height - 0.25 - 0.35), 0.0, 0.0, 0.3);
  for (const char* preset : {"os0-64", "vlp16", "mid360"}) {
    Lidar lidar(noiseless(preset), X_RL);
    core::Rng rng(7);
    const core::PointCloud cloud = lidar.scan(scene, X_WR, 0.0, rng);
    ASSERT_GT(cloud.points_R.size(), 1000u) << preset;
    double worst = 0.0;
    for (const Vec3& p_R : cloud.points_R) {
      const Vec3 p_L = X_RL.inverse() * p_R;
      const Vec3 d_W = (X_WR * X_RL).linear() * p_L.normalized();
      const double expected = height / -d_W.z();  // analytic range along that direction
      worst = std::max(worst, std::abs(p_L.norm() - expected));
      EXPECT_NEAR((X_WR * p_R).z(), -0.25, 1e-3);
    }
    EXPECT_LT(worst, 1e-3) << preset;
  }
}

TEST(Lidar, RangesInsideABoxWithinOneMillimetre) {
  auto device = make_embree_device();
  const Vec3 half(2.0, 3.0, 1.5);
  terrain::TerrainMesh room;
  testing::append(room, testing::box_mesh(half), Pose::Identity());
  RayScene scene(device, room);
  scene.commit();
  const Pose X_WR = core::make_pose(Vec3(0.4, -0.7, 0.2), 0.1, -0.2, 0.9);
  const Pose X_RL = core::make_pose(Vec3(0.0, 0.0, 0.3), 0.0, 0.0, 0.0);
  Lidar lidar(noiseless("os0-64"), X_RL);
  core::Rng rng(1);
  const core::PointCloud cloud = lidar.scan(scene, X_WR, 0.0, rng);
  ASSERT_EQ(cloud.points_R.size(), static_cast<size_t>(lidar.config().rays_per_scan()));
  const Pose X_WL = X_WR * X_RL;
  const Vec3 o = X_WL.translation();
  double worst = 0.0;
  for (const Vec3& p_R : cloud.points_R) {
    const Vec3 p_L = X_RL.inverse() * p_R;
    const Vec3 d = X_WL.linear() * p_L.normalized();
    double expected = 1e9;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(d(k)) < 1e-12) continue;
      const double wall = d(k) > 0 ? half(k) : -half(k);
      expected = std::min(expected, (wall - o(k)) / d(k));
    }
    worst = std::max(worst, std::abs(p_L.norm() - expected));
  }
  EXPECT_LT(worst, 1e-3);
}

// Range errors of one scan of `config` (a downward() sensor) from 0.5 m above a plane.
struct RangeErrors {
  size_t points = 0;
  double mean = 0.0, stddev = 0.0, largest = 0.0;  // m
};
RangeErrors range_errors_over_a_plane(const LidarConfig& config) {
  auto device = make_embree_device();
  RayScene scene(device, testing::flat_ground(50.0));
  scene.commit();
  const Pose X_WR = core::make_pose(Vec3(0.0, 0.0, 0.5), 0.0, 0.0, 0.0);
  Lidar lidar(config, Pose::Identity());
  core::Rng rng(2024);
  const core::PointCloud cloud = lidar.scan(scene, X_WR, 0.0, rng);
  RangeErrors e;
  double sum = 0.0, sum2 = 0.0;
  for (const Vec3& p_R : cloud.points_R) {
    const double error = p_R.norm() - 0.5 / -p_R.normalized().z();
    sum += error;
    sum2 += error * error;
    e.largest = std::max(e.largest, error);
  }
  e.points = cloud.points_R.size();
  const double n = static_cast<double>(e.points);
  e.mean = sum / n;
  e.stddev = std::sqrt(sum2 / n - e.mean * e.mean);
  return e;
}

TEST(Lidar, RangeNoiseStandardDeviationWithinTenPercentOverAHundredThousandRays) {
  LidarConfig config = downward(100, 1000);
  config.range_noise_stddev_m = 0.02;
  const RangeErrors e = range_errors_over_a_plane(config);
  ASSERT_EQ(e.points, 100000u);
  EXPECT_NEAR(e.stddev, 0.02, 0.002);
  EXPECT_LT(std::abs(e.mean), 5.0 * 0.02 / std::sqrt(100000.0));
}

// Ranges are column-major (column × channels + channel): with one channel, the columns in
// azimuth order.
constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

TEST(RangeMedianFilter, ReplacesAnIsolatedOutlierByItsNeighbours) {
  std::vector<double> out;
  median_filter_ranges({1.00, 1.01, 1.30, 0.99, 1.02, 1.00}, 1, 3, 0.06, out);
  // Column 2 has no neighbour within 0.06 m: median of {1.01, 1.30, 0.99} = 1.01.
  EXPECT_DOUBLE_EQ(out[2], 1.01);
  // Column 1: its window {1.00, 1.01, 1.30}; 1.30 is another surface: median of {1.00, 1.01}.
  EXPECT_DOUBLE_EQ(out[1], 1.005);
  EXPECT_DOUBLE_EQ(out[4], 1.00);  // {0.99, 1.02, 1.00}
}

TEST(RangeMedianFilter, KeepsADepthEdgeWhereItIs) {
  std::vector<double> out;
  // A 5-column median without the gate would move each edge (one of them across the wrap).
  for (const std::vector<double>& edge :
       {std::vector<double>{1.0, 1.0, 1.0, 2.0, 2.0, 2.0}, {1.0, 1.0, 2.0, 2.0, 2.0, 2.0}}) {
    median_filter_ranges(edge, 1, 5, 0.06, out);
    EXPECT_EQ(out, edge);
  }
}

TEST(RangeMedianFilter, SkipsMissingReturnsWrapsTheAzimuthAndKeepsChannelsApart) {
  std::vector<double> out;
  // Two channels: column-major pairs (channel 0, channel 1).
  const std::vector<double> ranges = {1.00, 5.0, 1.04, 5.0, kNone, 5.0, 1.02, 5.0};
  median_filter_ranges(ranges, 2, 3, 0.06, out);
  EXPECT_TRUE(std::isnan(out[4]));
  EXPECT_DOUBLE_EQ(out[2], 1.02);  // column 1: {1.00, 1.04} without column 2's missing return
  EXPECT_DOUBLE_EQ(out[0], 1.02);  // column 0 sees column 3 across the wrap: {1.02, 1.00, 1.04}
  for (int column = 0; column < 4; ++column) EXPECT_DOUBLE_EQ(out[2 * column + 1], 5.0);
  median_filter_ranges(ranges, 2, 1, 0.06, out);
  EXPECT_EQ(out.size(), ranges.size());
  for (size_t i = 0; i < ranges.size(); ++i) {
    if (!std::isnan(ranges[i])) {
      EXPECT_EQ(out[i], ranges[i]);  // a window of 1 is no filter
    }
  }
}

TEST(Lidar, RangeMedianOverFiveColumnsHalvesTheNoiseOnAPlaneAndKeepsItsMean) {
  LidarConfig config = downward(100, 1000);
  config.range_noise_stddev_m = 0.02;
  config.range_median_gate_m = 4.0 * 0.02;  // as the default's 0.06 m for the presets' 0.015 m
  const RangeErrors raw = range_errors_over_a_plane(config);
  config.range_median_columns = 5;
  const RangeErrors filtered = range_errors_over_a_plane(config);
  EXPECT_EQ(filtered.points, raw.points);
  // The median of 5 Gaussians has σ ≈ 0.54 σ (the sensor looks straight down, so the rays of
  // one channel all hit the plane at the same true range).
  EXPECT_NEAR(filtered.stddev / raw.stddev, 0.54, 0.05);
  EXPECT_LT(std::abs(filtered.mean), 5.0 * 0.02 / std::sqrt(100000.0));
  // The upper tail Eq. 1's maximum picks shrinks with it.
  EXPECT_LT(filtered.largest, 0.7 * raw.largest);
}

TEST(Lidar, DropoutRemovesTheConfiguredFraction) {
  auto device = make_embree_device();
  RayScene scene(device, testing::flat_ground(50.0));
  scene.commit();
  LidarConfig config = downward(50, 1000);
  config.dropout_probability = 0.3;
  Lidar lidar(config, Pose::Identity());
  core::Rng rng(5);
  ScanCounts counts;
  const auto cloud =
      lidar.scan(scene, core::make_pose(Vec3(0, 0, 0.5), 0, 0, 0), 0.0, rng, &counts);
  EXPECT_EQ(counts.hits, 50000);
  EXPECT_NEAR(static_cast<double>(cloud.points_R.size()) / counts.hits, 0.7, 0.01);
}

TEST(Lidar, RangeDependentDropoutGrowsWithRange) {
  auto device = make_embree_device();
  RayScene scene(device, testing::flat_ground(50.0));
  scene.commit();
  LidarConfig config = downward(50, 1000);
  config.max_range_m = 4.0;
  config.range_dropout_start_m = 1.0;
  config.dropout_at_max_range = 1.0;  // certain loss at 4 m, linear from 1 m
  Lidar lidar(config, Pose::Identity());
  core::Rng rng(5);
  const auto cloud = lidar.scan(scene, core::make_pose(Vec3(0, 0, 0.5), 0, 0, 0), 0.0, rng);
  int near = 0, mid = 0, far = 0;
  for (const Vec3& p : cloud.points_R) {
    const double r = p.norm();
    if (r < 1.0) ++near;
    if (r > 2.4 && r < 2.6) ++mid;
    if (r > 3.9) ++far;
  }
  EXPECT_GT(near, 0);
  EXPECT_GT(mid, 0);
  EXPECT_EQ(far, 0);
  // At 2.5 m the loss probability is 0.5: compare with a dropout-free scan.
  LidarConfig clean = config;
  clean.dropout_at_max_range = 0.0;
  const auto all = Lidar(clean, Pose::Identity())
                       .scan(scene, core::make_pose(Vec3(0, 0, 0.5), 0, 0, 0), 0.0, rng);
  int mid_all = 0;
  for (const Vec3& p : all.points_R) mid_all += (p.norm() > 2.4 && p.norm() < 2.6);
  EXPECT_NEAR(static_cast<double>(mid) / mid_all, 0.5, 0.1);
}

TEST(Lidar, AngularJitterMovesTheBeamNotTheReportedDirection) {
  auto device = make_embree_device();
  RayScene scene(device, testing::flat_ground(50.0));
  scene.commit();
  LidarConfig config = downward(20, 500);
  config.angular_jitter_stddev_rad = core::deg_to_rad(0.5);
  Lidar lidar(config, Pose::Identity());
  core::Rng rng(9);
  const auto cloud = lidar.scan(scene, core::make_pose(Vec3(0, 0, 0.5), 0, 0, 0), 0.0, rng);
  std::vector<Vec3> dirs;
  std::vector<double> times;
  lidar.pattern(0.0, dirs, times);
  ASSERT_EQ(cloud.points_R.size(), dirs.size());
  double max_angle = 0.0, sum_error2 = 0.0;
  for (size_t i = 0; i < dirs.size(); ++i) {
    const Vec3 d = cloud.points_R[i].normalized();
    max_angle = std::max(max_angle, d.cross(dirs[i]).norm());  // sin of the angle
    const double e = cloud.points_R[i].z() + 0.5;              // height error of the reported point
    sum_error2 += e * e;
  }
  EXPECT_LT(max_angle, 1e-5);                            // reported along the nominal direction
  EXPECT_GT(std::sqrt(sum_error2 / dirs.size()), 1e-3);  // but the range came from elsewhere
}

TEST(Lidar, SameSeedSameCloud) {
  auto device = make_embree_device();
  RayScene scene(device, testing::flat_ground(50.0));
  scene.commit();
  LidarConfig config = lidar_preset("os0-64");
  config.dropout_probability = 0.1;
  config.angular_jitter_stddev_rad = 0.001;
  Lidar lidar(config, Pose::Identity());
  core::Rng a(42), b(42);
  const Pose X_WR = core::make_pose(Vec3(0, 0, 0.5), 0, 0, 0);
  const auto ca = lidar.scan(scene, X_WR, 1.0, a);
  const auto cb = lidar.scan(scene, X_WR, 1.0, b);
  ASSERT_EQ(ca.points_R.size(), cb.points_R.size());
  for (size_t i = 0; i < ca.points_R.size(); ++i) ASSERT_EQ(ca.points_R[i], cb.points_R[i]);
}

TEST(Lidar, PerPointTimesSpanOneScanAndTheStampIsItsEnd) {
  auto device = make_embree_device();
  RayScene scene(device, testing::flat_ground(50.0));
  scene.commit();
  Lidar lidar(noiseless("os0-64"), Pose::Identity());
  core::Rng rng(1);
  const auto cloud = lidar.scan(scene, core::make_pose(Vec3(0, 0, 0.5), 0, 0, 0), 3.0, rng);
  ASSERT_EQ(cloud.time_s.size(), cloud.points_R.size());
  EXPECT_DOUBLE_EQ(cloud.stamp_s, 3.1);
  const auto [lo, hi] = std::minmax_element(cloud.time_s.begin(), cloud.time_s.end());
  EXPECT_GE(*lo, 0.0);
  EXPECT_LT(*hi, 0.1);
  EXPECT_GT(*hi, 0.099);
}

TEST(Lidar, RollingShutterCastsEachColumnFromThePoseAtItsTime) {
  // A wall 5 m ahead; the robot drives at 2 m/s towards it during the scan.
  auto device = make_embree_device();
  terrain::TerrainMesh wall;
  testing::append(wall, testing::box_mesh(Vec3(0.05, 20.0, 20.0)),
                  core::make_pose(Vec3(5.05, 0, 0), 0, 0, 0));
  RayScene scene(device, wall);
  scene.commit();
  LidarConfig config = noiseless("os0-64");
  config.rolling_shutter = true;
  const Pose X_RL = core::make_pose(Vec3(0.1, 0, 0.2), 0, 0, 0);
  Lidar lidar(config, X_RL);
  const Pose start = Pose::Identity();
  const Pose end = core::make_pose(Vec3(0.2, 0, 0), 0, 0, 0);  // 2 m/s × 0.1 s
  core::Rng rng(1);
  const auto cloud = lidar.scan(scene, start, end, 0.0, rng);
  int checked = 0;
  for (size_t i = 0; i < cloud.points_R.size(); ++i) {
    const Vec3& p = cloud.points_R[i];
    if (p.x() < 1.0) continue;  // not on the wall
    const double robot_x = 2.0 * cloud.time_s[i];
    EXPECT_NEAR(p.x(), 5.0 - robot_x, 1e-3) << "t = " << cloud.time_s[i];
    ++checked;
  }
  EXPECT_GT(checked, 1000);
  // Without rolling shutter every wall point is 5 m ahead of the start pose.
  config.rolling_shutter = false;
  const auto still = Lidar(config, X_RL).scan(scene, start, end, 0.0, rng);
  for (const Vec3& p : still.points_R) {
    if (p.x() > 1.0) {
      ASSERT_NEAR(p.x(), 5.0, 1e-3);
    }
  }
}

TEST(Lidar, NonRepetitivePatternChangesFromScanToScan) {
  Lidar lidar(noiseless("mid360"), Pose::Identity());
  std::vector<Vec3> a, b;
  std::vector<double> ta, tb;
  lidar.pattern(0.0, a, ta);
  lidar.pattern(0.1, b, tb);
  ASSERT_EQ(a.size(), 20000u);
  ASSERT_EQ(a.size(), b.size());
  int same = 0;
  for (size_t i = 0; i < a.size(); ++i) same += (a[i] - b[i]).norm() < 1e-6;
  EXPECT_EQ(same, 0);
  for (const Vec3& d : a) {
    const double elevation = std::asin(d.z());
    EXPECT_GE(elevation, core::deg_to_rad(-7.0) - 1e-6);
    EXPECT_LE(elevation, core::deg_to_rad(52.0) + 1e-6);
  }
}

TEST(Lidar, ScansFromManyThreadsEqualTheSerialScan) {
  // A committed scene may be traced concurrently; results depend only on the rng given.
  auto device = make_embree_device();
  terrain::TerrainMesh t = testing::flat_ground(20.0);
  testing::append(t, testing::box_mesh(Vec3(0.5, 0.5, 0.5)),
                  core::make_pose(Vec3(2, 1, 0.5), 0, 0, 0.4));
  RayScene scene(device, t);
  scene.commit();
  const Lidar lidar(lidar_preset("os0-64"), core::make_pose(Vec3(0, 0, 0.3), 0, 0, 0));
  const Pose X_WR = core::make_pose(Vec3(0, 0, 0.2), 0, 0, 0);
  core::Rng serial_rng(77);
  const auto serial = lidar.scan(scene, X_WR, 0.0, serial_rng);
  std::vector<core::PointCloud> clouds(4);
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k) {
    threads.emplace_back([&, k] {
      core::Rng rng(77);
      clouds[k] = lidar.scan(scene, X_WR, 0.0, rng);
    });
  }
  for (auto& th : threads) th.join();
  for (const auto& c : clouds) {
    ASSERT_EQ(c.points_R.size(), serial.points_R.size());
    for (size_t i = 0; i < c.points_R.size(); ++i) ASSERT_EQ(c.points_R[i], serial.points_R[i]);
  }
}

TEST(ScopedFlushDenormals, SetsFtzDazAndRestoresTheCallersState) {
  const unsigned int before = _mm_getcsr();
  {
    ScopedFlushDenormals guard;
    EXPECT_EQ(_MM_GET_FLUSH_ZERO_MODE(), static_cast<unsigned int>(_MM_FLUSH_ZERO_ON));
    EXPECT_NE(_mm_getcsr() & 0x0040u, 0u);  // DAZ bit
  }
  EXPECT_EQ(_mm_getcsr(), before);
}

TEST(RayScene, TracingUncommittedChangesThrows) {
  auto device = make_embree_device();
  RayScene scene(device, testing::flat_ground(5.0));
  EXPECT_THROW(scene.intersect(Vec3(0, 0, 1), Vec3(0, 0, -1), 10.0), std::logic_error);
  scene.commit();
  const auto hit = scene.intersect(Vec3(0, 0, 1), Vec3(0, 0, -1), 10.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->distance_m, 1.0, 1e-6);
  EXPECT_EQ(hit->kind, BodyKind::kTerrain);
  const int link = scene.add_robot_link(testing::box_mesh(Vec3(0.1, 0.1, 0.1)));
  scene.set_robot_link_pose(link, core::make_pose(Vec3(0, 0, 0.5), 0, 0, 0));
  Lidar lidar(noiseless("vlp16"), Pose::Identity());
  core::Rng rng(1);
  EXPECT_THROW(lidar.scan(scene, Pose::Identity(), 0.0, rng), std::logic_error);
  scene.commit();
  const auto link_hit = scene.intersect(Vec3(0, 0, 1), Vec3(0, 0, -1), 10.0);
  ASSERT_TRUE(link_hit.has_value());
  EXPECT_NEAR(link_hit->distance_m, 0.4, 1e-6);
  EXPECT_EQ(link_hit->kind, BodyKind::kRobotLink);
  EXPECT_EQ(link_hit->body, link);
}

TEST(RayScene, DebrisPiecesAreInstancesThatMove) {
  auto device = make_embree_device();
  terrain::TerrainMesh t = testing::flat_ground(5.0);
  const RayMesh cube = testing::box_mesh(Vec3(0.1, 0.1, 0.1));
  t.loose_pieces.push_back(
      {cube.vertices, cube.triangles, core::make_pose(Vec3(0, 0, 0.1), 0, 0, 0), 2.0});
  RayScene scene(device, t);
  scene.commit();
  ASSERT_EQ(scene.debris_count(), 1);
  auto hit = scene.intersect(Vec3(0, 0, 1), Vec3(0, 0, -1), 10.0);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->kind, BodyKind::kDebris);
  EXPECT_NEAR(hit->distance_m, 0.8, 1e-6);
  scene.set_debris_pose(0, core::make_pose(Vec3(2, 0, 0.1), 0, 0, 0));
  scene.commit();
  hit = scene.intersect(Vec3(0, 0, 1), Vec3(0, 0, -1), 10.0);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->kind, BodyKind::kTerrain);
}

}  // namespace
}  // namespace crawlbench::sensors
