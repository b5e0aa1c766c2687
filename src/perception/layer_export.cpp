#include "perception/layer_export.hpp"

#include <png.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <vector>

#include "core/error.hpp"

namespace crawlbench::perception {

void write_layers_csv(const GridMap& map, std::span<const Layer> layers,
                      const std::filesystem::path& file) {
  std::ofstream out(file);
  if (!out) throw core::FileError("cannot write " + file.string());
  out << "x_m,y_m";
  for (Layer layer : layers) out << ',' << layer_name(layer);
  out << '\n';
  const GridGeometry& g = map.geometry();
  char buffer[64];
  for (int i = 0; i < g.size_x(); ++i) {
    for (int j = 0; j < g.size_y(); ++j) {
      std::snprintf(buffer, sizeof buffer, "%.4f,%.4f", g.cell_x(i), g.cell_y(j));
      out << buffer;
      for (Layer layer : layers) {
        const double v = map.layer(layer)(i, j);
        out << ',';
        if (std::isnan(v)) continue;
        if (std::isinf(v)) {
          out << (v < 0 ? "-inf" : "inf");
          continue;
        }
        std::snprintf(buffer, sizeof buffer, "%.6g", v);
        out << buffer;
      }
      out << '\n';
    }
  }
  if (!out) throw core::FileError("error while writing " + file.string());
}

namespace {

using Rgb = std::array<uint8_t, 3>;

/// Blue → cyan → green → yellow → red, t in [0, 1].
Rgb ramp(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double r = std::clamp(1.5 - std::abs(4.0 * t - 3.0), 0.0, 1.0);
  const double gr = std::clamp(1.5 - std::abs(4.0 * t - 2.0), 0.0, 1.0);
  const double b = std::clamp(1.5 - std::abs(4.0 * t - 1.0), 0.0, 1.0);
  return {static_cast<uint8_t>(255 * r), static_cast<uint8_t>(255 * gr),
          static_cast<uint8_t>(255 * b)};
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

void write_layer_png(const GridMap& map, Layer layer, const std::filesystem::path& file,
                     int pixels_per_cell, ColorRange range) {
  const GridGeometry& g = map.geometry();
  const LayerData& data = map.layer(layer);
  const int scale = std::max(1, pixels_per_cell);
  double lo = 0.0;
  double hi = 1.0;
  if (!is_mask_layer(layer)) {
    lo = std::numeric_limits<double>::infinity();
    hi = -std::numeric_limits<double>::infinity();
    for (Eigen::Index k = 0; k < data.size(); ++k) {
      const double v = data.data()[k];
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (range.min) lo = *range.min;
    if (range.max) hi = *range.max;
    if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0.0, hi = 1.0;
    if (hi - lo < 1e-9) hi = lo + 1e-9;
  }
  // Image rows: top row is the largest x; image columns: leftmost is the largest y.
  const int width = g.size_y() * scale;
  const int height = g.size_x() * scale;
  std::vector<uint8_t> pixels(static_cast<size_t>(width) * height * 3);
  for (int row = 0; row < height; ++row) {
    const int i = g.size_x() - 1 - row / scale;
    for (int col = 0; col < width; ++col) {
      const int j = g.size_y() - 1 - col / scale;
      const double v = data(i, j);
      const Rgb c = std::isfinite(v) ? ramp((v - lo) / (hi - lo)) : Rgb{128, 128, 128};
      std::copy(c.begin(), c.end(), pixels.begin() + (static_cast<size_t>(row) * width + col) * 3);
    }
  }
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(file.string().c_str(), "wb"));
  if (!f) throw core::FileError("cannot write " + file.string());
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, nullptr);
    throw core::FileError("libpng could not start writing " + file.string());
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw core::FileError("libpng failed writing " + file.string());
  }
  png_init_io(png, f.get());
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int row = 0; row < height; ++row) {
    png_write_row(png, pixels.data() + static_cast<size_t>(row) * width * 3);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
}

void write_map_debug(const GridMap& map, const std::filesystem::path& directory,
                     std::string_view stem, int pixels_per_cell) {
  const std::string base(stem);
  write_layers_csv(map, kAllLayers, directory / (base + ".csv"));
  ColorRange heights;
  for (Layer layer : {Layer::kElevation, Layer::kMedian, Layer::kDilated, Layer::kReference}) {
    const LayerData& data = map.layer(layer);
    for (Eigen::Index k = 0; k < data.size(); ++k) {
      const double v = data.data()[k];
      if (!std::isfinite(v)) continue;
      heights.min = std::min(heights.min.value_or(v), v);
      heights.max = std::max(heights.max.value_or(v), v);
    }
  }
  for (Layer layer : kAllLayers) {
    const bool is_height =
        layer != Layer::kGaussDiff && layer != Layer::kReferenceDiff && !is_mask_layer(layer);
    write_layer_png(map, layer, directory / (base + "_" + std::string(layer_name(layer)) + ".png"),
                    pixels_per_cell, is_height ? heights : ColorRange{});
  }
}

}  // namespace crawlbench::perception
