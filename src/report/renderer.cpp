#include "report/renderer.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/tsan.hpp"

namespace crawlbench::report {
namespace {

using core::Vec3;

Vec3 triangle_normal(const std::vector<Vec3>& v, const std::array<uint32_t, 3>& t) {
  const Vec3 n = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]);
  const double length = n.norm();
  return length > 0 ? Vec3(n / length) : Vec3(Vec3::UnitZ());
}

/// The base colour of a link: flippers by position, belts dark, the LiDAR black, the rest body.
Rgb link_colour(const robot::RobotModel& model, int link) {
  for (int f = 0; f < 4; ++f) {
    const int joint = model.flipper_joints[f];
    if (joint >= 0 && model.joints[joint].child_link == link) return kFlipperColours[f];
  }
  if (link == model.lidar_link) return kSensorColour;
  for (int s : model.sensor_links) {
    if (s == link) return kSensorColour;
  }
  for (const robot::ResolvedBelt& belt : model.belts) {
    if (belt.link == link && belt.config.kind == robot::BeltKind::kMain) return kTrackColour;
  }
  return kBodyColour;
}

Rgb terrain_colour(const Vec3& p_W) {
  // A 0.5 m checker, so that motion over flat ground is visible in a video.
  const long cell =
      static_cast<long>(std::floor(p_W.x() / 0.5)) + static_cast<long>(std::floor(p_W.y() / 0.5));
  const double shade = (cell & 1) ? 0.88 : 1.0;
  return {static_cast<uint8_t>(200 * shade), static_cast<uint8_t>(186 * shade),
          static_cast<uint8_t>(156 * shade)};
}

}  // namespace

Camera orbit_camera(const Vec3& target_W, double distance_m, double azimuth_rad,
                    double elevation_rad, double vertical_fov_rad) {
  Camera camera;
  camera.target_W = target_W;
  const Vec3 from(-std::cos(azimuth_rad) * std::cos(elevation_rad),
                  -std::sin(azimuth_rad) * std::cos(elevation_rad), std::sin(elevation_rad));
  camera.eye_W = target_W + distance_m * from;
  camera.vertical_fov_rad = vertical_fov_rad;
  return camera;
}

Camera overview_camera(std::span<const Vec3> path_W, double aspect) {
  // The path's main direction (start to end; +x if it hardly moved): the camera looks at it
  // from its right-hand side, so the motion runs left to right across the image.
  double heading = 0.0;
  if (path_W.size() > 1) {
    const Vec3 d = path_W.back() - path_W.front();
    if (std::hypot(d.x(), d.y()) > 0.1) heading = std::atan2(d.y(), d.x());
  }
  const Vec3 along(std::cos(heading), std::sin(heading), 0.0);
  const Vec3 across(-along.y(), along.x(), 0.0);
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());  // (along, across, z)
  Vec3 hi = -lo;
  for (const Vec3& p : path_W) {
    const Vec3 q(p.dot(along), p.dot(across), p.z());
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  if (path_W.empty()) lo = hi = Vec3::Zero();
  constexpr double kMargin_m = 0.7;  // the robot's half length plus flippers, and some room
  const Vec3 mid = 0.5 * (lo + hi);
  const Vec3 centre = mid.x() * along + mid.y() * across + Vec3(0, 0, mid.z());
  const double half_along = 0.5 * (hi.x() - lo.x()) + kMargin_m;
  const double half_across = 0.5 * (hi.y() - lo.y()) + kMargin_m;
  const double half_z = 0.5 * (hi.z() - lo.z()) + 0.4;
  const double fov_v = core::deg_to_rad(40.0);
  const double tan_v = std::tan(fov_v / 2);
  const double tan_h = tan_v * aspect;
  // Seen from the side, the path runs across the image, z (and the across extent,
  // foreshortened) up it.
  const double distance =
      std::max({half_along / tan_h, (half_z + 0.5 * half_across) / tan_v, 2.0}) * 1.1 + half_across;
  return orbit_camera(centre, distance, heading + core::deg_to_rad(70.0), core::deg_to_rad(25.0),
                      fov_v);
}

SceneRenderer::SceneRenderer(std::shared_ptr<const sensors::EmbreeDevice> device,
                             const terrain::TerrainMesh& terrain, const robot::RobotModel& robot)
    : scene_(std::move(device), terrain), model_link_count_(robot.links.size()) {
  terrain_normals_W_.reserve(terrain.triangles.size());
  for (const auto& t : terrain.triangles) {
    terrain_normals_W_.push_back(triangle_normal(terrain.vertices_W, t));
  }
  for (const terrain::LoosePiece& piece : terrain.loose_pieces) {
    std::vector<Vec3> normals;
    for (const auto& t : piece.triangles) normals.push_back(triangle_normal(piece.vertices_P, t));
    debris_normals_P_.push_back(std::move(normals));
    debris_start_W_.push_back(piece.X_WP);
  }
  R_WP_.assign(debris_start_W_.size(), core::Mat3::Identity());
  for (size_t i = 0; i < robot.links.size(); ++i) {
    sensors::RayMesh mesh;
    for (const robot::CollisionShape& shape : robot.links[i].collisions) {
      const auto offset = static_cast<uint32_t>(mesh.vertices.size());
      mesh.vertices.insert(mesh.vertices.end(), shape.vertices_L.begin(), shape.vertices_L.end());
      for (const auto& t : shape.triangles) {
        mesh.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
      }
    }
    if (mesh.triangles.empty()) continue;
    LinkSurface surface;
    surface.model_link = static_cast<int>(i);
    surface.colour = link_colour(robot, static_cast<int>(i));
    for (const auto& t : mesh.triangles)
      surface.normals_L.push_back(triangle_normal(mesh.vertices, t));
    scene_.add_robot_link(mesh);
    links_.push_back(std::move(surface));
  }
  R_WL_.assign(links_.size(), core::Mat3::Identity());
}

RgbImage SceneRenderer::render(const Camera& camera, std::span<const core::Pose> X_WL, int width,
                               int height, int supersample, std::span<const core::Pose> X_WP) {
  if (X_WL.size() != model_link_count_) {
    throw std::invalid_argument("SceneRenderer: " + std::to_string(X_WL.size()) +
                                " link poses for " + std::to_string(model_link_count_) + " links");
  }
  if (!X_WP.empty() && X_WP.size() != debris_start_W_.size()) {
    throw std::invalid_argument("SceneRenderer: " + std::to_string(X_WP.size()) +
                                " debris poses for " + std::to_string(debris_start_W_.size()) +
                                " loose pieces");
  }
  if (width <= 0 || height <= 0) throw std::invalid_argument("SceneRenderer: empty image");
  const int ss = std::clamp(supersample, 1, 4);
  for (size_t k = 0; k < links_.size(); ++k) {
    const core::Pose& X = X_WL[links_[k].model_link];
    scene_.set_robot_link_pose(static_cast<int>(k), X);
    R_WL_[k] = X.linear();
  }
  const std::span<const core::Pose> debris = X_WP.empty() ? debris_start_W_ : X_WP;
  for (size_t i = 0; i < debris.size(); ++i) {
    scene_.set_debris_pose(static_cast<int>(i), debris[i]);
    R_WP_[i] = debris[i].linear();
  }
  scene_.commit();

  const Vec3 forward = (camera.target_W - camera.eye_W).normalized();
  Vec3 right = forward.cross(camera.up_W);
  if (right.norm() < 1e-9) right = forward.cross(Vec3::UnitY());
  right.normalize();
  const Vec3 up = right.cross(forward);
  const double tan_v = std::tan(camera.vertical_fov_rad / 2);
  const double tan_h = tan_v * width / height;
  const Vec3 light = Vec3(-0.35, -0.55, 1.0).normalized();  // towards the light
  constexpr double kAmbient = 0.38;
  constexpr double kDiffuse = 0.62;
  constexpr double kFogStart_m = 12.0;
  constexpr double kFogEnd_m = 40.0;
  const RTCScene handle = scene_.handle();
  constexpr float kInfinity = std::numeric_limits<float>::infinity();

  RgbImage image(width, height, kSkyColour);
  // Tells ThreadSanitizer what libtbb (not instrumented) synchronises: src/core/tsan.hpp.
  const core::ParallelHandOff hand_off;
  tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
    const auto task = hand_off.task();
    sensors::ScopedFlushDenormals flush;
    RTCIntersectContext context;
    for (int py = rows.begin(); py != rows.end(); ++py) {
      for (int px = 0; px < width; ++px) {
        double sum[3] = {0, 0, 0};
        for (int sy = 0; sy < ss; ++sy) {
          for (int sx = 0; sx < ss; ++sx) {
            const double u = 2.0 * (px + (sx + 0.5) / ss) / width - 1.0;
            const double v = 1.0 - 2.0 * (py + (sy + 0.5) / ss) / height;
            const Vec3 dir = (forward + u * tan_h * right + v * tan_v * up).normalized();
            RTCRayHit rh = sensors::make_ray_hit(camera.eye_W, dir, 0.0f, kInfinity);
            rtcInitIntersectContext(&context);
            rtcIntersect1(handle, &context, &rh);
            Rgb base = kSkyColour;
            double light_level = 1.0;
            double fog = 1.0;
            if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
              const unsigned int inst = rh.hit.instID[0];
              const unsigned int prim = rh.hit.primID;
              const int body = scene_.body_of_instance(inst);
              const Vec3 p = camera.eye_W + static_cast<double>(rh.ray.tfar) * dir;
              Vec3 n = Vec3::UnitZ();
              switch (scene_.kind_of_instance(inst)) {
                case sensors::BodyKind::kTerrain:
                  n = terrain_normals_W_[prim];
                  base = terrain_colour(p);
                  break;
                case sensors::BodyKind::kDebris:
                  n = R_WP_[body] * debris_normals_P_[body][prim];
                  base = {150, 130, 110};
                  break;
                case sensors::BodyKind::kRobotLink:
                  n = R_WL_[body] * links_[body].normals_L[prim];
                  base = links_[body].colour;
                  break;
              }
              if (n.dot(dir) > 0) n = -n;  // two-sided: face the viewer
              double lambert = std::max(0.0, n.dot(light));
              if (lambert > 0) {
                RTCRayHit shadow = sensors::make_ray_hit(p + 2e-3 * n, light, 1e-3f, kInfinity);
                rtcInitIntersectContext(&context);
                rtcOccluded1(handle, &context, &shadow.ray);
                if (shadow.ray.tfar < 0) lambert = 0;  // occluded: Embree sets tfar to -inf
              }
              light_level = kAmbient + kDiffuse * lambert;
              fog = std::clamp((kFogEnd_m - rh.ray.tfar) / (kFogEnd_m - kFogStart_m), 0.0, 1.0);
            }
            for (int k = 0; k < 3; ++k) {
              const double lit = std::min(255.0, base[k] * light_level);
              sum[k] += fog * lit + (1.0 - fog) * kSkyColour[k];
            }
          }
        }
        const double inv = 1.0 / (ss * ss);
        image.set(px, py,
                  {static_cast<uint8_t>(std::lround(sum[0] * inv)),
                   static_cast<uint8_t>(std::lround(sum[1] * inv)),
                   static_cast<uint8_t>(std::lround(sum[2] * inv))});
      }
    }
  });
  return image;
}

}  // namespace crawlbench::report
