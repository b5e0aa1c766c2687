#include "terrain/library.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "mesh_checks.hpp"

namespace crawlbench::terrain {
namespace {

const std::filesystem::path kLibrary = CRAWLBENCH_SOURCE_DIR "/terrains";

TEST(Library, EveryFileReadsAndGenerates) {
  const auto names = library_names(kLibrary);
  ASSERT_GE(names.size(), 20u);
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const TerrainSpec spec = resolve_terrain(name, kLibrary);
    core::Rng rng(1);
    const TerrainMesh mesh = generate_terrain(spec, rng);
    EXPECT_FALSE(mesh.triangles.empty());
    testing::expect_no_degenerate_triangles(mesh);
    testing::expect_closed_outward_solids(mesh);
    int mismatches = -1;
    EXPECT_LE(testing::oracle_vs_ray_cast(mesh, 2000, 3, &mismatches), 1e-3);
    EXPECT_EQ(mismatches, 0);
  }
}

TEST(Library, PaperExperiments) {
  for (const auto& [name, height] :
       {std::pair{"step_0.20", 0.20}, std::pair{"step_0.30", 0.30}, std::pair{"step_0.40", 0.40}}) {
    const auto step = std::get<StepSpec>(resolve_terrain(name, kLibrary));
    EXPECT_EQ(step.height_m, height);
    EXPECT_TRUE(step.up);
    EXPECT_GE(step.length_m, 1.5);  // the whole robot (about 1.03 m) fits on the block
    core::Rng rng(1);
    HeightOracle oracle(generate_step(step, rng));
    EXPECT_NEAR(oracle.height_at(step.distance_m + step.length_m + 0.5, 0), 0.0, 1e-12) << name;
  }
  const auto stairs = std::get<StairsSpec>(resolve_terrain("stairs_0.20_45deg", kLibrary));
  EXPECT_EQ(stairs.riser_m, 0.20);
  EXPECT_NEAR(stairs.tread_m, 0.20, 1e-12);
  const auto oblique = std::get<StepSpec>(resolve_terrain("oblique_step_0.30_45deg", kLibrary));
  EXPECT_EQ(oblique.height_m, 0.30);
  EXPECT_NEAR(oblique.yaw_rad, -core::kPi / 4, 1e-12);
  // The right side (y < 0) reaches the edge first.
  core::Rng rng(1);
  HeightOracle oracle(generate_step(oblique, rng));
  EXPECT_NEAR(oracle.height_at(oblique.distance_m - 0.1, -0.23), 0.30, 1e-12);
  EXPECT_NEAR(oracle.height_at(oblique.distance_m - 0.1, 0.23), 0.0, 1e-12);
}

TEST(Library, WrongNameSuggestsTheClosest) {
  try {
    resolve_terrain("stpe_0.20", kLibrary);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'step_0.20'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(resolve_terrain("step_0.20", kLibrary / "nowhere"), core::InputError);
}

TEST(Library, KindMustBeTerrain) {
  const auto file = std::filesystem::temp_directory_path() / "crawlbench_library_kind.yaml";
  { std::ofstream(file) << "kind: controller\ntype: flat\n"; }
  EXPECT_THROW(load_terrain_file(file), core::ConfigError);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace crawlbench::terrain
