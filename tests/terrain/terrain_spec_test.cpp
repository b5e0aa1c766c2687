#include "terrain/terrain_spec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "mesh_checks.hpp"

namespace crawlbench::terrain {
namespace {

TerrainSpec read(std::string_view text) {
  return core::read_config_string(text, "spec.yaml", read_terrain_spec);
}

// The message of the ConfigError thrown by reading `text` ("" if none).
std::string error_of(std::string_view text) {
  try {
    read(text);
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(TerrainSpec, DefaultsOfEveryStruct) {
  const StairsSpec stairs;
  EXPECT_EQ(stairs.riser_m, 0.20);
  EXPECT_EQ(stairs.count, 5);
  const StepSpec step;
  EXPECT_TRUE(step.up);
  EXPECT_EQ(step.yaw_rad, 0.0);
  const auto spec = read("type: stairs\n");
  ASSERT_TRUE(std::holds_alternative<StairsSpec>(spec));
  EXPECT_EQ(std::get<StairsSpec>(spec).tread_m, stairs.tread_m);
}

TEST(TerrainSpec, TypeChoosesTheAlternative) {
  EXPECT_TRUE(std::holds_alternative<FlatSpec>(read("type: flat\nlength_m: 5\n")));
  EXPECT_TRUE(std::holds_alternative<RubbleSpec>(read("type: rubble\n")));
  EXPECT_TRUE(std::holds_alternative<CrossingRampsSpec>(read("type: crossing_ramps\n")));
  const auto spec = read(
      "kind: terrain\ntype: step\nheight_m: 0.3\nyaw_deg: -45\n"
      "direction: down\n");
  ASSERT_TRUE(std::holds_alternative<StepSpec>(spec));
  const StepSpec& step = std::get<StepSpec>(spec);
  EXPECT_EQ(step.height_m, 0.3);
  EXPECT_NEAR(step.yaw_rad, -core::kPi / 4, 1e-12);
  EXPECT_FALSE(step.up);
  EXPECT_EQ(terrain_type_name(spec), "step");
}

TEST(TerrainSpec, InclinationGivesTheTread) {
  const auto spec = read("type: stairs\nriser_m: 0.2\ninclination_deg: 45\n");
  EXPECT_NEAR(std::get<StairsSpec>(spec).tread_m, 0.20, 1e-12);
  EXPECT_NE(error_of("type: stairs\ntread_m: 0.3\ninclination_deg: 45\n").find("not both"),
            std::string::npos);
}

TEST(TerrainSpec, RejectsBadValuesWithKeyPath) {
  EXPECT_NE(error_of("type: step\nheight_m: -0.2\n").find("height_m"), std::string::npos);
  EXPECT_NE(error_of("type: stairs\ntread_m: 0\n").find("tread_m"), std::string::npos);
  EXPECT_NE(error_of("type: stairs\ncount: 0\n").find("count"), std::string::npos);
  EXPECT_NE(error_of("type: composite\npieces: []\n").find("pieces"), std::string::npos);
  EXPECT_NE(error_of("type: rubble\ndensity: 1.5\n").find("density"), std::string::npos);
  EXPECT_NE(error_of("type: rubble\nsize_min_m: 0.3\nsize_max_m: 0.2\n").find("size_max_m"),
            std::string::npos);
  EXPECT_NE(error_of("type: rubble\nloose_max_mass_kg: 1001\n").find("loose_max_mass_kg"),
            std::string::npos);
  EXPECT_NE(error_of("type: rubble\nloose_fraction: 0.3\n").find("unknown key"), std::string::npos);
  const auto rubble = std::get<RubbleSpec>(read("type: rubble\nloose_max_mass_kg: 0\n"));
  EXPECT_EQ(rubble.loose_max_mass_kg, 0.0);
  EXPECT_EQ(rubble.material_density_kg_m3, 2400.0);
  EXPECT_NE(error_of("type: mesh\nfile: nowhere.stl\n").find("nowhere.stl"), std::string::npos);
  EXPECT_NE(error_of("type: mesh\nfile: nowhere.stl\npose: []\n").find("pose"), std::string::npos);
  EXPECT_NE(error_of("type: stairs\nnosing_m: 0.4\n").find("nosing_m"), std::string::npos);
  // A piece's key path names the element.
  const std::string e = error_of(
      "type: composite\npieces:\n  - type: flat\n  - type: step\n"
      "    height_m: 0\n");
  EXPECT_NE(e.find("pieces[1].height_m"), std::string::npos) << e;
}

TEST(TerrainSpec, UnknownTypeAndKeyGetSuggestions) {
  EXPECT_NE(error_of("type: stair\n").find("stairs"), std::string::npos);
  EXPECT_NE(error_of("type: step\nheigth_m: 0.2\n").find("height_m"), std::string::npos);
  EXPECT_NE(error_of("height_m: 0.2\n").find("type"), std::string::npos);
}

TEST(TerrainSpec, CompositeReadsPiecesInOrder) {
  const auto spec = read(
      "type: composite\npieces:\n  - type: step\n    height_m: 0.1\n  - type: stairs\n"
      "  - type: flat\n");
  const auto& composite = std::get<CompositeSpec>(spec);
  ASSERT_EQ(composite.pieces.size(), 3u);
  EXPECT_TRUE(std::holds_alternative<StepSpec>(composite.pieces[0]));
  EXPECT_TRUE(std::holds_alternative<StairsSpec>(composite.pieces[1]));
  EXPECT_NE(error_of("type: composite\npieces:\n  - type: composite\n").find("composite"),
            std::string::npos);
}

TEST(TerrainSpec, CatalogListsEveryType) {
  const auto entries = catalog();
  EXPECT_EQ(entries.size(), 13u);
  for (const auto& e : entries) {
    EXPECT_EQ(e.category, "terrain");
    EXPECT_NO_THROW(read(
        "type: " + e.name +
        (e.name == "composite" ? "\npieces: [{type: flat}]\n"
         : e.name == "mesh" || e.name == "heightmap"
             ? (e.name == "mesh" ? "\nfile: " CRAWLBENCH_SOURCE_DIR "/CMakeLists.txt\n"
                                 : "\nfile: " CRAWLBENCH_SOURCE_DIR "/terrains/data/hill_dem.csv\n")
             : "\n")))
        << e.name;
  }
}

}  // namespace
}  // namespace crawlbench::terrain
