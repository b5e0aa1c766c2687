#pragma once
/// Writing map layers for debugging (like Fig. 5 of Kanazawa et al. 2025): CSV and PNG.

#include <filesystem>
#include <optional>
#include <span>
#include <string_view>

#include "perception/grid_map.hpp"

namespace crawlbench::perception {

/// Writes one row per cell: `x_m,y_m,<layer name>,...` (cell centres in B), rows ordered by
/// x then y. Cells without data are written as empty fields; −∞ as "-inf". Throws
/// core::FileError when the file cannot be written.
void write_layers_csv(const GridMap& map, std::span<const Layer> layers,
                      const std::filesystem::path& file);

/// Colour range of a PNG; unset bounds are taken from the layer's finite values.
struct ColorRange {
  std::optional<double> min;
  std::optional<double> max;
};

/// Writes one layer as an RGB PNG seen from above: +x (forward) points up, +y (left) points
/// left, `pixels_per_cell` pixels per cell. Heights use a blue→red ramp over `range`; masks are
/// blue = 0, red = 1 as in Fig. 5; cells without data are grey. Throws core::FileError.
void write_layer_png(const GridMap& map, Layer layer, const std::filesystem::path& file,
                     int pixels_per_cell = 8, ColorRange range = {});

/// Writes every layer of a map for debugging: `<directory>/<stem>.csv` (all layers) and
/// `<directory>/<stem>_<layer>.png` for each layer. Heights share one colour range (that of
/// h_elev, h_med, h_dil and h_ref together) so the PNGs compare; differences use their own.
void write_map_debug(const GridMap& map, const std::filesystem::path& directory,
                     std::string_view stem, int pixels_per_cell = 8);

}  // namespace crawlbench::perception
