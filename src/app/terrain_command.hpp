#pragma once
/// `crawlbench terrain export SPEC --out FILE.{obj,stl,ply} [--png FILE]`: generates a terrain
/// (a YAML file or a library name) and writes it for MeshLab or Blender, and optionally a
/// top-down 16-bit height image.

#include <CLI/CLI.hpp>

#include "app/commands.hpp"

namespace crawlbench::app {

void add_terrain_command(CLI::App& app, CommandResult& result);

}  // namespace crawlbench::app
