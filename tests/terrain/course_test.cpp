// Geometry checks that every terrain type must pass: no degenerate triangles, closed solids with
// outward normals, the oracle agreeing with a downward ray cast at 10,000 random points, a ground
// plane at least 3 m around the course, and determinism.
#include "terrain/course.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "mesh_checks.hpp"

namespace crawlbench::terrain {
namespace {

struct Case {
  const char* name;
  const char* yaml;
};

// Every type, with the variants that build different geometry (up/down, oblique, nosing...).
const Case kCases[] = {
    {"flat", "type: flat\n"},
    {"slope_up", "type: slope\ninclination_deg: 20\n"},
    {"slope_down", "type: slope\ninclination_deg: -15\n"},
    {"cross_slope", "type: slope\ninclination_deg: 10\ncross_slope_deg: 12\n"},
    {"step_up", "type: step\nheight_m: 0.3\n"},
    {"step_oblique", "type: step\nheight_m: 0.3\nyaw_deg: -45\n"},
    {"step_down_oblique", "type: step\nheight_m: 0.2\nyaw_deg: 30\ndirection: down\n"},
    {"stairs_up", "type: stairs\nriser_m: 0.2\ninclination_deg: 45\ncount: 6\n"},
    {"stairs_nosing", "type: stairs\nnosing_m: 0.03\n"},
    {"stairs_down", "type: stairs\ndirection: down\nnosing_m: 0.02\n"},
    {"rubble", "type: rubble\ndensity: 0.25\nlength_m: 2\nfield_width_m: 2\n"},
    {"stepfield_flat", "type: stepfield\n"},
    {"stepfield_hill", "type: stepfield\nlayout: hill\n"},
    {"stepfield_diagonal", "type: stepfield\nlayout: diagonal_hill\ncolumns: 7\n"},
    {"crossing_ramps", "type: crossing_ramps\n"},
    {"gap", "type: gap\n"},
    {"rails", "type: rails\nangle_deg: 60\n"},
    {"heightfield_uniform", "type: random_heightfield\nnoise: uniform\ncell_m: 0.1\n"},
    {"heightfield_smooth", "type: random_heightfield\nnoise: smooth\ncell_m: 0.1\n"},
    {"heightmap", "type: heightmap\nfile: " CRAWLBENCH_SOURCE_DIR "/terrains/data/hill_dem.csv\n"},
    {"composite",
     "type: composite\npieces:\n  - type: stairs\n    count: 3\n  - type: stairs\n"
     "    count: 4\n    direction: down\n  - type: gap\n  - type: step\n    direction: down\n"},
};

TerrainMesh generate(const char* yaml, uint64_t seed) {
  const TerrainSpec spec = core::read_config_string(yaml, "case.yaml", read_terrain_spec);
  core::Rng rng(seed);
  return generate_terrain(spec, rng);
}

class EveryType : public ::testing::TestWithParam<Case> {};

TEST_P(EveryType, NoDegenerateTriangles) {
  const TerrainMesh mesh = generate(GetParam().yaml, 1);
  ASSERT_FALSE(mesh.triangles.empty());
  testing::expect_no_degenerate_triangles(mesh);
}

TEST_P(EveryType, ClosedSolidsWithOutwardNormals) {
  testing::expect_closed_outward_solids(generate(GetParam().yaml, 1));
}

TEST_P(EveryType, OracleAgreesWithDownwardRayCast) {
  const TerrainMesh mesh = generate(GetParam().yaml, 1);
  int mismatches = -1;
  const double worst = testing::oracle_vs_ray_cast(mesh, 10000, 99, &mismatches);
  EXPECT_EQ(mismatches, 0);
  EXPECT_LE(worst, 1e-3);
}

TEST_P(EveryType, GroundExtendsAroundTheCourse) {
  const TerrainMesh mesh = generate(GetParam().yaml, 1);
  HeightOracle oracle(mesh);
  const double L = mesh.course_length_m;
  const double w = mesh.course_half_width_m;
  EXPECT_GT(L, 0.0);
  for (double x : {-3.0 - 2.9, -3.0, 0.0, L * 0.5, L + 3.0, L + 5.9}) {
    for (double y : {-(w + 2.9), 0.0, w + 2.9}) {
      EXPECT_TRUE(std::isfinite(oracle.height_at(x, y))) << x << ", " << y;
      EXPECT_GE(oracle.height_at(x, y), -1e-12);
    }
  }
  // Flat ground where the robot starts and beyond the end: the ground plane or a support.
  EXPECT_NEAR(oracle.height_at(-0.5, 0.2), oracle.height_at(-2.5, -0.3), 1e-12);
  EXPECT_NEAR(oracle.height_at(L + 0.5, 0.2), oracle.height_at(L + 2.9, -0.3), 1e-12);
}

TEST_P(EveryType, SameSeedSameBytes) {
  const TerrainMesh a = generate(GetParam().yaml, 42);
  const TerrainMesh b = generate(GetParam().yaml, 42);
  ASSERT_EQ(a.vertices_W.size(), b.vertices_W.size());
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  EXPECT_EQ(std::memcmp(a.vertices_W.data(), b.vertices_W.data(),
                        a.vertices_W.size() * sizeof(core::Vec3)),
            0);
  EXPECT_EQ(std::memcmp(a.triangles.data(), b.triangles.data(),
                        a.triangles.size() * sizeof(a.triangles[0])),
            0);
  EXPECT_EQ(a.description, b.description);
}

INSTANTIATE_TEST_SUITE_P(Terrain, EveryType, ::testing::ValuesIn(kCases),
                         [](const auto& test_case) { return std::string(test_case.param.name); });

TEST(Course, PiecesFollowEachOtherAtTheirLevels) {
  // Up 3 x 0.2, down 4 x 0.2: the course ends 0.2 m below the start, so the start is raised.
  const TerrainMesh mesh = generate(
      "type: composite\npieces:\n  - type: stairs\n    count: 3\n    tread_m: 0.3\n"
      "    distance_m: 1\n    landing_m: 1\n  - type: stairs\n    count: 4\n    tread_m: 0.3\n"
      "    distance_m: 1\n    landing_m: 1\n    direction: down\n",
      1);
  HeightOracle oracle(mesh);
  EXPECT_NEAR(oracle.height_at(-1.0, 0), 0.2, 1e-12);                      // start, raised by 0.2
  EXPECT_NEAR(oracle.height_at(2.5, 0), 0.2 + 0.6, 1e-12);                 // top landing of piece 1
  const double piece2 = 1.0 + 2 * 0.3 + 1.0;                               // where piece 2 starts
  EXPECT_NEAR(oracle.height_at(piece2 + 0.5, 0), 0.8, 1e-12);              // before going down
  EXPECT_NEAR(oracle.height_at(piece2 + 1.15, 0), 0.6, 1e-12);             // first tread down
  EXPECT_NEAR(oracle.height_at(mesh.course_length_m + 1, 0), 0.0, 1e-12);  // the foot
  EXPECT_NEAR(mesh.course_length_m, 2 * piece2 + 0.3, 1e-12);
}

}  // namespace
}  // namespace crawlbench::terrain
