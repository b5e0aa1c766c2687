// Self-occlusion: with the robot's links in the scene, no LiDAR point lies inside the robot,
// and a flipper raised in front of the sensor shadows the ground behind it.
#include <gtest/gtest.h>

#include <array>

#include "box_robot.hpp"
#include "sensors/lidar.hpp"

namespace crawlbench::sensors {
namespace {

using core::Pose;
using core::Vec3;

struct Box {
  Pose X_WB;  // box frame, centred
  Vec3 half;
};

// Whether p_W lies inside the box shrunk (margin > 0) or grown (margin < 0) by |margin|.
bool inside(const Box& b, const Vec3& p_W, double margin) {
  const Vec3 p = b.X_WB.inverse() * p_W;
  return (p.cwiseAbs() - (b.half - Vec3::Constant(margin))).maxCoeff() < 0.0;
}

// Whether the open segment a -> b passes through the box (slab test in the box frame).
bool segment_hits(const Box& box, const Vec3& a_W, const Vec3& b_W) {
  const Vec3 a = box.X_WB.inverse() * a_W, b = box.X_WB.inverse() * b_W;
  const Vec3 d = b - a;
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d(k)) < 1e-15) {
      if (std::abs(a(k)) > box.half(k)) return false;
      continue;
    }
    double ta = (-box.half(k) - a(k)) / d(k), tb = (box.half(k) - a(k)) / d(k);
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return t1 > 1e-6 && t0 < 1.0 - 1e-6;
}

class RobotScene {
 public:
  RobotScene(const Pose& X_WR, const std::array<double, 4>& flipper_rad)
      : scene_(make_embree_device(), testing::flat_ground(20.0)) {
    const int body = scene_.add_robot_link(testing::body_mesh(), X_WR);
    boxes_.push_back(
        {X_WR, Vec3(testing::kBodyHalfLength, testing::kBodyHalfWidth, testing::kBodyHalfHeight)});
    (void)body;
    const Vec3 half(testing::kFlipperLength / 2, testing::kFlipperWidth / 2,
                    testing::kFlipperThickness / 2);
    for (int f = 0; f < 4; ++f) {
      const Pose X_WF = X_WR * testing::flipper_pose_R(f, flipper_rad[f]);
      scene_.add_robot_link(testing::flipper_mesh(), X_WF);
      boxes_.push_back(
          {X_WF * core::make_pose(Vec3(testing::kFlipperLength / 2, 0, 0), 0, 0, 0), half});
    }
    scene_.commit();
  }
  const RayScene& scene() const { return scene_; }
  const std::vector<Box>& boxes() const { return boxes_; }

 private:
  RayScene scene_;
  std::vector<Box> boxes_;
};

LidarConfig noiseless(bool drop_self) {
  LidarConfig c = lidar_preset("os0-64");
  c.range_noise_stddev_m = 0.0;
  c.drop_self_returns = drop_self;
  return c;
}

TEST(SelfOcclusion, NoPointLiesInsideTheRobot) {
  // Tilted on the ground, flippers at assorted angles (some dig into the ground).
  const Pose X_WR = core::make_pose(Vec3(0.3, -0.2, 0.12), 0.08, -0.15, 0.4);
  const RobotScene robot(X_WR, {0.6, -0.4, 1.1, 0.0});
  const Pose X_RL = testing::lidar_mount(0.25);
  for (bool drop_self : {false, true}) {
    Lidar lidar(noiseless(drop_self), X_RL);
    core::Rng rng(3);
    ScanCounts counts;
    const core::PointCloud cloud = lidar.scan(robot.scene(), X_WR, 0.0, rng, &counts);
    EXPECT_GT(counts.self_hits, 1000);  // the robot is seen (and occludes)
    int off_ground = 0;
    for (const Vec3& p_R : cloud.points_R) {
      const Vec3 p_W = X_WR * p_R;
      bool on_a_link = false;
      for (const Box& b : robot.boxes()) {
        ASSERT_FALSE(inside(b, p_W, 1e-3)) << "point inside a link: " << p_W.transpose();
        on_a_link = on_a_link || inside(b, p_W, -1e-3);
      }
      // The terrain is the plane z = 0: any other point is a return from the robot itself,
      // and must lie on a link's surface.
      if (std::abs(p_W.z()) > 1e-3) {
        ++off_ground;
        ASSERT_TRUE(on_a_link) << p_W.transpose();
      }
    }
    if (drop_self) {
      EXPECT_EQ(off_ground, 0);  // the self-filter removes returns from the links
    } else {
      EXPECT_LE(off_ground, counts.self_hits);  // reported on the links' surfaces
      EXPECT_GE(off_ground, counts.self_hits * 99 / 100);
    }
  }
}

TEST(SelfOcclusion, ARaisedFlipperShadowsTheGroundBehindIt) {
  const Pose X_WR = core::make_pose(Vec3(0, 0, testing::kAxleHeight), 0, 0, 0);
  const Pose X_RL = testing::lidar_mount(0.25);
  const Vec3 sensor_W = (X_WR * X_RL).translation();
  Lidar lidar(noiseless(true), X_RL);
  const double raised = core::deg_to_rad(60.0);
  const RobotScene down(X_WR, {0, 0, 0, 0});
  const RobotScene up(X_WR, {raised, 0, 0, 0});  // LF raised in front of the sensor
  const Box& lf_up = up.boxes()[1];
  core::Rng rng(1);
  const core::PointCloud cloud_down = lidar.scan(down.scene(), X_WR, 0.0, rng);
  const core::PointCloud cloud_up = lidar.scan(up.scene(), X_WR, 0.0, rng);
  // Ground points (z = 0) whose line of sight crosses where the raised flipper is.
  auto shadowed = [&](const core::PointCloud& cloud) {
    int n = 0;
    for (const Vec3& p_R : cloud.points_R) {
      const Vec3 p_W = X_WR * p_R;
      if (std::abs(p_W.z()) < 1e-3 && segment_hits(lf_up, sensor_W, p_W)) ++n;
    }
    return n;
  };
  const int seen_when_down = shadowed(cloud_down);
  EXPECT_GT(seen_when_down, 200);    // that ground is visible with the flipper down
  EXPECT_EQ(shadowed(cloud_up), 0);  // and hidden behind the raised flipper
  // The shadow lies on the ground beyond the flipper, ahead and to the left.
  int ahead_left_down = 0, ahead_left_up = 0;
  for (const auto* cloud : {&cloud_down, &cloud_up}) {
    for (const Vec3& p_R : cloud->points_R) {
      const Vec3 p_W = X_WR * p_R;
      if (std::abs(p_W.z()) < 1e-3 && p_W.x() > 0.45 && p_W.x() < 1.2 && p_W.y() > 0.3 &&
          p_W.y() < 0.9) {
        (cloud == &cloud_down ? ahead_left_down : ahead_left_up)++;
      }
    }
  }
  EXPECT_LT(ahead_left_up, ahead_left_down * 3 / 4);
}

}  // namespace
}  // namespace crawlbench::sensors
