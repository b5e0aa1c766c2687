#pragma once
/// 8-bit RGB images for pictures and video frames: drawing helpers, PNG encoding (libpng) and
/// base64 for embedding in HTML. Pixel (0, 0) is the top-left corner; rows run downwards.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace crawlbench::report {

using Rgb = std::array<uint8_t, 3>;

/// A width x height RGB image, row-major, 3 bytes per pixel.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;  ///< (height x width x 3), set by the renderer or painter

  RgbImage() = default;
  RgbImage(int w, int h, Rgb fill = {255, 255, 255});
  Rgb at(int x, int y) const;
  void set(int x, int y, Rgb c);  ///< ignores pixels outside the image
  /// Blends `c` over the pixel with opacity alpha in [0, 1] (outside the image: ignored).
  void blend(int x, int y, Rgb c, double alpha);
};

/// A filled disc of radius r pixels centred at (cx, cy) (pixel coordinates, may be fractional).
void fill_disc(RgbImage& image, double cx, double cy, double r, Rgb c);
/// A line of the given width in pixels from (x0, y0) to (x1, y1), drawn as discs.
void draw_line(RgbImage& image, double x0, double y0, double x1, double y1, double width, Rgb c);

/// PNG file bytes of the image. Throws std::runtime_error if libpng fails.
std::vector<uint8_t> encode_png(const RgbImage& image);
/// Writes the image as an 8-bit RGB PNG. Throws core::FileError.
void write_png(const RgbImage& image, const std::filesystem::path& file);
/// Reads an 8-bit RGB(A) or grey PNG into RGB (alpha dropped). Throws core::FileError.
RgbImage read_png(const std::filesystem::path& file);

/// RFC 4648 base64 of the bytes.
std::string base64(const std::vector<uint8_t>& bytes);
/// "data:<mime>;base64,..." of the bytes, for <img src=...>.
std::string data_uri(const std::vector<uint8_t>& bytes, const std::string& mime = "image/png");

}  // namespace crawlbench::report
