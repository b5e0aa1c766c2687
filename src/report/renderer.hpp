#pragma once
/// Perspective pictures of a robot on its terrain, ray traced with Embree (the sensors layer's
/// RayScene): primary rays from a pinhole camera, Lambert shading with an ambient term and one
/// shadow ray per pixel. The terrain is sand-coloured with a 0.5 m checker (so motion is
/// visible), the body blue, the tracks dark grey and each flipper its own colour
/// (flipper_colour). All positions are in W.

#include <array>
#include <memory>
#include <span>
#include <vector>

#include "core/frames.hpp"
#include "report/image.hpp"
#include "robot/robot_model.hpp"
#include "sensors/embree_device.hpp"
#include "sensors/ray_scene.hpp"
#include "terrain/terrain_mesh.hpp"

namespace crawlbench::report {

/// A pinhole camera in W.
struct Camera {
  core::Vec3 eye_W = core::Vec3(-3, -3, 2);          ///< centre of projection, m
  core::Vec3 target_W = core::Vec3::Zero();          ///< looked-at point, m (not equal to eye_W)
  core::Vec3 up_W = core::Vec3::UnitZ();             ///< roughly up, not parallel to the view
  double vertical_fov_rad = core::deg_to_rad(40.0);  ///< in (0, pi)
};

/// The colours of the picture, for renderers and for tests that find the robot by colour.
inline constexpr Rgb kSkyColour = {236, 239, 243};
inline constexpr Rgb kBodyColour = {45, 95, 205};
inline constexpr Rgb kTrackColour = {55, 55, 60};
inline constexpr Rgb kSensorColour = {20, 20, 20};
/// Flipper colours, LF, LB, RF, RB: red, orange, green, magenta.
inline constexpr std::array<Rgb, 4> kFlipperColours = {Rgb{215, 40, 40}, Rgb{240, 150, 20},
                                                       Rgb{40, 170, 60}, Rgb{185, 50, 190}};

/// A camera looking at `target_W` from `distance_m` away, from the direction given by an
/// azimuth about z (0 = from -x, i.e. from behind a robot heading +x; pi/2 = from -y) and an
/// elevation above the horizontal, both in rad.
Camera orbit_camera(const core::Vec3& target_W, double distance_m, double azimuth_rad,
                    double elevation_rad, double vertical_fov_rad = core::deg_to_rad(40.0));

/// A fixed camera that sees the whole path (points in W) with a margin for the robot, from
/// the right-hand side of the path's main direction (start to end; for a path along +x, from
/// -y) and 20 deg behind, so the motion runs left to right, for an image of the given aspect
/// ratio (width / height).
Camera overview_camera(std::span<const core::Vec3> path_W, double aspect);

/// The scene of one trial: terrain and robot links in one Embree RayScene. Build once per
/// trial; render() may be called for many poses (not concurrently).
class SceneRenderer {
 public:
  SceneRenderer(std::shared_ptr<const sensors::EmbreeDevice> device,
                const terrain::TerrainMesh& terrain, const robot::RobotModel& robot);

  /// Renders the robot with its links at X_WL (one pose per link of the model, as
  /// RobotModel::links) into a width x height image, `supersample`^2 rays per pixel (1..4).
  /// Loose debris is drawn at X_WP (one pose per TerrainMesh::loose_pieces entry), or where it
  /// starts when X_WP is empty.
  RgbImage render(const Camera& camera, std::span<const core::Pose> X_WL, int width, int height,
                  int supersample = 1, std::span<const core::Pose> X_WP = {});

 private:
  struct LinkSurface {
    int model_link = -1;                // index into RobotModel::links
    Rgb colour = kBodyColour;           // base colour before shading
    std::vector<core::Vec3> normals_L;  // (n_triangles) unit normals in L
  };

  sensors::RayScene scene_;
  std::vector<core::Vec3> terrain_normals_W_;  // (n_triangles of the terrain)
  std::vector<LinkSurface> links_;             // by scene link index
  std::vector<std::vector<core::Vec3>> debris_normals_P_;
  std::vector<core::Pose> debris_start_W_;  // each loose piece's start pose
  std::vector<core::Mat3> R_WP_;            // rotation of each piece for the frame being drawn
  std::vector<core::Mat3> R_WL_;            // rotation of each scene link for the frame being drawn
  size_t model_link_count_ = 0;
};

}  // namespace crawlbench::report
