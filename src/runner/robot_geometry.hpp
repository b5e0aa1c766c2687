#pragma once
/// What the physics trial computes from the robot model alone: where it starts above the
/// terrain, how far it reaches and so where on the terrain its origin can go, its links as
/// ray-scene meshes, the controller's map origin, its centre of mass, and a payload-scaled copy.

#include <vector>

#include "batch/metrics.hpp"
#include "core/frames.hpp"
#include "robot/robot_model.hpp"
#include "sensors/ray_scene.hpp"
#include "terrain/height_oracle.hpp"

namespace crawlbench::runner {

/// A copy of `model` with every mass and inertia scaled (a heavier or lighter payload).
robot::RobotModel scaled_model(const robot::RobotModel& model, double mass_scale);

/// The gap left under the lowest vertex at the start, m: the robot settles without a drop.
inline constexpr double kStartSettleGap_m = 0.004;

/// Every vertex of every collision shape in R, with the links at `X_RL` (link by link, as
/// RobotModel::links and each link's collisions list them).
std::vector<core::Vec3> collision_vertices_R(const robot::RobotModel& model,
                                             const std::vector<core::Pose>& X_RL);

/// Height of the robot's origin for a start pose at (x, y, yaw) with the links at `X_RL`: the
/// lowest height at which no vertex of any collision shape is below the terrain under it, plus
/// kStartSettleGap_m. Taking every vertex (flipper tips included) means a start next to an
/// obstacle puts the robot on it, never inside it. Throws core::InputError when no vertex is
/// over the terrain.
double start_height(const terrain::HeightOracle& oracle, const robot::RobotModel& model,
                    const std::vector<core::Pose>& X_RL, double x, double y, double yaw);

/// The largest horizontal distance from R's origin to a vertex of a collision shape with the
/// links at `X_RL`, m: how far the robot reaches around its origin at any heading.
double horizontal_reach_m(const robot::RobotModel& model, const std::vector<core::Pose>& X_RL);

/// The x-y region in which an origin keeps a robot of horizontal reach `reach_m` over the
/// terrain: the x-y bounds of the oracle's surface (the static mesh; loose pieces are not
/// ground) shrunk by `reach_m` on each side. A terrain without surface gives an unbounded region.
batch::Region terrain_footprint(const terrain::HeightOracle& oracle, double reach_m);

/// The robot's links as meshes for the ray scene (in link frames), so the robot occludes itself.
/// The LiDAR's own housing is left out (empty mesh): the sensor sits inside it.
std::vector<sensors::RayMesh> link_meshes(const robot::RobotModel& model);

/// The centre of the four flipper joint axes in R (the controller's map origin, Eq. 24).
core::Vec3 flipper_joint_centre_R(const robot::RobotModel& model,
                                  const std::vector<core::Pose>& X_RL);

/// Centre of mass of the whole robot in W (the root link's origin for a robot without mass).
core::Vec3 centre_of_mass_W(const robot::RobotModel& model, const std::vector<core::Pose>& X_WL);

}  // namespace crawlbench::runner
