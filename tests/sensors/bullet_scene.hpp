#pragma once
// The same scene in Embree (RayScene) and in a Bullet btCollisionWorld, for comparing rays.
// Test and benchmark code only: the sensors library itself never uses Bullet.

#include <btBulletCollisionCommon.h>

#include <memory>
#include <vector>

#include "box_robot.hpp"
#include "core/rng.hpp"
#include "sensors/ray_scene.hpp"

namespace crawlbench::sensors::testing {

inline btVector3 bt(const core::Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }

inline btTransform bt(const core::Pose& X) {
  const core::Mat3& R = X.linear();
  btMatrix3x3 basis(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                    R(2, 2));
  return btTransform(basis, bt(core::Vec3(X.translation())));
}

/// A terrain worth tracing: a gridded floor, stairs, a ramp and rotated rubble blocks.
inline terrain::TerrainMesh test_terrain(uint64_t seed) {
  terrain::TerrainMesh t = flat_ground(15.0, 0.0, 30);
  for (int s = 0; s < 5; ++s) {  // stairs: 0.2 m risers, 0.3 m treads, starting 1.5 m ahead
    const double h = 0.2 * (s + 1);
    append(t, box_mesh(core::Vec3(0.15, 1.0, h / 2)),
           core::make_pose(core::Vec3(1.65 + 0.3 * s, 0.0, h / 2), 0, 0, 0));
  }
  append(t, box_mesh(core::Vec3(1.0, 0.6, 0.02)),  // a 15° ramp to the left
         core::make_pose(core::Vec3(0.0, 2.0, 0.2), 0.0, -0.26, 0.0));
  core::Rng rng(seed);
  for (int i = 0; i < 40; ++i) {  // rubble all around
    const double r = rng.uniform(1.0, 4.0), a = rng.uniform(-3.1, 3.1);
    const core::Vec3 half(rng.uniform(0.05, 0.3), rng.uniform(0.05, 0.3), rng.uniform(0.03, 0.2));
    append(t, box_mesh(half),
           core::make_pose(core::Vec3(r * std::cos(a), r * std::sin(a), half.z() * 0.7),
                           rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-3, 3)));
  }
  const RayMesh cube = box_mesh(core::Vec3(0.15, 0.15, 0.15));
  t.loose_pieces.push_back({cube.vertices, cube.triangles,
                            core::make_pose(core::Vec3(-1.0, -0.8, 0.15), 0, 0, 0.3), 3.0});
  t.description = "floor, stairs, ramp, rubble and a loose cube";
  return t;
}

/// The robot's links (body and four flippers) as meshes in their frames, and their poses in W.
struct TestRobot {
  std::vector<RayMesh> meshes;
  std::vector<core::Pose> X_WL;
};

inline TestRobot test_robot(const core::Pose& X_WR, const std::array<double, 4>& flippers) {
  TestRobot r;
  r.meshes.push_back(body_mesh());
  r.X_WL.push_back(X_WR);
  for (int f = 0; f < 4; ++f) {
    r.meshes.push_back(flipper_mesh());
    r.X_WL.push_back(X_WR * flipper_pose_R(f, flippers[f]));
  }
  return r;
}

/// A Bullet collision world holding the terrain, its loose pieces and the robot's links, each
/// as a btBvhTriangleMeshShape of the very same triangles.
class BulletScene {
 public:
  BulletScene(const terrain::TerrainMesh& terrain, const TestRobot& robot)
      : dispatcher_(&configuration_), world_(&dispatcher_, &broadphase_, &configuration_) {
    add(terrain.vertices_W, terrain.triangles, core::Pose::Identity());
    for (const auto& piece : terrain.loose_pieces) {
      add(piece.vertices_P, piece.triangles, piece.X_WP);
    }
    for (size_t i = 0; i < robot.meshes.size(); ++i) {
      add(robot.meshes[i].vertices, robot.meshes[i].triangles, robot.X_WL[i]);
    }
    world_.updateAabbs();
  }
  ~BulletScene() {
    for (auto& o : objects_) world_.removeCollisionObject(o.get());
  }

  /// Distance to the closest hit from `from` along unit `dir` up to max_m, or a negative value.
  double ray(const core::Vec3& from, const core::Vec3& dir, double max_m) const {
    const btVector3 a = bt(from), b = bt(core::Vec3(from + dir * max_m));
    btCollisionWorld::ClosestRayResultCallback callback(a, b);
    world_.rayTest(a, b, callback);
    return callback.hasHit() ? callback.m_closestHitFraction * max_m : -1.0;
  }

 private:
  void add(const std::vector<core::Vec3>& v, const std::vector<std::array<uint32_t, 3>>& tris,
           const core::Pose& X) {
    auto mesh = std::make_unique<btTriangleMesh>();
    for (const auto& t : tris) mesh->addTriangle(bt(v[t[0]]), bt(v[t[1]]), bt(v[t[2]]), false);
    auto shape = std::make_unique<btBvhTriangleMeshShape>(mesh.get(), true);
    auto object = std::make_unique<btCollisionObject>();
    object->setCollisionShape(shape.get());
    object->setWorldTransform(bt(X));
    world_.addCollisionObject(object.get());
    meshes_.push_back(std::move(mesh));
    shapes_.push_back(std::move(shape));
    objects_.push_back(std::move(object));
  }

  btDefaultCollisionConfiguration configuration_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  mutable btCollisionWorld world_;
  std::vector<std::unique_ptr<btTriangleMesh>> meshes_;
  std::vector<std::unique_ptr<btBvhTriangleMeshShape>> shapes_;
  std::vector<std::unique_ptr<btCollisionObject>> objects_;
};

/// The same scene in Embree, robot links as instances at their poses, committed.
inline std::unique_ptr<RayScene> embree_scene(std::shared_ptr<const EmbreeDevice> device,
                                              const terrain::TerrainMesh& terrain,
                                              const TestRobot& robot) {
  auto scene = std::make_unique<RayScene>(std::move(device), terrain);
  for (size_t i = 0; i < robot.meshes.size(); ++i) {
    scene->add_robot_link(robot.meshes[i], robot.X_WL[i]);
  }
  scene->commit();
  return scene;
}

}  // namespace crawlbench::sensors::testing
