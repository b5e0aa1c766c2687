// What the physics trial computes from the robot model alone, on the shipped robot over
// hand-made ground.

#include "runner/robot_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"

namespace crawlbench::runner {
namespace {

robot::RobotModel shipped_robot() {
  return robot::load_robot(std::string(CRAWLBENCH_SOURCE_DIR) + "/assets/crawler/robot.yaml");
}

/// A level square at height z over [-half, half]^2.
terrain::TerrainMesh level_ground(double z, double half) {
  terrain::TerrainMesh mesh;
  mesh.vertices_W = {{-half, -half, z}, {half, -half, z}, {half, half, z}, {-half, half, z}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

double lowest_vertex_z_R(const robot::RobotModel& model, const std::vector<core::Pose>& X_RL) {
  double lowest = INFINITY;
  for (size_t i = 0; i < model.links.size(); ++i) {
    for (const robot::CollisionShape& shape : model.links[i].collisions) {
      for (const core::Vec3& p_L : shape.vertices_L) lowest = std::min(lowest, (X_RL[i] * p_L).z());
    }
  }
  return lowest;
}

TEST(RobotGeometry, TheStartHeightPutsTheLowestVertexTheSettleGapAboveTheGround) {
  const robot::RobotModel model = shipped_robot();
  const std::vector<core::Pose> X_RL =
      model.link_poses_root(std::vector<double>(model.joints.size()));
  const terrain::TerrainMesh ground = level_ground(0.3, 5.0);
  const terrain::HeightOracle oracle(ground);
  for (double yaw : {0.0, 0.7}) {
    const double z = start_height(oracle, model, X_RL, 0.5, -0.2, yaw);
    EXPECT_NEAR(z + lowest_vertex_z_R(model, X_RL), 0.3 + kStartSettleGap_m, 1e-12) << yaw;
  }
  EXPECT_THROW(start_height(oracle, model, X_RL, 50.0, 0.0, 0.0), core::InputError)
      << "no vertex over the terrain";
}

TEST(RobotGeometry, TheTerrainFootprintKeepsTheWholeRobotOverTheGround) {
  const robot::RobotModel model = shipped_robot();
  const std::vector<core::Pose> X_RL =
      model.link_poses_root(std::vector<double>(model.joints.size()));
  const double reach = horizontal_reach_m(model, X_RL);
  // The crawler with its flippers level: at least half its length with flippers, and within
  // its half-diagonal (body half length plus a flipper, body half width plus a flipper).
  const auto& k = model.config.kinematics;
  EXPECT_GT(reach, k.l_b_m / 2 + k.l_f_m - 0.01);
  EXPECT_LT(reach, std::hypot(k.l_b_m / 2 + k.l_f_m + k.r_p_m, k.w_b_m / 2 + k.w_f_m) + 0.01);

  const terrain::HeightOracle ground(level_ground(0.2, 3.0));
  EXPECT_NEAR(ground.min_x(), -3.0, 1e-8);
  EXPECT_NEAR(ground.max_y(), 3.0, 1e-8);
  const batch::Region region = terrain_footprint(ground, reach);
  EXPECT_DOUBLE_EQ(*region.x_min_m, ground.min_x() + reach);
  EXPECT_DOUBLE_EQ(*region.x_max_m, ground.max_x() - reach);
  EXPECT_DOUBLE_EQ(*region.y_min_m, ground.min_y() + reach);
  EXPECT_DOUBLE_EQ(*region.y_max_m, ground.max_y() - reach);
  EXPECT_FALSE(region.z_min_m || region.z_max_m);
  // Every vertex of a robot whose origin is at the footprint's corner, at any heading, is over
  // the ground.
  const std::vector<core::Vec3> vertices_R = collision_vertices_R(model, X_RL);
  for (double yaw = 0; yaw < 6.3; yaw += 0.1) {
    const core::Pose X_WR =
        core::make_pose(core::Vec3(*region.x_max_m, *region.y_min_m, 0.3), 0, 0, yaw);
    for (const core::Vec3& p_R : vertices_R) {
      const core::Vec3 p_W = X_WR * p_R;
      EXPECT_LE(std::abs(p_W.x()), 3.0 + 1e-9);
      EXPECT_LE(std::abs(p_W.y()), 3.0 + 1e-9);
    }
  }
  EXPECT_FALSE(terrain_footprint(terrain::HeightOracle(terrain::TerrainMesh{}), reach).bounded());
}

TEST(RobotGeometry, CentreOfMassAndMapOriginFollowTheModel) {
  const robot::RobotModel model = shipped_robot();
  const std::vector<core::Pose> X_RL =
      model.link_poses_root(std::vector<double>(model.joints.size()));
  // The map origin (Eq. 24) lies between the four flipper joints: on the symmetry plane y = 0.
  EXPECT_NEAR(flipper_joint_centre_R(model, X_RL).y(), 0.0, 1e-9);
  // Scaling every mass leaves the centre of mass where it was.
  const core::Vec3 com = centre_of_mass_W(model, X_RL);
  EXPECT_LT((centre_of_mass_W(scaled_model(model, 1.3), X_RL) - com).norm(), 1e-12);
  double mass = 0.0, scaled_mass = 0.0;
  for (const robot::Link& link : model.links) mass += link.mass_kg;
  for (const robot::Link& link : scaled_model(model, 1.3).links) scaled_mass += link.mass_kg;
  EXPECT_NEAR(scaled_mass, 1.3 * mass, 1e-9);
}

TEST(RobotGeometry, TheRayMeshesLeaveOutTheLidarHousing) {
  const robot::RobotModel model = shipped_robot();
  const std::vector<sensors::RayMesh> meshes = link_meshes(model);
  ASSERT_EQ(meshes.size(), model.links.size());
  ASSERT_GE(model.lidar_link, 0);
  EXPECT_TRUE(meshes[model.lidar_link].triangles.empty());
  EXPECT_FALSE(meshes[model.root_link].triangles.empty());
}

}  // namespace
}  // namespace crawlbench::runner
