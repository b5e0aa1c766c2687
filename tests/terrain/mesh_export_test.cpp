#include "terrain/mesh_export.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "mesh_checks.hpp"
#include "terrain/terrain_spec.hpp"

namespace crawlbench::terrain {
namespace {

namespace fs = std::filesystem;

TerrainMesh oblique_step() {
  StepSpec spec;
  spec.height_m = 0.3;
  spec.yaw_rad = -core::kPi / 4;
  core::Rng rng(1);
  return generate_step(spec, rng);
}

class MeshExport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("crawlbench_mesh_export_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(MeshExport, ObjStlPlyReadBackTheSameSurface) {
  const TerrainMesh mesh = oblique_step();
  HeightOracle original(mesh);
  for (const char* name : {"step.obj", "step.stl", "step.ply", "step.dae"}) {
    SCOPED_TRACE(name);
    export_mesh(mesh, dir_ / name);
    MeshSpec spec;
    spec.file = (dir_ / name).string();
    spec.ground = false;
    core::Rng rng(1);
    const TerrainMesh back = generate_mesh(spec, rng);
    EXPECT_EQ(back.triangles.size(), mesh.triangles.size());
    HeightOracle read(back);
    core::Rng points(2);
    for (int k = 0; k < 2000; ++k) {
      const double x = points.uniform(-5, 8);
      const double y = points.uniform(-4, 4);
      EXPECT_NEAR(read.height_at(x, y), original.height_at(x, y), 1e-5) << x << ", " << y;
    }
  }
  EXPECT_THROW(export_mesh(mesh, dir_ / "step.xyz"), core::FileError);
  EXPECT_THROW(export_mesh(mesh, dir_ / "no" / "such" / "folder" / "step.obj"), core::FileError);
}

TEST_F(MeshExport, HeightPngReadsBackAsAHeightmap) {
  const TerrainMesh mesh = oblique_step();
  const HeightImage image = write_height_png(mesh, dir_ / "step.png", 0.05);
  EXPECT_NEAR(image.min_z_m, 0.0, 1e-12);
  EXPECT_NEAR(image.max_z_m, 0.3, 1e-12);
  EXPECT_GT(image.width, 200);
  // Read the image back as a heightmap: grey 65535 is max_z, and the pixel centres are its grid.
  HeightmapSpec spec;
  spec.file = (dir_ / "step.png").string();
  spec.cell_m = image.cell_m;
  spec.height_scale_m = image.max_z_m - image.min_z_m;
  spec.distance_m = 1.0;
  core::Rng rng(1);
  HeightOracle back(generate_heightmap(spec, rng));
  HeightOracle original(mesh);
  // Pixel (c, r) holds the height at its centre; the heightmap puts it at column c, row r.
  const double x0 = original.min_x() + 0.5 * image.cell_m;
  const double y_top = original.max_y() - 0.5 * image.cell_m;
  const double half = 0.5 * (image.height - 1) * image.cell_m;
  int checked = 0;
  for (int r = 5; r < image.height; r += 17) {
    for (int c = 3; c < image.width; c += 13) {
      const double h = original.height_at(x0 + c * image.cell_m, y_top - r * image.cell_m);
      const double g = back.height_at(1.0 + c * image.cell_m, half - r * image.cell_m);
      EXPECT_NEAR(g, h, 0.3 / 65535 + 1e-9);
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);
}

}  // namespace
}  // namespace crawlbench::terrain
