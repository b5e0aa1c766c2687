#include "app/terrain_command.hpp"

#include <cstdio>
#include <iostream>
#include <memory>

#include "terrain/library.hpp"
#include "terrain/mesh_export.hpp"

namespace crawlbench::app {
namespace {

struct ExportOptions {
  std::string spec;
  std::string out;
  std::string png;
  std::string library;
  uint64_t seed = 0;
  double cell_m = 0.02;
};

void run_export(const ExportOptions& o) {
  const std::filesystem::path library =
      o.library.empty() ? terrain::default_library_directory() : std::filesystem::path(o.library);
  const terrain::TerrainSpec spec = terrain::resolve_terrain_argument(o.spec, library);
  // The same stream a trial with this seed would use for its terrain.
  core::Rng rng = core::Rng(o.seed).stream("terrain");
  const terrain::TerrainMesh mesh = terrain::generate_terrain(spec, rng);
  if (!o.out.empty()) {
    terrain::export_mesh(mesh, o.out);
    std::cout << "wrote " << o.out << ": " << mesh.description << "; " << mesh.triangles.size()
              << " triangles, " << mesh.loose_pieces.size() << " loose pieces, course "
              << mesh.course_length_m << " m long\n";
  }
  if (!o.png.empty()) {
    const terrain::HeightImage image = terrain::write_height_png(mesh, o.png, o.cell_m);
    std::cout << "wrote " << o.png << ": " << image.width << " x " << image.height << " px at "
              << image.cell_m << " m/px (row 0 at +y); grey 0 = " << image.min_z_m
              << " m, 65535 = " << image.max_z_m << " m\n";
  }
}

}  // namespace

void add_terrain_command(CLI::App& app, CommandResult& result) {
  CLI::App* command = app.add_subcommand("terrain", "Generate and inspect terrains");
  command->require_subcommand(1);
  auto options = std::make_shared<ExportOptions>();
  CLI::App* exporter = command->add_subcommand(
      "export",
      "Generate a terrain (a YAML spec file or a library name such as step_0.20) and write it "
      "as a mesh (.obj, .stl or .ply) and/or a top-down 16-bit height PNG");
  exporter->add_option("spec", options->spec, "terrain YAML file or library name")->required();
  exporter->add_option("--out", options->out, "mesh file to write: .obj, .stl or .ply");
  exporter->add_option("--png", options->png, "height image to write (16-bit grey PNG)");
  exporter->add_option("--seed", options->seed, "seed of the terrain's random stream")
      ->capture_default_str();
  exporter->add_option("--cell", options->cell_m, "PNG pixel size in metres")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  exporter->add_option("--terrains", options->library,
                       "library folder (default: $CRAWLBENCH_TERRAINS, ./terrains or the "
                       "source tree's)");
  exporter->callback([options, &result] {
    if (options->out.empty() && options->png.empty()) {
      throw CLI::ValidationError("--out/--png", "give --out FILE and/or --png FILE");
    }
    run_export(*options);
    result.exit_code = core::ExitCode::kOk;
  });
}

}  // namespace crawlbench::app
