#pragma once
/// The ray-tracing scene of one world (Embree): the terrain as a static mesh, the robot's links
/// and loose debris as instances whose poses are updated before each scan, so the robot
/// occludes itself. All positions are in the world frame W.
///
/// Threading: a committed scene may be traced from many threads at once; set_*_pose() and
/// commit() must never run while any thread traces it (the world updates poses, commits, then
/// scans, on its own thread). Tracing a scene with uncommitted changes throws.

#include <embree3/rtcore.h>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "core/frames.hpp"
#include "sensors/embree_device.hpp"
#include "terrain/terrain_mesh.hpp"

namespace crawlbench::sensors {

/// A triangle mesh in a body's own frame (a robot link L, a debris piece P): plain data, so
/// this layer does not depend on the simulation layer that produces it.
/// One Embree ray from origin_W along dir_W (not normalised here) over [tnear, tfar], every
/// field set and no hit yet: what rtcIntersect1 / rtcOccluded1 expect.
RTCRayHit make_ray_hit(const core::Vec3& origin_W, const core::Vec3& dir_W, float tnear,
                       float tfar);

struct RayMesh {
  std::vector<core::Vec3> vertices;                ///< (n_vertices), metres, body frame
  std::vector<std::array<uint32_t, 3>> triangles;  ///< (n_triangles), indices into vertices
};

/// What a ray hit.
enum class BodyKind { kTerrain, kRobotLink, kDebris };

/// The closest hit of one ray.
struct RayHit {
  double distance_m = 0.0;  ///< along the (unit) ray direction, metres
  BodyKind kind = BodyKind::kTerrain;
  int body = 0;  ///< index of the robot link or debris piece; 0 for the terrain
};

class RayScene {
 public:
  /// Builds the terrain's BVH (once) and one instance per loose piece at its initial pose.
  /// Throws std::invalid_argument for a triangle index out of range.
  RayScene(std::shared_ptr<const EmbreeDevice> device, const terrain::TerrainMesh& terrain);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  /// Adds a robot link with its mesh in the link frame L; returns its index (0, 1, ... in the
  /// order added). Its pose X_WL is set with set_robot_link_pose(). Leave out the LiDAR's own
  /// housing: a sensor inside a closed mesh sees only that mesh.
  int add_robot_link(const RayMesh& mesh_L, const core::Pose& X_WL = core::Pose::Identity());
  int robot_link_count() const { return static_cast<int>(links_.size()); }
  int debris_count() const { return static_cast<int>(debris_.size()); }

  void set_robot_link_pose(int link, const core::Pose& X_WL);
  /// One pose per link, in the order the links were added.
  void set_robot_link_poses(std::span<const core::Pose> X_WL);
  void set_debris_pose(int piece, const core::Pose& X_WP);

  /// Rebuilds the top level after pose changes (microseconds: it holds only instances).
  void commit();
  bool committed() const { return !dirty_; }

  /// Throws std::logic_error if there are uncommitted changes: tracing them is undefined.
  void require_committed() const;

  /// The closest hit along a ray from origin_W in direction dir_W (normalised here), up to
  /// max_distance_m; std::nullopt for no hit.
  std::optional<RayHit> intersect(const core::Vec3& origin_W, const core::Vec3& dir_W,
                                  double max_distance_m) const;

  /// Which body an Embree hit belongs to (instance id of the hit).
  BodyKind kind_of_instance(unsigned int inst_id) const { return instances_[inst_id].kind; }
  int body_of_instance(unsigned int inst_id) const { return instances_[inst_id].body; }

  /// The Embree top-level scene, for tracers (Lidar) and benchmarks.
  RTCScene handle() const { return top_; }

 private:
  struct Instance {
    BodyKind kind;
    int body;
    RTCGeometry geometry;  // the instance in top_
    RTCScene child;        // the instanced scene, owned
  };

  unsigned int add_instance(BodyKind kind, int body, RTCScene child, const core::Pose& X_WB);
  RTCScene build_mesh_scene(std::span<const core::Vec3> vertices,
                            std::span<const std::array<uint32_t, 3>> triangles,
                            RTCBuildQuality quality);
  void set_instance_pose(unsigned int inst_id, const core::Pose& X_WB);

  std::shared_ptr<const EmbreeDevice> device_;
  RTCScene top_ = nullptr;
  std::vector<Instance> instances_;   // indexed by instance geometry id in top_
  std::vector<unsigned int> links_;   // link index -> instance id
  std::vector<unsigned int> debris_;  // piece index -> instance id
  bool dirty_ = true;
};

}  // namespace crawlbench::sensors
