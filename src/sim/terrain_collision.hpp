#pragma once
/// The terrain as Bullet collides with it: the triangle mesh (margin 0) with the internal-edge
/// fix, the static convex solids of rubble, and the loose pieces as dynamic bodies. It owns
/// their shapes and bodies, adds them to the dynamics world in that order when built and takes
/// them out again when destroyed (so it must not outlive the world).

#include <btBulletDynamicsCommon.h>

#include <array>
#include <memory>
#include <vector>

#include "core/frames.hpp"
#include "terrain/terrain_mesh.hpp"

namespace crawlbench::sim {

class TerrainCollision {
 public:
  /// Builds and adds every terrain body to `world`. Convex solids and loose pieces get
  /// `collision_margin_m`; the mesh none. Throws core::InputError for a mesh without triangles
  /// (outside its convex solids), an index out of range or a loose piece that cannot be a body.
  TerrainCollision(const terrain::TerrainMesh& terrain, double collision_margin_m,
                   btDynamicsWorld& world);
  ~TerrainCollision();
  TerrainCollision(const TerrainCollision&) = delete;
  TerrainCollision& operator=(const TerrainCollision&) = delete;

  /// A convex shape sliding over a triangle mesh gets normals from the triangle edges it
  /// touches even where the surface is flat (Bullet's "internal edge" problem): a track
  /// crossing the seam of two coplanar triangles is kicked sideways or backwards. Within 1 cm
  /// of an edge that is flat (neighbour normals within 1°) or concave, the only physical normal
  /// is the face normal: this sets it on `cp` and re-measures the penetration along it. Other
  /// contacts are left as they are. `terrain_is_a`: the mesh is the manifold's body 0.
  void fix_internal_edge(btManifoldPoint& cp, bool terrain_is_a) const;

  /// The lowest vertex of the terrain, m in W (a body far below it has fallen through).
  double min_z() const { return min_z_; }
  /// The loose pieces' bodies, in the order of TerrainMesh::loose_pieces.
  const std::vector<std::unique_ptr<btRigidBody>>& loose_bodies() const { return loose_bodies_; }
  /// Pose in W of loose piece `k`'s own frame P (the mesh's), from its body's.
  core::Pose X_WP(size_t k) const;

  /// Triangle `t` of the mesh (0 .. triangle_count()-1, the mesh's triangles outside convex
  /// solids in their order): its unit normal, and whether its edge e (v0v1, v1v2, v2v0) is one
  /// whose contacts take the face normal.
  size_t triangle_count() const { return triangle_normal_.size(); }
  const btVector3& triangle_normal(size_t t) const { return triangle_normal_[t]; }
  bool smooth_edge(size_t t, int e) const { return smooth_edge_[t][e]; }
  /// Whether `p_W` lies within `reach_m` of a convex crease of triangle `t`: an edge shared with
  /// a neighbour that turns away from it by more than 1° (a step's edge, a stair's nosing), not
  /// a flat seam, a concave corner or the mesh's border. False for t out of range.
  bool near_crease(size_t t, const btVector3& p_W, double reach_m) const;

 private:
  void build_edge_info();
  btVector3 vertex(int i) const;
  /// Distance from p to edge e of triangle t, m.
  double edge_distance(size_t t, int e, const btVector3& p) const;

  btDynamicsWorld& world_;
  std::vector<btScalar> vertices_;
  std::vector<int> indices_;
  std::unique_ptr<btTriangleIndexVertexArray> array_;
  std::unique_ptr<btBvhTriangleMeshShape> mesh_shape_;
  std::unique_ptr<btRigidBody> mesh_body_;
  double min_z_ = 0.0;
  std::vector<btVector3> triangle_normal_;
  std::vector<std::array<bool, 3>> smooth_edge_;
  std::vector<std::array<bool, 3>> crease_edge_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;  // hulls of solids and pieces
  std::vector<std::unique_ptr<btRigidBody>> solid_bodies_;
  std::vector<std::unique_ptr<btRigidBody>> loose_bodies_;
  std::vector<core::Pose> X_BodyP_;  // piece frame P in its Bullet body frame
};

}  // namespace crawlbench::sim
