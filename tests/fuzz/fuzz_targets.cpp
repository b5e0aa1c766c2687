// The target table, the seed corpora and the scratch folder shared by the bodies.
#include "fuzz/fuzz_targets.hpp"

#include <stdlib.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "analysis/aggregate.hpp"
#include "analysis/gate.hpp"
#include "batch/records.hpp"
#include "batch/suite.hpp"
#include "core/rng.hpp"
#include "terrain/library.hpp"
#include "terrain/mesh_export.hpp"
#include "terrain/terrain_spec.hpp"

namespace crawlbench::fuzz {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Removes the scratch folder when the process ends normally.
struct ScratchDirectory {
  fs::path path;
  ScratchDirectory() {
    std::string pattern = (fs::temp_directory_path() / "crawlbench-fuzz-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error("cannot make a scratch folder " + pattern);
    }
    path = pattern;
  }
  ~ScratchDirectory() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// Every regular file under `dir` (recursively) whose extension is one of `extensions`, in
// path order, named by its path relative to `source`.
void add_files(std::vector<SeedInput>& seeds, const fs::path& source, const std::string& dir,
               const std::vector<std::string>& extensions) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(source / dir, ec)) return;
  for (const auto& entry : fs::recursive_directory_iterator(source / dir)) {
    if (!entry.is_regular_file()) continue;
    if (std::find(extensions.begin(), extensions.end(), entry.path().extension().string()) !=
        extensions.end()) {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files) {
    seeds.push_back({fs::relative(file, source).string(), read_file_bytes(file)});
  }
}

// The data folders of the tests: tests/*/data.
std::vector<std::string> test_data_dirs(const fs::path& source) {
  std::vector<std::string> dirs;
  for (const auto& entry : fs::directory_iterator(source / "tests")) {
    if (fs::is_directory(entry.path() / "data")) {
      dirs.push_back(fs::relative(entry.path() / "data", source).string());
    }
  }
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

std::vector<SeedInput> config_seeds(const fs::path& source) {
  std::vector<SeedInput> seeds;
  for (const char* dir : {"configs", "terrains", "assets"})
    add_files(seeds, source, dir, {".yaml"});
  for (const std::string& dir : test_data_dirs(source)) add_files(seeds, source, dir, {".yaml"});
  return seeds;
}

std::vector<SeedInput> robot_seeds(const fs::path& source) {
  std::vector<SeedInput> seeds;
  add_files(seeds, source, "assets", {".yaml", ".urdf"});
  // robot.yaml with the URDF it names, in the body's two-part form.
  const std::string yaml = read_file_bytes(source / "assets/crawler/robot.yaml");
  const std::string urdf = read_file_bytes(source / "assets/crawler/crawler.urdf");
  seeds.push_back({"assets/crawler/robot.yaml+crawler.urdf", yaml + '\0' + urdf});
  return seeds;
}

// A small terrain of the library (a step), as meshes and height images are made of it.
terrain::TerrainMesh step_terrain(const fs::path& source) {
  core::Rng rng(1);
  return terrain::generate_terrain(terrain::load_terrain_file(source / "terrains/step_0.20.yaml"),
                                   rng);
}

std::vector<SeedInput> mesh_seeds(const fs::path& source) {
  std::vector<SeedInput> seeds;
  const std::vector<std::string> formats = {".stl", ".obj", ".ply", ".dae"};
  add_files(seeds, source, "assets", formats);
  add_files(seeds, source, "terrains", formats);
  // The library's step exported by `crawlbench terrain export` in each format it writes
  // (binary STL and PLY, OBJ, Collada), and as ASCII STL.
  const terrain::TerrainMesh mesh = step_terrain(source);
  for (const std::string& format : formats) {
    const fs::path file = scratch_directory() / ("seed_step" + format);
    terrain::export_mesh(mesh, file);
    seeds.push_back({"terrains/step_0.20.yaml exported as " + format, read_file_bytes(file)});
  }
  std::ostringstream ascii;
  ascii << "solid step\n";
  for (const auto& t : mesh.triangles) {
    ascii << " facet normal 0 0 1\n  outer loop\n";
    for (uint32_t i : t) {
      const core::Vec3& v = mesh.vertices_W[i];
      ascii << "   vertex " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    }
    ascii << "  endloop\n endfacet\n";
  }
  ascii << "endsolid step\n";
  seeds.push_back({"terrains/step_0.20.yaml as ASCII STL", ascii.str()});
  return seeds;
}

std::vector<SeedInput> heightmap_seeds(const fs::path& source) {
  std::vector<SeedInput> seeds;
  add_files(seeds, source, "terrains", {".csv", ".png"});
  for (const std::string& dir : test_data_dirs(source))
    add_files(seeds, source, dir, {".csv", ".png"});
  // The library's step as `crawlbench terrain export` draws its height image (16-bit grey).
  const fs::path file = scratch_directory() / "seed_step.png";
  terrain::write_height_png(step_terrain(source), file, 0.25);
  seeds.push_back({"terrains/step_0.20.yaml height image", read_file_bytes(file)});
  return seeds;
}

// A small results folder's files, written by the harness's own writers from the trials of
// the default suite (outcomes made up: the physics is not needed to read results).
std::vector<SeedInput> results_seeds(const fs::path& source) {
  std::vector<SeedInput> seeds;
  for (const std::string& dir : test_data_dirs(source)) {
    add_files(seeds, source, dir, {".json", ".jsonl"});
  }
  const batch::SuiteSpec suite = batch::read_suite_file(source / "configs/suites/default.yaml");
  std::vector<json> records;
  const batch::Outcome outcomes[] = {batch::Outcome::kSuccess, batch::Outcome::kTippedOver,
                                     batch::Outcome::kSuccess, batch::Outcome::kStuck};
  size_t n = 0;
  for (size_t s = 0; s < suite.scenarios.size() && s < 2; ++s) {
    for (uint64_t index = 0; index < 2; ++index, ++n) {
      const batch::Trial trial =
          batch::make_trial(suite, {s, index, batch::trial_id(suite.scenarios[s].name, index)});
      batch::TrialResult result;
      result.outcome = outcomes[n % 4];
      result.metrics.sim_time_s = 10.0 + double(n);
      result.metrics.max_tilt_rad = 0.1 * double(n + 1);
      result.metrics.hull_collisions = int(n % 2);
      result.wall_time_s = 1.5;
      records.push_back(batch::trial_record(trial, result));
    }
  }
  records.push_back(batch::unresolved_trial_record(suite.name, suite.scenarios[0].name, 7, 7,
                                                   "drawn values broke a rule"));
  std::string lines;
  for (const json& r : records) lines += batch::record_line(r);
  seeds.push_back({"trials.jsonl (configs/suites/default.yaml)", lines});
  json summary = analysis::summarize(records, {}, batch::StatisticsConfig{});
  summary["context"] = {{"suite", suite.name}, {"suite_hash", suite.hash}};
  seeds.push_back({"summary.json (configs/suites/default.yaml)", summary.dump(2)});
  const analysis::GateRun run = analysis::gate_run_from_records(summary["context"], records);
  seeds.push_back(
      {"baseline.json (configs/suites/default.yaml)", analysis::baseline_json(run).dump(2)});
  return seeds;
}

// Every `{...}` code span of the protocol's description: the messages and replies it shows.
std::vector<SeedInput> external_reply_seeds(const fs::path& source) {
  std::vector<SeedInput> seeds;
  const std::string readme = read_file_bytes(source / "src/hosting/README.md");
  size_t at = 0;
  for (;;) {
    const size_t begin = readme.find("`{", at);
    if (begin == std::string::npos) break;
    const size_t end = readme.find('`', begin + 1);
    if (end == std::string::npos) break;
    std::string span = readme.substr(begin + 1, end - begin - 1);
    // The tick reply's placeholders as numbers: a reply the controller accepts.
    if (const size_t p = span.find("[lf,lb,rf,rb]"); p != std::string::npos) {
      span.replace(p, 13, "[0.1,-0.2,0.3,-0.4]");
    }
    seeds.push_back({"src/hosting/README.md span " + std::to_string(seeds.size()), span});
    at = end + 1;
  }
  return seeds;
}

}  // namespace

const std::vector<Target>& targets() {
  static const std::vector<Target> table = {
      {"config", config_body, config_seeds},
      {"robot", robot_body, robot_seeds},
      {"mesh", mesh_body, mesh_seeds},
      {"heightmap", heightmap_body, heightmap_seeds},
      {"results", results_body, results_seeds},
      {"external_reply", external_reply_body, external_reply_seeds},
  };
  return table;
}

const Target* find_target(std::string_view name) {
  for (const Target& t : targets()) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

const fs::path& scratch_directory() {
  static const ScratchDirectory scratch;
  return scratch.path;
}

fs::path write_scratch_file(const std::string& name, std::string_view bytes) {
  const fs::path file = scratch_directory() / name;
  fs::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out.flush()) throw std::runtime_error("cannot write " + file.string());
  return file;
}

void note_refusal(const std::exception& error) {
  static const bool verbose = std::getenv("CRAWLBENCH_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "refused: %s\n", error.what());
}

std::string read_file_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

}  // namespace crawlbench::fuzz
