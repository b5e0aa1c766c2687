#include "sensors/ray_scene.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace crawlbench::sensors {
namespace {

// Embree's column-major 3x4 affine transform (rotation columns, then translation).
std::array<float, 12> to_embree(const core::Pose& X) {
  std::array<float, 12> m{};
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) m[3 * c + r] = static_cast<float>(X.linear()(r, c));
  }
  for (int r = 0; r < 3; ++r) m[9 + r] = static_cast<float>(X.translation()(r));
  return m;
}

}  // namespace

RayScene::RayScene(std::shared_ptr<const EmbreeDevice> device, const terrain::TerrainMesh& terrain)
    : device_(std::move(device)) {
  if (!device_) throw std::invalid_argument("RayScene: no Embree device");
  top_ = rtcNewScene(device_->get());
  // The top level holds only a few instances and is rebuilt before every scan.
  rtcSetSceneFlags(top_, RTC_SCENE_FLAG_DYNAMIC);
  rtcSetSceneBuildQuality(top_, RTC_BUILD_QUALITY_LOW);
  // The terrain is its own scene, instanced with the identity: a commit of the top level then
  // never rebuilds the terrain's BVH (built once, at high quality, since it is traced often).
  RTCScene terrain_scene =
      build_mesh_scene(terrain.vertices_W, terrain.triangles, RTC_BUILD_QUALITY_HIGH);
  add_instance(BodyKind::kTerrain, 0, terrain_scene, core::Pose::Identity());
  for (size_t i = 0; i < terrain.loose_pieces.size(); ++i) {
    const terrain::LoosePiece& piece = terrain.loose_pieces[i];
    RTCScene child = build_mesh_scene(piece.vertices_P, piece.triangles, RTC_BUILD_QUALITY_MEDIUM);
    debris_.push_back(add_instance(BodyKind::kDebris, static_cast<int>(i), child, piece.X_WP));
  }
  device_->check("building the terrain scene");
}

RayScene::~RayScene() {
  for (Instance& instance : instances_) {
    rtcReleaseGeometry(instance.geometry);
    rtcReleaseScene(instance.child);
  }
  if (top_ != nullptr) rtcReleaseScene(top_);
}

RTCScene RayScene::build_mesh_scene(std::span<const core::Vec3> vertices,
                                    std::span<const std::array<uint32_t, 3>> triangles,
                                    RTCBuildQuality quality) {
  for (const auto& t : triangles) {
    for (uint32_t index : t) {
      if (index >= vertices.size()) {
        throw std::invalid_argument("RayScene: triangle index " + std::to_string(index) +
                                    " out of range (" + std::to_string(vertices.size()) +
                                    " vertices)");
      }
    }
  }
  RTCScene scene = rtcNewScene(device_->get());
  rtcSetSceneBuildQuality(scene, quality);
  // Watertight triangle tests: generated terrains are grids, and the rays of a LiDAR above a
  // grid vertex run exactly along shared edges; the default test lets some of them through
  // the crack (measured: 10 in 100 000 rays over an 8 x 8 grid).
  rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
  if (!triangles.empty()) {
    RTCGeometry mesh = rtcNewGeometry(device_->get(), RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(mesh, quality);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        mesh, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertices.size()));
    for (size_t i = 0; i < vertices.size(); ++i) {
      for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(vertices[i](k));
    }
    auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
        mesh, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), triangles.size()));
    for (size_t i = 0; i < triangles.size(); ++i) {
      for (int k = 0; k < 3; ++k) idx[3 * i + k] = triangles[i][k];
    }
    rtcCommitGeometry(mesh);
    rtcAttachGeometry(scene, mesh);
    rtcReleaseGeometry(mesh);
  }
  rtcCommitScene(scene);
  return scene;
}

unsigned int RayScene::add_instance(BodyKind kind, int body, RTCScene child,
                                    const core::Pose& X_WB) {
  RTCGeometry geometry = rtcNewGeometry(device_->get(), RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(geometry, child);
  rtcSetGeometryTimeStepCount(geometry, 1);
  const auto m = to_embree(X_WB);
  rtcSetGeometryTransform(geometry, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, m.data());
  rtcCommitGeometry(geometry);
  const unsigned int id = rtcAttachGeometry(top_, geometry);
  if (id != instances_.size()) {
    throw std::logic_error("RayScene: Embree returned an unexpected geometry id");
  }
  instances_.push_back({kind, body, geometry, child});
  dirty_ = true;
  return id;
}

int RayScene::add_robot_link(const RayMesh& mesh_L, const core::Pose& X_WL) {
  RTCScene child = build_mesh_scene(mesh_L.vertices, mesh_L.triangles, RTC_BUILD_QUALITY_MEDIUM);
  const int link = static_cast<int>(links_.size());
  links_.push_back(add_instance(BodyKind::kRobotLink, link, child, X_WL));
  device_->check("adding a robot link");
  return link;
}

void RayScene::set_instance_pose(unsigned int inst_id, const core::Pose& X_WB) {
  const auto m = to_embree(X_WB);
  RTCGeometry geometry = instances_[inst_id].geometry;
  rtcSetGeometryTransform(geometry, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, m.data());
  rtcCommitGeometry(geometry);
  dirty_ = true;
}

void RayScene::set_robot_link_pose(int link, const core::Pose& X_WL) {
  if (link < 0 || link >= robot_link_count()) {
    throw std::out_of_range("RayScene: no robot link " + std::to_string(link));
  }
  set_instance_pose(links_[link], X_WL);
}

void RayScene::set_robot_link_poses(std::span<const core::Pose> X_WL) {
  if (X_WL.size() != links_.size()) {
    throw std::invalid_argument("RayScene: " + std::to_string(X_WL.size()) + " poses for " +
                                std::to_string(links_.size()) + " robot links");
  }
  for (size_t i = 0; i < X_WL.size(); ++i) set_instance_pose(links_[i], X_WL[i]);
}

void RayScene::set_debris_pose(int piece, const core::Pose& X_WP) {
  if (piece < 0 || piece >= debris_count()) {
    throw std::out_of_range("RayScene: no debris piece " + std::to_string(piece));
  }
  set_instance_pose(debris_[piece], X_WP);
}

void RayScene::commit() {
  rtcCommitScene(top_);
  device_->check("committing the scene");
  dirty_ = false;
}

RTCRayHit make_ray_hit(const core::Vec3& origin_W, const core::Vec3& dir_W, float tnear,
                       float tfar) {
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(origin_W.x());
  rh.ray.org_y = static_cast<float>(origin_W.y());
  rh.ray.org_z = static_cast<float>(origin_W.z());
  rh.ray.dir_x = static_cast<float>(dir_W.x());
  rh.ray.dir_y = static_cast<float>(dir_W.y());
  rh.ray.dir_z = static_cast<float>(dir_W.z());
  rh.ray.tnear = tnear;
  rh.ray.tfar = tfar;
  rh.ray.time = 0.0f;
  rh.ray.mask = std::numeric_limits<unsigned int>::max();
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

void RayScene::require_committed() const {
  if (dirty_) {
    throw std::logic_error("RayScene: traced with uncommitted changes; call commit() first");
  }
}

std::optional<RayHit> RayScene::intersect(const core::Vec3& origin_W, const core::Vec3& dir_W,
                                          double max_distance_m) const {
  require_committed();
  const core::Vec3 d = dir_W.normalized();
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = make_ray_hit(origin_W, d, 0.0f, static_cast<float>(max_distance_m));
  rtcIntersect1(top_, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  const Instance& instance = instances_[rh.hit.instID[0]];
  return RayHit{rh.ray.tfar, instance.kind, instance.body};
}

}  // namespace crawlbench::sensors
