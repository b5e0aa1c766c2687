#include "sensors/map_source.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "sensors/catalog.hpp"
#include "test_scenes.hpp"

namespace crawlbench::sensors {
namespace {

using core::Pose;
using core::Vec3;

Lidar noiseless_lidar() {
  LidarConfig c = lidar_preset("os0-64");
  c.range_noise_stddev_m = 0.0;
  return Lidar(c, core::make_pose(Vec3(0.0, 0.0, 0.3), 0, 0, 0));
}

TEST(OracleMapSource, ExactHeightsOnAYawAlignedGridInR) {
  auto height = [](double x, double y) { return 0.1 * x - 0.05 * y + 0.3; };
  OracleConfig config;
  config.half_length_x_m = 0.8;
  config.half_width_y_m = 0.4;
  config.resolution_m = 0.04;
  OracleMapSource oracle(config, height);
  const Pose X_WR = core::make_pose(Vec3(2.0, -1.0, 0.5), 0.05, -0.1, 0.7);
  core::Rng rng(1);
  const core::PointCloud cloud = oracle.update({3.0, X_WR, nullptr}, rng);
  EXPECT_EQ(cloud.points_R.size(), 41u * 21u);
  EXPECT_DOUBLE_EQ(cloud.stamp_s, 3.0);
  for (const Vec3& p_R : cloud.points_R) {
    const Vec3 p_W = X_WR * p_R;
    ASSERT_NEAR(p_W.z(), height(p_W.x(), p_W.y()), 1e-9);
    // In the yaw-only frame the grid spans ±0.8 × ±0.4.
    const Vec3 p_B = core::rot_z(-0.7) * (p_W - X_WR.translation());
    ASSERT_LE(std::abs(p_B.x()), 0.8 + 1e-9);
    ASSERT_LE(std::abs(p_B.y()), 0.4 + 1e-9);
  }
}

TEST(OracleMapSource, SkipsWhereThereIsNoTerrain) {
  OracleMapSource oracle(OracleConfig{}, [](double x, double) {
    return x > 0.0 ? 0.0 : std::numeric_limits<double>::quiet_NaN();
  });
  core::Rng rng(1);
  const auto cloud = oracle.update({0.0, Pose::Identity(), nullptr}, rng);
  for (const Vec3& p : cloud.points_R) EXPECT_GT(p.x(), 0.0);
  EXPECT_GT(cloud.points_R.size(), 0u);
}

TEST(LidarMapSource, DeliversANewScanEveryPeriodAndRepeatsTheLastBetween) {
  auto device = make_embree_device();
  RayScene scene(device, testing::flat_ground(20.0));
  scene.commit();
  LidarMapSource source(noiseless_lidar());
  core::Rng rng(1);
  std::vector<double> stamps;
  for (int tick = 0; tick < 6; ++tick) {  // 20 Hz ticks, 10 Hz LiDAR
    const double t = 0.05 * tick;
    const Pose X_WR = core::make_pose(Vec3(0.2 * t, 0, 0.1), 0, 0, 0);
    const auto cloud = source.update({t, X_WR, &scene}, rng);
    stamps.push_back(cloud.stamp_s);
    for (const Vec3& p : cloud.points_R) ASSERT_NEAR(p.z(), -0.1, 1e-3);
  }
  EXPECT_NEAR(stamps[0], 0.0, 1e-12);
  EXPECT_NEAR(stamps[1], 0.0, 1e-12);
  EXPECT_NEAR(stamps[2], 0.1, 1e-12);
  EXPECT_NEAR(stamps[3], 0.1, 1e-12);
  EXPECT_NEAR(stamps[4], 0.2, 1e-12);
}

// A post on flat ground: something whose position shows misregistration.
terrain::TerrainMesh ground_with_post() {
  terrain::TerrainMesh t = testing::flat_ground(20.0);
  testing::append(t, testing::box_mesh(Vec3(0.05, 0.05, 0.5)),
                  core::make_pose(Vec3(1.5, 0.6, 0.5), 0, 0, 0));
  return t;
}

TEST(AccumulatedLidarMapSource, FusesScansOfTheHorizonInTheCurrentRobotFrame) {
  auto device = make_embree_device();
  RayScene scene(device, ground_with_post());
  scene.commit();
  AccumulationConfig config;
  config.horizon_s = 1.0;
  config.crop_radius_m = 100.0;
  config.voxel_size_m = 0.0;  // every point of every scan
  AccumulatedLidarMapSource source(noiseless_lidar(), config);
  core::Rng rng(1);
  core::PointCloud cloud;
  Pose X_WR;
  size_t single_scan = 0;
  for (int tick = 0; tick <= 40; ++tick) {  // 2 s at 20 Hz, turning while driving
    const double t = 0.05 * tick;
    X_WR = core::make_pose(Vec3(0.2 * t, 0.05 * t, 0.1), 0.0, 0.0, 0.1 * t);
    cloud = source.update({t, X_WR, &scene}, rng);
    if (tick == 0) single_scan = cloud.points_R.size();
  }
  // Horizon 1 s at 10 Hz: the scans ending in [1, 2] s.
  EXPECT_EQ(source.scan_count(), 11u);
  EXPECT_GT(cloud.points_R.size(), 10 * single_scan);
  // Without drift every point lands where it belongs in W.
  int on_post = 0;
  for (const Vec3& p_R : cloud.points_R) {
    const Vec3 p_W = X_WR * p_R;
    const double from_post =
        (p_W.head<2>() - Vec3(1.5, 0.6, 0).head<2>()).lpNorm<Eigen::Infinity>();
    if (p_W.z() > 1e-3) {
      ++on_post;
      ASSERT_LT(from_post, 0.05 + 1e-3);
    } else {
      ASSERT_NEAR(p_W.z(), 0.0, 1e-3);
    }
  }
  EXPECT_GT(on_post, 100);
  EXPECT_TRUE(source.X_OR().isApprox(X_WR, 1e-9));
}

TEST(AccumulatedLidarMapSource, VoxelsKeepTheNewestPointOfEachAndExpire) {
  auto device = make_embree_device();
  RayScene scene(device, ground_with_post());
  scene.commit();
  AccumulationConfig dense, voxels;
  dense.horizon_s = voxels.horizon_s = 1.0;
  dense.voxel_size_m = 0.0;
  voxels.voxel_size_m = 0.02;
  AccumulatedLidarMapSource all(noiseless_lidar(), dense), fused(noiseless_lidar(), voxels);
  core::Rng rng_a(1), rng_b(1);
  core::PointCloud cloud_all, cloud_fused;
  Pose X_WR;
  for (int tick = 0; tick <= 40; ++tick) {
    const double t = 0.05 * tick;
    X_WR = core::make_pose(Vec3(0.2 * t, 0.05 * t, 0.1), 0.0, 0.0, 0.1 * t);
    cloud_all = all.update({t, X_WR, &scene}, rng_a);
    cloud_fused = fused.update({t, X_WR, &scene}, rng_b);
  }
  EXPECT_LT(cloud_fused.points_R.size() * 5, cloud_all.points_R.size());
  EXPECT_GT(cloud_fused.points_R.size(), 5000u);
  for (size_t i = 0; i < cloud_fused.points_R.size(); ++i) {
    const Vec3 p_W = X_WR * cloud_fused.points_R[i];
    const double from_post =
        (p_W.head<2>() - Vec3(1.5, 0.6, 0).head<2>()).lpNorm<Eigen::Infinity>();
    if (p_W.z() > 1e-3) {
      ASSERT_LT(from_post, 0.05 + 1e-3);
    } else {
      ASSERT_NEAR(p_W.z(), 0.0, 1e-3);
    }
    // Nothing older than the horizon (1 s before t = 2 s): times count from the oldest point.
    ASSERT_LE(cloud_fused.time_s[i], 1.0 + 1e-9);
  }
}

TEST(VoxelTable, NewestPointWinsGrowsAndExpires) {
  VoxelTable table;
  const uint64_t kSet = uint64_t{1} << 63;
  table.insert(kSet | 5, Vec3(1, 0, 0), 1.0);
  table.insert(kSet | 5, Vec3(2, 0, 0), 2.0);
  EXPECT_EQ(table.size(), 1u);
  for (uint64_t k = 0; k < 100000; ++k) table.insert(kSet | (1000 + k), Vec3(0, 0, k), 3.0 + k);
  EXPECT_EQ(table.size(), 100001u);
  table.expire(3.0 + 50000);
  EXPECT_EQ(table.size(), 50000u);
  for (const auto& voxel : table.entries()) {
    ASSERT_GE(voxel.time_s, 3.0 + 50000);
    ASSERT_EQ(voxel.p_O.z(), voxel.time_s - 3.0);  // each key kept its own point
    ASSERT_EQ(voxel.key, kSet | static_cast<uint64_t>(1000 + voxel.p_O.z()));
  }
  table.insert(kSet | 5, Vec3(3, 0, 0), 1e9);  // re-inserting after expiry still finds room
  EXPECT_EQ(table.size(), 50001u);
}

TEST(VoxelTable, AgreesWithAMapOverInsertsAndExpiriesThatCollide) {
  // Keys drawn from a small range so probe chains are long and expiries cut into them: every
  // key must stay findable after the backward-shift deletions and the moves that fill holes.
  VoxelTable table;
  std::map<uint64_t, std::pair<double, double>> reference;  // key -> (x, time)
  core::Rng rng(7);
  const uint64_t kSet = uint64_t{1} << 63;
  double t = 0.0;
  for (int round = 0; round < 60; ++round) {
    for (int i = 0; i < 3000; ++i) {
      const uint64_t key = kSet | static_cast<uint64_t>(rng.uniform(0.0, 40000.0));
      const double x = rng.uniform(-1.0, 1.0);
      table.insert(key, Vec3(x, 0, 0), t);
      reference[key] = {x, t};
      t += 1e-3;
    }
    const double expiry = t - rng.uniform(0.5, 6.0);
    table.expire(expiry);
    for (auto it = reference.begin(); it != reference.end();) {
      it = it->second.second < expiry ? reference.erase(it) : std::next(it);
    }
    ASSERT_EQ(table.size(), reference.size()) << "round " << round;
    for (const auto& voxel : table.entries()) {
      const auto it = reference.find(voxel.key);
      ASSERT_NE(it, reference.end()) << "round " << round;
      ASSERT_EQ(voxel.p_O.x(), it->second.first);
      ASSERT_EQ(voxel.time_s, it->second.second);
    }
    // Re-inserting each live key overwrites it rather than adding a second entry.
    const size_t before = table.size();
    for (const auto& [key, value] : reference) table.insert(key, Vec3(value.first, 0, 0), t);
    ASSERT_EQ(table.size(), before) << "round " << round;
    for (auto& [key, value] : reference) value.second = t;
  }
}

TEST(AccumulatedLidarMapSource, CropsToItsRadius) {
  auto device = make_embree_device();
  RayScene scene(device, ground_with_post());
  scene.commit();
  AccumulationConfig config;
  config.crop_radius_m = 1.0;
  AccumulatedLidarMapSource source(noiseless_lidar(), config);
  core::Rng rng(1);
  core::PointCloud cloud;
  for (int tick = 0; tick <= 10; ++tick) {
    const double t = 0.05 * tick;
    cloud = source.update({t, core::make_pose(Vec3(0.2 * t, 0, 0.1), 0, 0, 0), &scene}, rng);
  }
  ASSERT_GT(cloud.points_R.size(), 1000u);
  for (const Vec3& p : cloud.points_R) ASSERT_LE(p.head<2>().norm(), 1.0);
}

TEST(AccumulatedLidarMapSource, DriftMisregistersOldScans) {
  auto device = make_embree_device();
  RayScene scene(device, ground_with_post());
  scene.commit();
  AccumulationConfig config;
  config.horizon_s = 2.0;
  config.drift.yaw_bias_rad_per_m = core::deg_to_rad(10.0);
  config.drift.scale_error = 0.1;
  AccumulatedLidarMapSource source(noiseless_lidar(), config);
  core::Rng rng(1);
  core::PointCloud cloud;
  Pose X_WR;
  for (int tick = 0; tick <= 40; ++tick) {
    const double t = 0.05 * tick;
    X_WR = core::make_pose(Vec3(0.2 * t, 0, 0.1), 0, 0, 0);
    cloud = source.update({t, X_WR, &scene}, rng);
  }
  // 0.4 m travelled: odometry reads 0.44 m and a 4° yaw.
  const Vec3 p_odom = source.X_OR().translation();
  EXPECT_NEAR(p_odom.head<2>().norm(), 0.44, 0.005);
  EXPECT_NEAR(core::rpy_from_rotation(source.X_OR().linear()).yaw, core::deg_to_rad(4.0), 1e-3);
  // The post seen 2 s ago now appears elsewhere: its points spread over more than its width.
  double min_y = 1e9, max_y = -1e9;
  for (const Vec3& p_R : cloud.points_R) {
    const Vec3 p_W = X_WR * p_R;
    if (p_W.z() > 0.2) {
      min_y = std::min(min_y, p_W.y());
      max_y = std::max(max_y, p_W.y());
    }
  }
  EXPECT_GT(max_y - min_y, 0.15);
}

TEST(MapSource, EverySourceYieldsAPointCloudInR) {
  auto device = make_embree_device();
  RayScene scene(device, testing::flat_ground(20.0));
  scene.commit();
  const Lidar lidar = noiseless_lidar();
  for (const std::string& name : map_source_names()) {
    const MapSourceConfig config = core::read_config_string(
        "kind: map_source\ntype: " + name + "\n", "map.yaml", read_map_source_config);
    std::unique_ptr<MapSource> source =
        make_map_source(config, lidar, [](double, double) { return 0.0; });
    EXPECT_EQ(map_source_name(source->type()), name);
    core::Rng rng(1);
    const Pose X_WR = core::make_pose(Vec3(0, 0, 0.1), 0, 0, 0);
    const core::PointCloud cloud = source->update({0.0, X_WR, &scene}, rng);
    ASSERT_GT(cloud.points_R.size(), 1000u) << name;
    EXPECT_EQ(cloud.time_s.size(), cloud.points_R.size()) << name;
    for (const Vec3& p : cloud.points_R) ASSERT_NEAR(p.z(), -0.1, 1e-3) << name;
  }
}

TEST(MapSourceConfig, ReadsAndRejects) {
  const MapSourceConfig c = core::read_config_string(R"(
type: lidar_accumulated
accumulation:
  horizon_s: 3
  drift: {scale_error: 0.02, yaw_bias_deg_per_m: 1.0}
)",
                                                     "map.yaml", read_map_source_config);
  EXPECT_EQ(c.type, MapSourceType::kLidarAccumulated);
  EXPECT_DOUBLE_EQ(c.accumulation.horizon_s, 3.0);
  EXPECT_NEAR(c.accumulation.drift.yaw_bias_rad_per_m, core::deg_to_rad(1.0), 1e-15);
  EXPECT_THROW(
      core::read_config_string("type: lidar_accumulate\n", "m.yaml", read_map_source_config),
      core::ConfigError);
  EXPECT_THROW(
      core::read_config_string("accumulation: {horizon_s: 0}\n", "m.yaml", read_map_source_config),
      core::ConfigError);
  const std::filesystem::path dir =
      std::filesystem::path(CRAWLBENCH_SOURCE_DIR) / "configs/sensors";
  for (const char* file : {"map_oracle.yaml", "map_lidar.yaml", "map_lidar_accumulated.yaml",
                           "map_lidar_accumulated_drift.yaml"}) {
    EXPECT_NO_THROW(core::read_config_file(dir / file, read_map_source_config)) << file;
  }
}

TEST(Catalog, ListsPresetsMapSourcesAndImu) {
  const core::Catalog c = catalog();
  auto has = [&](const std::string& category, const std::string& name) {
    for (const auto& e : c) {
      if (e.category == category && e.name == name) return true;
    }
    return false;
  };
  for (const std::string& p : lidar_preset_names()) EXPECT_TRUE(has("sensor", p)) << p;
  for (const std::string& m : map_source_names()) EXPECT_TRUE(has("map source", m)) << m;
  EXPECT_TRUE(has("sensor", "imu"));
}

}  // namespace
}  // namespace crawlbench::sensors
