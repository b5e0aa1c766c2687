// Generation time per terrain type for a 10 m course (target: under 50 ms for every type but
// rubble, whose settling time is reported as is), and the cost of the height oracle.
#include <benchmark/benchmark.h>
#include <png.h>

#include <cmath>
#include <filesystem>

#include "core/config_reader.hpp"
#include "terrain/height_oracle.hpp"
#include "terrain/mesh_export.hpp"
#include "terrain/terrain_spec.hpp"

namespace crawlbench::terrain {
namespace {

TerrainSpec spec_of(const std::string& yaml) {
  return core::read_config_string(yaml, "bench.yaml", read_terrain_spec);
}

// Specs whose course is about 10 m long.
const std::vector<std::pair<std::string, std::string>>& cases() {
  static const std::vector<std::pair<std::string, std::string>> k = {
      {"flat", "type: flat\nlength_m: 10\n"},
      {"slope", "type: slope\nlength_m: 8\ninclination_deg: 10\ncross_slope_deg: 8\n"},
      {"step", "type: step\nheight_m: 0.3\nyaw_deg: -45\nlength_m: 6\n"},
      {"stairs", "type: stairs\ninclination_deg: 45\ncount: 40\n"},
      {"rubble", "type: rubble\nlength_m: 9\nfield_width_m: 3\ndensity: 0.3\n"},
      {"stepfield", "type: stepfield\ncolumns: 60\nrows: 20\n"},
      {"crossing_ramps", "type: crossing_ramps\ncolumns: 15\nrows: 6\n"},
      {"gap", "type: gap\nfar_length_m: 8\n"},
      {"rails", "type: rails\ncount: 9\nangle_deg: 45\n"},
      {"random_heightfield_smooth",
       "type: random_heightfield\nlength_m: 9\nfield_width_m: 3\ncell_m: 0.05\n"},
      {"random_heightfield_uniform",
       "type: random_heightfield\nnoise: uniform\nlength_m: 9\nfield_width_m: 3\ncell_m: 0.05\n"},
      {"composite",
       "type: composite\npieces:\n  - type: step\n  - type: stairs\n    count: 4\n"
       "  - type: stairs\n    count: 4\n    direction: down\n  - type: rails\n"},
  };
  return k;
}

void BM_Generate(benchmark::State& state, const std::string& yaml) {
  const TerrainSpec spec = spec_of(yaml);
  size_t triangles = 0;
  double length = 0;
  for (auto _ : state) {
    core::Rng rng(7);
    TerrainMesh mesh = generate_terrain(spec, rng);
    triangles = mesh.triangles.size();
    length = mesh.course_length_m;
    benchmark::DoNotOptimize(mesh);
  }
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["course_m"] = length;
}

// Files for the mesh and heightmap types: a flight of 30 stairs (about 10 m) exported as STL, and
// a 10 m x 3 m height PNG.
std::filesystem::path file_of(const char* name) {
  const auto dir = std::filesystem::temp_directory_path() / "crawlbench_terrain_bench";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  if (!std::filesystem::exists(path)) {
    core::Rng rng(1);
    const TerrainMesh mesh = generate_terrain(spec_of("type: stairs\ncount: 30\n"), rng);
    if (path.extension() == ".stl") export_mesh(mesh, path);
    if (path.extension() == ".png") {
      // A 10 m x 3 m digital elevation model at 5 cm: 201 x 61 samples of rolling ground.
      const int w = 201, h = 61;
      std::vector<png_uint_16> v(static_cast<size_t>(w) * h);
      for (int r = 0; r < h; ++r) {
        for (int c = 0; c < w; ++c) {
          v[static_cast<size_t>(r) * w + c] =
              static_cast<png_uint_16>(32767 + 30000 * std::sin(0.11 * c) * std::cos(0.17 * r));
        }
      }
      png_image image{};
      image.version = PNG_IMAGE_VERSION;
      image.width = w;
      image.height = h;
      image.format = PNG_FORMAT_LINEAR_Y;
      png_image_write_to_file(&image, path.c_str(), 0, v.data(), 0, nullptr);
    }
  }
  return path;
}

void BM_GenerateMesh(benchmark::State& state) {
  BM_Generate(state, "type: mesh\nfile: " + file_of("stairs.stl").string() + "\n");
}
void BM_GenerateHeightmap(benchmark::State& state) {
  BM_Generate(state, "type: heightmap\ncell_m: 0.05\nheight_scale_m: 0.3\nfile: " +
                         file_of("dem_10m.png").string() + "\n");
}
BENCHMARK(BM_GenerateMesh)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GenerateHeightmap)->Unit(benchmark::kMillisecond);

void BM_OracleBuild(benchmark::State& state) {
  core::Rng rng(7);
  const TerrainMesh mesh = generate_terrain(spec_of(cases()[9].second), rng);
  for (auto _ : state) benchmark::DoNotOptimize(HeightOracle(mesh));
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
}
BENCHMARK(BM_OracleBuild)->Unit(benchmark::kMillisecond);

// Queries as the oracle map source makes them: a 41 x 21 grid at 4 cm around the robot.
void BM_OracleQueries(benchmark::State& state, int type) {
  core::Rng rng(7);
  const TerrainMesh mesh = generate_terrain(spec_of(cases()[type].second), rng);
  const HeightOracle oracle(mesh);
  double x0 = 1.0;
  for (auto _ : state) {
    double sum = 0;
    for (int i = 0; i < 41; ++i) {
      for (int j = 0; j < 21; ++j) sum += oracle.height_at(x0 + 0.04 * i, -0.4 + 0.04 * j);
    }
    benchmark::DoNotOptimize(sum);
    x0 = x0 > 8 ? 1.0 : x0 + 0.01;
  }
  state.SetItemsProcessed(state.iterations() * 41 * 21);
}
BENCHMARK_CAPTURE(BM_OracleQueries, rubble, 4);
BENCHMARK_CAPTURE(BM_OracleQueries, random_heightfield, 9);
BENCHMARK_CAPTURE(BM_OracleQueries, stairs, 3);

const bool kRegistered = [] {
  for (const auto& [name, yaml] : cases()) {
    benchmark::RegisterBenchmark(("BM_Generate/" + name).c_str(), BM_Generate, yaml)
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace
}  // namespace crawlbench::terrain

BENCHMARK_MAIN();
