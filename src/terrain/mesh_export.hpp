#pragma once
/// Writing terrains for people to look at: meshes through assimp's exporters (OBJ, STL, PLY)
/// and a top-down 16-bit grey PNG of the heights.

#include <filesystem>

#include "terrain/terrain_mesh.hpp"

namespace crawlbench::terrain {

/// Writes the static mesh and the loose pieces (at their start poses) to `file`; the format
/// follows the extension: .obj, .stl (binary), .ply (binary) or .dae (Collada). Throws
/// core::FileError.
void export_mesh(const TerrainMesh& mesh, const std::filesystem::path& file);

/// The height range a PNG written by write_height_png spans.
struct HeightImage {
  int width = 0;         ///< pixels along x
  int height = 0;        ///< pixels along y (row 0 at the largest y)
  double min_z_m = 0.0;  ///< height of grey 0
  double max_z_m = 0.0;  ///< height of grey 65535
  double cell_m = 0.0;   ///< pixel size
};

/// Writes a top-down height image of the static mesh over its x-y bounds: one pixel per
/// cell_m, grey linear in z from the lowest to the highest height (0 where no surface).
/// Throws core::FileError.
HeightImage write_height_png(const TerrainMesh& mesh, const std::filesystem::path& file,
                             double cell_m = 0.02);

}  // namespace crawlbench::terrain
