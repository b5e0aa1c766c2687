// Terrains from files: any mesh assimp reads, and heightmaps (16-bit PNG or CSV).
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <png.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>

#include "core/error.hpp"
#include "core/mesh_import.hpp"
#include "terrain/course.hpp"
#include "terrain/mesh_builder.hpp"

namespace crawlbench::terrain {

using core::Vec3;

namespace {

// The most samples a heightmap may hold: 2048 x 2048 (a 100 m square at 5 cm). Its terrain mesh
// takes some 70 bytes per sample, so this bounds one at about 300 MB; without a bound a PNG
// header of a few bytes claiming 100000 x 100000 pixels asked for 10 GB before reading any.
constexpr uint64_t kMaxHeightmapSamples = uint64_t{2048} * 2048;

// A file that must exist and hold something; the message names it.
void check_readable(const std::string& file, const char* what) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    throw core::FileError(std::string(what) + " file '" + file + "' does not exist");
  }
  if (std::filesystem::is_directory(file, ec)) {
    throw core::FileError(std::string(what) + " file '" + file + "' is a folder");
  }
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) throw core::FileError(std::string(what) + " file '" + file + "' cannot be read");
  if (size == 0) throw core::FileError(std::string(what) + " file '" + file + "' is empty");
}

// A grid of heights: values[r * columns + c], row 0 at +y.
struct Grid {
  int rows = 0;
  int columns = 0;
  std::vector<double> values;
};

// Reads a greyscale PNG of 8 or 16 bits into values in [0, 1] (libpng's classic interface:
// the raw samples, with no gamma conversion). Returns an error message or "".
std::string read_png(const std::string& file, Grid& grid) {
  FILE* fp = std::fopen(file.c_str(), "rb");
  if (!fp) return "cannot be opened";
  unsigned char signature[8] = {};
  if (std::fread(signature, 1, 8, fp) != 8 || png_sig_cmp(signature, 0, 8) != 0) {
    std::fclose(fp);
    return "is not a PNG file";
  }
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(fp);
    return "cannot be read (out of memory)";
  }
  // Everything changed after setjmp lives behind a pointer fixed before it (longjmp safety).
  struct Buffers {
    std::vector<png_byte> data;
    std::vector<png_bytep> rows;
  };
  const auto buffers = std::make_unique<Buffers>();
  std::vector<png_byte>& data = buffers->data;
  std::vector<png_bytep>& rows = buffers->rows;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(fp);
    return "is a corrupt PNG file";
  }
  png_init_io(png, fp);
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  const png_uint_32 width = png_get_image_width(png, info);
  const png_uint_32 height = png_get_image_height(png, info);
  const int depth = png_get_bit_depth(png, info);
  const int colour = png_get_color_type(png, info);
  if (colour != PNG_COLOR_TYPE_GRAY && colour != PNG_COLOR_TYPE_GRAY_ALPHA) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(fp);
    return "is not a greyscale PNG (a heightmap needs one grey channel)";
  }
  if (uint64_t{width} * height > kMaxHeightmapSamples) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(fp);
    return "has too many samples (" + std::to_string(width) + " x " + std::to_string(height) +
           "; at most " + std::to_string(kMaxHeightmapSamples) + ")";
  }
  if (depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (colour & PNG_COLOR_MASK_ALPHA) png_set_strip_alpha(png);
  png_read_update_info(png, info);
  const size_t row_bytes = png_get_rowbytes(png, info);
  data.resize(row_bytes * height);
  rows.resize(height);
  for (png_uint_32 r = 0; r < height; ++r) rows[r] = data.data() + r * row_bytes;
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(fp);
  const int bytes = depth == 16 ? 2 : 1;
  const double full = depth == 16 ? 65535.0 : 255.0;
  grid.rows = static_cast<int>(height);
  grid.columns = static_cast<int>(width);
  grid.values.resize(static_cast<size_t>(width) * height);
  for (png_uint_32 r = 0; r < height; ++r) {
    for (png_uint_32 c = 0; c < width; ++c) {
      const png_byte* p = rows[r] + c * bytes;
      const double v = bytes == 2 ? (p[0] << 8 | p[1]) : p[0];  // PNG samples are big-endian
      grid.values[static_cast<size_t>(r) * width + c] = v / full;
    }
  }
  return "";
}

Grid read_csv(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw core::FileError("heightmap file '" + file + "' cannot be opened");
  Grid grid;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    std::string field;
    int count = 0;
    while (fields >> field) {
      char* end = nullptr;
      const double v = std::strtod(field.c_str(), &end);
      if (end == field.c_str() || *end != '\0' || !std::isfinite(v)) {
        throw core::FileError("heightmap file '" + file + "' line " + std::to_string(line_number) +
                              ": '" + field + "' is not a number");
      }
      if (grid.values.size() >= kMaxHeightmapSamples) {
        throw core::FileError("heightmap file '" + file + "' has more than " +
                              std::to_string(kMaxHeightmapSamples) + " values");
      }
      grid.values.push_back(v);
      ++count;
    }
    if (grid.rows == 0) grid.columns = count;
    if (count != grid.columns) {
      throw core::FileError("heightmap file '" + file + "' line " + std::to_string(line_number) +
                            ": " + std::to_string(count) + " values, the first row has " +
                            std::to_string(grid.columns));
    }
    ++grid.rows;
  }
  return grid;
}

}  // namespace

Piece make_mesh_piece(const MeshSpec& spec) {
  check_readable(spec.file, "mesh");
  // Keep the file's own axes: no Collada up-axis rotation; the pose in the spec places it.
  const core::MeshImport file(spec.file,
                              {aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                   aiProcess_PreTransformVertices | aiProcess_SortByPType,
                               /*ignore_collada_up_axis=*/true});
  const aiScene* scene = &file.scene();
  Piece piece;
  const double scale = spec.unit_scale * spec.scale;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    const uint32_t first = static_cast<uint32_t>(piece.mesh.vertices_W.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      piece.mesh.vertices_W.push_back(spec.X_WM * (scale * Vec3(p.x, p.y, p.z)));
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      piece.mesh.triangles.push_back(
          {first + face.mIndices[0], first + face.mIndices[1], first + face.mIndices[2]});
      // Drop zero-area triangles: they hold no surface and upset contact generation.
      if (triangle_double_area(piece.mesh, piece.mesh.triangles.size() - 1) < 1e-12) {
        piece.mesh.triangles.pop_back();
      }
    }
  }
  if (piece.mesh.triangles.empty()) {
    throw core::FileError("mesh file '" + spec.file + "' holds no triangles");
  }
  double x0 = 1e300, x1 = -1e300, y_abs = 0.0;
  for (const Vec3& p : piece.mesh.vertices_W) {
    x0 = std::min(x0, p.x());
    x1 = std::max(x1, p.x());
    y_abs = std::max(y_abs, std::abs(p.y()));
  }
  piece.length_m = std::max(0.0, x1);
  piece.x_min_m = std::min(0.0, x0);
  piece.half_width_m = std::max(spec.width_m / 2, y_abs);
  piece.needs_ground = spec.ground;
  piece.mesh.description = "mesh " + std::filesystem::path(spec.file).filename().string() + " (" +
                           std::to_string(piece.mesh.triangles.size()) + " triangles)";
  return piece;
}

Piece make_heightmap_piece(const HeightmapSpec& spec) {
  check_readable(spec.file, "heightmap");
  std::string extension = std::filesystem::path(spec.file).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
  Grid grid;
  if (extension == ".png") {
    const std::string error = read_png(spec.file, grid);
    if (!error.empty()) throw core::FileError("heightmap file '" + spec.file + "' " + error);
  } else if (extension == ".csv") {
    grid = read_csv(spec.file);
  } else {
    throw core::FileError("heightmap file '" + spec.file + "' must end in .png or .csv");
  }
  if (grid.rows < 2 || grid.columns < 2) {
    throw core::FileError("heightmap file '" + spec.file + "' needs at least 2 x 2 values (has " +
                          std::to_string(grid.columns) + " x " + std::to_string(grid.rows) + ")");
  }
  std::vector<double> xs(grid.columns);
  std::vector<double> ys(grid.rows);
  for (int c = 0; c < grid.columns; ++c) xs[c] = spec.distance_m + c * spec.cell_m;
  const double half = 0.5 * (grid.rows - 1) * spec.cell_m;
  for (int j = 0; j < grid.rows; ++j) ys[j] = -half + j * spec.cell_m;
  // Grid row 0 is the top of the image: +y. The heightfield's row j runs from -y.
  std::vector<double> z(xs.size() * ys.size());
  double lowest = 0.0;
  for (int j = 0; j < grid.rows; ++j) {
    for (int c = 0; c < grid.columns; ++c) {
      const double v = grid.values[static_cast<size_t>(grid.rows - 1 - j) * grid.columns + c];
      const double h = v * spec.height_scale_m + spec.offset_m;
      z[static_cast<size_t>(j) * grid.columns + c] = h;
      lowest = std::min(lowest, h);
    }
  }
  Piece piece;
  piece.base_level_m = lowest;
  if (lowest < 0 && spec.distance_m > 0) {
    // The approach stays at the entry level even where the map dips below it.
    add_box(piece.mesh, Vec3(0, -half, lowest - kEmbedDepth), Vec3(spec.distance_m, half, 0));
  }
  add_heightfield(piece.mesh, xs, ys, z, lowest - kEmbedDepth);
  piece.length_m = xs.back();
  piece.half_width_m = std::max(spec.width_m / 2, half);
  piece.mesh.description = "heightmap " + std::filesystem::path(spec.file).filename().string() +
                           " (" + std::to_string(grid.columns) + " x " + std::to_string(grid.rows) +
                           ")";
  return piece;
}

TerrainMesh generate_mesh(const MeshSpec& spec, core::Rng&) {
  Piece piece = make_mesh_piece(spec);
  std::string description = piece.mesh.description;
  return assemble_course({std::move(piece)}, description);
}

TerrainMesh generate_heightmap(const HeightmapSpec& spec, core::Rng&) {
  Piece piece = make_heightmap_piece(spec);
  std::string description = piece.mesh.description;
  return assemble_course({std::move(piece)}, description);
}

}  // namespace crawlbench::terrain
