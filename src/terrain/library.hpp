#pragma once
/// The terrain library: a folder of named specs, one YAML file per terrain (`kind: terrain` plus
/// the spec's keys), usable by name ("step_0.20" is <folder>/step_0.20.yaml).

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "terrain/terrain_spec.hpp"

namespace crawlbench::terrain {

/// The library folder: $CRAWLBENCH_TERRAINS if set, else ./terrains if it exists, else the
/// source tree's terrains/ folder this build was made from.
std::filesystem::path default_library_directory();

/// The names of the terrains in a library folder, sorted.
std::vector<std::string> library_names(const std::filesystem::path& directory);

/// Reads one terrain file (its `kind`, if given, must be `terrain`). Throws core::ConfigError.
TerrainSpec load_terrain_file(const std::filesystem::path& file);

/// The spec of a named terrain in the library. An unknown name throws core::InputError that
/// lists the closest names ("did you mean ...").
TerrainSpec resolve_terrain(std::string_view name, const std::filesystem::path& directory);

/// A spec given either as a path to a YAML file or as a library name.
TerrainSpec resolve_terrain_argument(const std::string& argument,
                                     const std::filesystem::path& directory);

}  // namespace crawlbench::terrain
