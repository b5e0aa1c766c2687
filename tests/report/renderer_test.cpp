// Embree pictures (src/report/renderer.cpp) and top-down images (height_image.cpp) of the
// crawler on a step: the robot is where its pose puts it, in its colours, and moves with it.
#include "report/renderer.hpp"

#include <gtest/gtest.h>

#include "core/rng.hpp"
#include "report/height_image.hpp"
#include "report/recorded_trial.hpp"
#include "terrain/height_oracle.hpp"
#include "terrain/terrain_spec.hpp"

namespace crawlbench::report {
namespace {

struct Blob {
  int count = 0;
  double x = 0, y = 0;  // centroid, px
};

template <class Pred>
Blob find(const RgbImage& image, Pred is_colour) {
  Blob b;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const Rgb c = image.at(x, y);
      if (is_colour(c[0], c[1], c[2])) {
        ++b.count;
        b.x += x;
        b.y += y;
      }
    }
  }
  if (b.count) {
    b.x /= b.count;
    b.y /= b.count;
  }
  return b;
}

bool body_blue(int r, int g, int b) { return b - r > 45 && b - g > 25 && b > 60; }
bool flipper_green(int r, int g, int b) { return g - r > 50 && g - b > 40; }

class RendererTest : public ::testing::Test {
 protected:
  void SetUp() override {
    terrain::StepSpec step;
    step.height_m = 0.2;
    step.distance_m = 1.5;
    core::Rng rng(1);
    mesh = terrain::generate_terrain(step, rng);
    model = robot::load_robot(CRAWLBENCH_SOURCE_DIR "/assets/crawler/robot.yaml");
  }
  RgbImage draw(const batch::TrajectoryRow& row, const Camera& camera) {
    SceneRenderer renderer(sensors::make_embree_device(), mesh, model);
    return renderer.render(camera, link_poses_W(model, row), 240, 160);
  }
  terrain::TerrainMesh mesh;
  robot::RobotModel model;
};

TEST_F(RendererTest, RobotAppearsWhereItsPosePutsItAndMovesWithIt) {
  batch::TrajectoryRow row;
  row.p_WR = core::Vec3(0.0, 0.0, 0.085);  // pulley axes at r_p above the ground
  // Seen from -y (the robot's right side), +x runs to the right of the image.
  const Camera camera = orbit_camera(core::Vec3(0.25, 0, 0.1), 3.0, core::kPi / 2, 0.3);
  const RgbImage a = draw(row, camera);
  row.p_WR.x() = 0.5;
  const RgbImage b = draw(row, camera);
  const Blob blue_a = find(a, body_blue), blue_b = find(b, body_blue);
  ASSERT_GT(blue_a.count, 100) << "no body-blue pixels";
  ASSERT_GT(blue_b.count, 100);
  // 0.5 m at 3 m with a 40 deg vertical field of view over 160 px: about 55 px.
  const double px_per_m = 160 / (2 * 3.0 * std::tan(core::deg_to_rad(20)));
  EXPECT_NEAR(blue_b.x - blue_a.x, 0.5 * px_per_m, 0.25 * 0.5 * px_per_m);
  EXPECT_NEAR(blue_b.y, blue_a.y, 4.0);
  // The sky is at the top, the terrain (sand, red > blue) at the bottom.
  EXPECT_EQ(a.at(120, 0), kSkyColour);
  const Rgb ground = a.at(120, 155);
  EXPECT_GT(ground[0], ground[2] + 20);
}

TEST_F(RendererTest, LooseDebrisIsDrawnWhereItsPoseIs) {
  // A 0.3 m cube beside the step, then the same cube drawn 1 m further along +x.
  terrain::LoosePiece cube;
  for (int i = 0; i < 8; ++i) {
    cube.vertices_P.push_back(
        core::Vec3((i & 1) ? 0.15 : -0.15, (i & 2) ? 0.15 : -0.15, (i & 4) ? 0.15 : -0.15));
  }
  cube.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  cube.X_WP = core::make_pose(core::Vec3(0.0, -1.0, 0.15), 0, 0, 0);
  mesh.loose_pieces.push_back(cube);
  SceneRenderer renderer(sensors::make_embree_device(), mesh, model);
  batch::TrajectoryRow row;
  row.p_WR = core::Vec3(-2.0, 1.0, 0.085);  // out of the way
  const Camera camera = orbit_camera(core::Vec3(0.5, -1.0, 0.1), 3.5, core::kPi / 2, 0.3);
  // Debris is (150, 130, 110) times its shading; sand (200, 186, 156) has other ratios.
  auto debris_grey = [](int r, int g, int b) {
    return r > 40 && g > 0.83 * r && g < 0.90 * r && b > 0.68 * r && b < 0.76 * r;
  };
  const auto X_WL = link_poses_W(model, row);
  const RgbImage at_start = renderer.render(camera, X_WL, 240, 160);
  std::vector<core::Pose> X_WP = {core::make_pose(core::Vec3(1.0, -1.0, 0.15), 0, 0, 0)};
  const RgbImage moved = renderer.render(camera, X_WL, 240, 160, 1, X_WP);
  const Blob a = find(at_start, debris_grey), b = find(moved, debris_grey);
  ASSERT_GT(a.count, 50);
  ASSERT_GT(b.count, 50);
  const double px_per_m = 160 / (2 * 3.5 * std::tan(core::deg_to_rad(20)));
  EXPECT_NEAR(b.x - a.x, 1.0 * px_per_m, 0.25 * px_per_m);
  EXPECT_THROW(renderer.render(camera, X_WL, 240, 160, 1, std::vector<core::Pose>(2)),
               std::invalid_argument);
}

TEST_F(RendererTest, RaisedFlipperIsDrawnHigher) {
  batch::TrajectoryRow row;
  row.p_WR = core::Vec3(0.0, 0.0, 0.085);
  const Camera camera = orbit_camera(core::Vec3(0, 0, 0.1), 2.0, core::kPi / 2, 0.2);
  const Blob flat = find(draw(row, camera), flipper_green);  // RF, on the near side
  row.joint_angle_rad[2] = 0.8;                              // RF tip up
  const Blob raised = find(draw(row, camera), flipper_green);
  ASSERT_GT(flat.count, 30) << "the RF flipper (green) is not visible";
  ASSERT_GT(raised.count, 30);
  EXPECT_LT(raised.y, flat.y - 3);  // image y runs down
}

TEST_F(RendererTest, OverviewCameraShowsAnyPathLeftToRight) {
  // A path along +y (heading 90 deg): seen from its right-hand side (+x), so the robot at the
  // end is to the right of the robot at the start, both in the picture.
  batch::TrajectoryRow start, end;
  start.p_WR = core::Vec3(-1.0, -1.0, 0.085);
  start.yaw_rad = end.yaw_rad = core::kPi / 2;
  end.p_WR = core::Vec3(-1.0, 1.5, 0.085);
  const std::vector<core::Vec3> path = {start.p_WR, end.p_WR};
  const Camera camera = overview_camera(path, 240.0 / 160.0);
  EXPECT_GT(camera.eye_W.x(), -1.0 + 2.0);  // on the +x side
  const Blob a = find(draw(start, camera), body_blue);
  const Blob b = find(draw(end, camera), body_blue);
  ASSERT_GT(a.count, 20);
  ASSERT_GT(b.count, 20);
  EXPECT_GT(b.x, a.x + 60);
}

TEST_F(RendererTest, TopDownImageMapsHeightsAndDrawsThePath) {
  const terrain::HeightOracle oracle(mesh);
  std::vector<batch::TrajectoryRow> path(2);
  path[0].p_WR = core::Vec3(0, 0, 0.1);
  path[0].mode = "traversing";
  path[1].p_WR = core::Vec3(1.0, 0, 0.1);
  TopDownView view;
  view.min_x_m = -1;
  view.max_x_m = 4;
  view.min_y_m = -1;
  view.max_y_m = 1;
  view.cell_m = 0.02;
  TopDownImage picture = height_image(oracle, view);
  EXPECT_EQ(picture.image.width, 250);
  EXPECT_EQ(picture.image.height, 100);
  EXPECT_NEAR(picture.z_max_m - picture.z_min_m, 0.2, 1e-6);
  const Rgb low = picture.image.at(static_cast<int>(picture.column(0.8)), picture.image.height / 4);
  const Rgb high =
      picture.image.at(static_cast<int>(picture.column(2.2)), picture.image.height / 4);
  EXPECT_GT(low[2], low[0]);    // blue where low
  EXPECT_GT(high[0], high[2]);  // yellow where high
  draw_path(picture, path);
  const Rgb on_path =
      picture.image.at(static_cast<int>(picture.column(0.5)), static_cast<int>(picture.row(0.0)));
  // The line is drawn as overlapping anti-aliased discs: the centre is the mode colour to
  // within a rounding step of the blending.
  const Rgb traversing = mode_colour("traversing");
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(on_path[k], traversing[k], 2) << k;
}

}  // namespace
}  // namespace crawlbench::report
