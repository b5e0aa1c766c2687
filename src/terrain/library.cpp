#include "terrain/library.hpp"

#include <algorithm>
#include <cstdlib>

#include "core/text.hpp"

namespace crawlbench::terrain {

namespace fs = std::filesystem;

fs::path default_library_directory() {
  if (const char* env = std::getenv("CRAWLBENCH_TERRAINS"); env && *env) return env;
  std::error_code ec;
  if (fs::is_directory("terrains", ec)) return fs::absolute("terrains");
  return CRAWLBENCH_TERRAIN_LIBRARY;
}

std::vector<std::string> library_names(const fs::path& directory) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(directory, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") {
      names.push_back(entry.path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

TerrainSpec load_terrain_file(const fs::path& file) {
  return core::read_config_file(file, [](const core::ConfigNode& root) {
    static const std::vector<std::string> kKinds = {"terrain"};
    std::string kind = "terrain";
    root.read_choice("kind", kind, kKinds);
    return read_terrain_spec(root);
  });
}

TerrainSpec resolve_terrain(std::string_view name, const fs::path& directory) {
  const fs::path file = directory / (std::string(name) + ".yaml");
  std::error_code ec;
  if (fs::is_regular_file(file, ec)) return load_terrain_file(file);
  const std::vector<std::string> names = library_names(directory);
  std::string message = "unknown terrain '" + std::string(name) + "' in " + directory.string();
  if (names.empty()) {
    message += " (no terrain files there)";
  } else if (auto close = core::closest_match(name, names)) {
    message += "; did you mean '" + *close + "'?";
  } else {
    message += "; the library has: " + core::join(names, ", ");
  }
  throw core::InputError(message);
}

TerrainSpec resolve_terrain_argument(const std::string& argument, const fs::path& directory) {
  std::error_code ec;
  const fs::path path(argument);
  if (path.has_extension() && (path.extension() == ".yaml" || path.extension() == ".yml")) {
    if (!fs::is_regular_file(path, ec)) {
      throw core::FileError("terrain file '" + argument + "' does not exist");
    }
    return load_terrain_file(path);
  }
  return resolve_terrain(argument, directory);
}

}  // namespace crawlbench::terrain
