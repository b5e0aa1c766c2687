// The `crawlbench terrain export` command, run in process through CLI11 (the command file
// src/app/terrain_command.cpp is compiled into this test until the app wires it in).
#include "app/terrain_command.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "terrain/terrain_spec.hpp"

namespace crawlbench::app {
namespace {

namespace fs = std::filesystem;

int run(std::vector<std::string> args) {
  CLI::App app("test");
  CommandResult result;
  add_terrain_command(app, result);
  std::vector<const char*> argv = {"crawlbench"};
  for (const auto& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    return 2;
  } catch (const core::InputError& e) {
    return 2;
  }
  return static_cast<int>(result.exit_code);
}

TEST(TerrainCommand, ExportsLibraryTerrainAsMeshAndPng) {
  const fs::path dir = fs::temp_directory_path() / "crawlbench_terrain_command_test";
  fs::create_directories(dir);
  const std::string library = CRAWLBENCH_SOURCE_DIR "/terrains";
  EXPECT_EQ(run({"terrain", "export", "stairs_0.20_45deg", "--out", (dir / "s.stl").string(),
                 "--png", (dir / "s.png").string(), "--terrains", library}),
            0);
  EXPECT_GT(fs::file_size(dir / "s.stl"), 1000u);
  EXPECT_GT(fs::file_size(dir / "s.png"), 100u);
  // A YAML file path works too.
  EXPECT_EQ(run({"terrain", "export", library + "/rubble_light.yaml", "--out",
                 (dir / "r.obj").string(), "--seed", "3"}),
            0);
  EXPECT_GT(fs::file_size(dir / "r.obj"), 1000u);
  // Errors: an unknown name, no output, an unknown extension.
  EXPECT_EQ(run({"terrain", "export", "stairs_0.2", "--out", (dir / "x.obj").string(), "--terrains",
                 library}),
            2);
  EXPECT_EQ(run({"terrain", "export", "step_0.20", "--terrains", library}), 2);
  EXPECT_EQ(run({"terrain", "export", "step_0.20", "--out", (dir / "x.dxf").string(), "--terrains",
                 library}),
            2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace crawlbench::app
