#include "runner/robot_geometry.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace crawlbench::runner {

robot::RobotModel scaled_model(const robot::RobotModel& model, double mass_scale) {
  robot::RobotModel scaled = model;
  for (robot::Link& link : scaled.links) {
    link.mass_kg *= mass_scale;
    link.inertia_L *= mass_scale;
  }
  return scaled;
}

std::vector<core::Vec3> collision_vertices_R(const robot::RobotModel& model,
                                             const std::vector<core::Pose>& X_RL) {
  std::vector<core::Vec3> vertices_R;
  for (size_t i = 0; i < model.links.size(); ++i) {
    for (const robot::CollisionShape& shape : model.links[i].collisions) {
      for (const core::Vec3& p_L : shape.vertices_L) vertices_R.push_back(X_RL[i] * p_L);
    }
  }
  return vertices_R;
}

double start_height(const terrain::HeightOracle& oracle, const robot::RobotModel& model,
                    const std::vector<core::Pose>& X_RL, double x, double y, double yaw) {
  const core::Mat3 R_WR = core::rot_z(yaw);
  double z = -std::numeric_limits<double>::infinity();
  for (const core::Vec3& p_R : collision_vertices_R(model, X_RL)) {
    const core::Vec3 offset_W = R_WR * p_R;
    const double ground = oracle.height_at(x + offset_W.x(), y + offset_W.y());
    if (std::isfinite(ground)) z = std::max(z, ground - offset_W.z());
  }
  if (!std::isfinite(z)) {
    throw core::InputError("the start position (" + std::to_string(x) + ", " + std::to_string(y) +
                           ") is not over the terrain");
  }
  return z + kStartSettleGap_m;
}

double horizontal_reach_m(const robot::RobotModel& model, const std::vector<core::Pose>& X_RL) {
  double reach = 0.0;
  for (const core::Vec3& p_R : collision_vertices_R(model, X_RL)) {
    reach = std::max(reach, p_R.head<2>().norm());
  }
  return reach;
}

batch::Region terrain_footprint(const terrain::HeightOracle& oracle, double reach_m) {
  batch::Region region;
  if (oracle.empty()) return region;
  region.x_min_m = oracle.min_x() + reach_m;
  region.x_max_m = oracle.max_x() - reach_m;
  region.y_min_m = oracle.min_y() + reach_m;
  region.y_max_m = oracle.max_y() - reach_m;
  return region;
}

std::vector<sensors::RayMesh> link_meshes(const robot::RobotModel& model) {
  std::vector<sensors::RayMesh> meshes(model.links.size());
  for (size_t i = 0; i < model.links.size(); ++i) {
    if (static_cast<int>(i) == model.lidar_link) continue;
    for (const robot::CollisionShape& shape : model.links[i].collisions) {
      const uint32_t offset = static_cast<uint32_t>(meshes[i].vertices.size());
      meshes[i].vertices.insert(meshes[i].vertices.end(), shape.vertices_L.begin(),
                                shape.vertices_L.end());
      for (const auto& t : shape.triangles) {
        meshes[i].triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
      }
    }
  }
  return meshes;
}

core::Vec3 flipper_joint_centre_R(const robot::RobotModel& model,
                                  const std::vector<core::Pose>& X_RL) {
  core::Vec3 sum = core::Vec3::Zero();
  int count = 0;
  for (int joint : model.flipper_joints) {
    if (joint < 0) continue;
    sum += X_RL[model.joints[joint].child_link].translation();
    ++count;
  }
  return count > 0 ? core::Vec3(sum / count) : core::Vec3::Zero();
}

core::Vec3 centre_of_mass_W(const robot::RobotModel& model, const std::vector<core::Pose>& X_WL) {
  core::Vec3 sum = core::Vec3::Zero();
  double mass = 0.0;
  for (size_t i = 0; i < model.links.size(); ++i) {
    sum += model.links[i].mass_kg * (X_WL[i] * model.links[i].com_L);
    mass += model.links[i].mass_kg;
  }
  return mass > 0 ? core::Vec3(sum / mass) : core::Vec3(X_WL[model.root_link].translation());
}

}  // namespace crawlbench::runner
