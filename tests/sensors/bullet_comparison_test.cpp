// Embree against Bullet's btCollisionWorld::rayTest on the same scene and pattern: the same
// hits, and distances within 1 mm for at least 99.9 % of the rays.
//
// The outliers (4 of 65 536 os0-64 rays here) are rays that graze an edge of the robot's body:
// Bullet's btTriangleRaycastCallback accepts a hit slightly outside a triangle (its edge test
// allows cp·n >= -1e-4·|n|², i.e. 1e-4 of the triangle's height over that edge: 30 µm for the
// body's top face), so it reports the top face 0.03 mm beyond its edge, while Embree's watertight
// test passes the edge and hits what lies behind (a flipper). Embree is the one that is right; the
// test prints where Bullet's hit is.
#include <gtest/gtest.h>

#include <cstdio>

#include "bullet_scene.hpp"
#include "sensors/lidar.hpp"

namespace crawlbench::sensors {
namespace {

using core::Pose;
using core::Vec3;

struct Agreement {
  int rays = 0;
  int hit_mismatch = 0;  // one saw something, the other did not
  int far = 0;           // both hit, distances differ by more than 1 mm
  double worst_m = 0.0;  // largest difference among the agreeing hits
};

// Compares the Lidar's packet tracer (its cloud), Embree single rays and Bullet for one scan.
Agreement compare(const std::string& preset, const Pose& X_WR, const Pose& X_RL) {
  const auto terrain = testing::test_terrain(5);
  const auto robot = testing::test_robot(X_WR, {0.9, -0.3, 0.2, 0.0});
  const testing::BulletScene bullet(terrain, robot);
  const auto scene = testing::embree_scene(make_embree_device(), terrain, robot);

  LidarConfig config = lidar_preset(preset);
  config.range_noise_stddev_m = 0.0;
  config.min_range_m = 0.0;
  config.max_range_m = 20.0;
  config.drop_self_returns = false;
  const Lidar lidar(config, X_RL);
  core::Rng rng(1);
  const core::PointCloud cloud = lidar.scan(*scene, X_WR, 0.0, rng);
  std::vector<Vec3> dirs_L;
  std::vector<double> times;
  lidar.pattern(0.0, dirs_L, times);

  const Pose X_WL = X_WR * X_RL;
  Agreement a;
  size_t next = 0;  // the cloud holds the hits in ray order
  for (size_t i = 0; i < dirs_L.size(); ++i) {
    ++a.rays;
    double packet = -1.0;
    if (next < cloud.points_R.size()) {
      const Vec3 p_L = X_RL.inverse() * cloud.points_R[next];
      if (p_L.normalized().cross(dirs_L[i]).norm() < 1e-5) {
        packet = p_L.norm();
        ++next;
      }
    }
    const Vec3 d_W = X_WL.linear() * dirs_L[i];
    const auto single = scene->intersect(X_WL.translation(), d_W, config.max_range_m);
    const double b = bullet.ray(X_WL.translation(), d_W, config.max_range_m);
    // The two Embree paths must agree exactly (same triangles, same float test).
    EXPECT_EQ(single.has_value(), packet >= 0.0) << "ray " << i;
    if (single && packet >= 0.0) {
      EXPECT_NEAR(single->distance_m, packet, 1e-5);
    }
    if ((b >= 0.0) != (packet >= 0.0)) {
      ++a.hit_mismatch;
    } else if (b >= 0.0) {
      const double diff = std::abs(b - packet);
      if (diff > 1e-3) {
        ++a.far;
        // Where Bullet's hit lies in R, to explain the outlier in the note.
        const Vec3 p_R = X_RL * (dirs_L[i] * b);
        std::printf("  outlier ray %zu: Embree %.4f m, Bullet %.4f m at (%.5f, %.5f, %.5f) in R\n",
                    i, packet, b, p_R.x(), p_R.y(), p_R.z());
      } else {
        a.worst_m = std::max(a.worst_m, diff);
      }
    }
  }
  EXPECT_EQ(next, cloud.points_R.size());
  return a;
}

void expect_agreement(const std::string& preset, const Agreement& a) {
  std::printf(
      "%-7s rays %d, hit/miss disagreements %d, distances > 1 mm %d, agreeing %.4f %%, "
      "worst agreeing difference %.2e m\n",
      preset.c_str(), a.rays, a.hit_mismatch, a.far,
      100.0 * (a.rays - a.hit_mismatch - a.far) / a.rays, a.worst_m);
  EXPECT_GE(a.rays - a.hit_mismatch - a.far, 0.999 * a.rays) << preset;
}

TEST(EmbreeVsBullet, SameHitsAndDistancesOnARubbleSceneWithTheRobot) {
  const Pose X_WR = core::make_pose(Vec3(0.2, 0.1, 0.1), 0.05, -0.1, 0.3);
  const Pose X_RL = testing::lidar_mount(0.25);
  for (const char* preset : {"os0-64", "mid360"}) {
    expect_agreement(preset, compare(preset, X_WR, X_RL));
  }
}

}  // namespace
}  // namespace crawlbench::sensors
