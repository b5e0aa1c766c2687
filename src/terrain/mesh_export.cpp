#include "terrain/mesh_export.hpp"

#include <assimp/scene.h>
#include <png.h>

#include <algorithm>
#include <assimp/Exporter.hpp>
#include <cmath>
#include <memory>

#include "core/error.hpp"
#include "terrain/height_oracle.hpp"
#include "terrain/mesh_builder.hpp"

namespace crawlbench::terrain {

namespace fs = std::filesystem;

void export_mesh(const TerrainMesh& mesh, const fs::path& file) {
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
  const char* format = extension == ".obj"   ? "obj"
                       : extension == ".stl" ? "stlb"
                       : extension == ".ply" ? "plyb"
                       : extension == ".dae" ? "collada"
                                             : nullptr;
  if (!format) {
    throw core::FileError("cannot export '" + file.string() + "': use .obj, .stl, .ply or .dae");
  }
  TerrainMesh all = mesh;
  for (const LoosePiece& loose : mesh.loose_pieces) {
    TerrainMesh piece;
    piece.vertices_W = loose.vertices_P;
    piece.triangles = loose.triangles;
    append_mesh(all, piece, loose.X_WP);
  }
  // The scene owns everything allocated below and frees it in its destructor.
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode();
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial* [1] { new aiMaterial() };  // exporters need one material
  scene->mNumMeshes = 1;
  scene->mMeshes = new aiMesh* [1] { new aiMesh() };
  scene->mRootNode->mNumMeshes = 1;
  scene->mRootNode->mMeshes = new unsigned[1]{0};
  scene->mMetaData = new aiMetadata();
  aiMesh* out = scene->mMeshes[0];
  out->mMaterialIndex = 0;
  out->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  out->mNumVertices = static_cast<unsigned>(all.vertices_W.size());
  out->mVertices = new aiVector3D[out->mNumVertices];
  for (size_t v = 0; v < all.vertices_W.size(); ++v) {
    const core::Vec3& p = all.vertices_W[v];
    out->mVertices[v] = aiVector3D(static_cast<ai_real>(p.x()), static_cast<ai_real>(p.y()),
                                   static_cast<ai_real>(p.z()));
  }
  out->mNumFaces = static_cast<unsigned>(all.triangles.size());
  out->mFaces = new aiFace[out->mNumFaces];
  for (size_t f = 0; f < all.triangles.size(); ++f) {
    aiFace& face = out->mFaces[f];
    face.mNumIndices = 3;
    face.mIndices = new unsigned[3]{all.triangles[f][0], all.triangles[f][1], all.triangles[f][2]};
  }
  Assimp::Exporter exporter;
  if (exporter.Export(scene.get(), format, file.string()) != AI_SUCCESS) {
    throw core::FileError("cannot export '" + file.string() + "': " + exporter.GetErrorString());
  }
}

HeightImage write_height_png(const TerrainMesh& mesh, const fs::path& file, double cell_m) {
  if (!(cell_m > 0)) throw core::InputError("height image cell must be > 0");
  HeightOracle oracle(mesh);
  HeightImage image;
  image.cell_m = cell_m;
  // Whole pixels only, so every pixel centre lies over the mesh.
  image.width =
      std::max(1, static_cast<int>(std::floor((oracle.max_x() - oracle.min_x()) / cell_m)));
  image.height =
      std::max(1, static_cast<int>(std::floor((oracle.max_y() - oracle.min_y()) / cell_m)));
  if (static_cast<double>(image.width) * image.height > 1e8) {
    throw core::InputError("height image would be too large: use a larger cell");
  }
  std::vector<double> z(static_cast<size_t>(image.width) * image.height);
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (int r = 0; r < image.height; ++r) {
    const double y = oracle.max_y() - (r + 0.5) * cell_m;
    for (int c = 0; c < image.width; ++c) {
      const double h = oracle.height_at(oracle.min_x() + (c + 0.5) * cell_m, y);
      z[static_cast<size_t>(r) * image.width + c] = h;
      if (std::isfinite(h)) {
        lo = std::min(lo, h);
        hi = std::max(hi, h);
      }
    }
  }
  if (!std::isfinite(lo)) lo = hi = 0.0;
  image.min_z_m = lo;
  image.max_z_m = hi;
  const double scale = hi > lo ? 65535.0 / (hi - lo) : 0.0;
  std::vector<png_uint_16> grey(z.size());
  for (size_t k = 0; k < z.size(); ++k) {
    grey[k] =
        std::isfinite(z[k])
            ? static_cast<png_uint_16>(std::lround(std::clamp((z[k] - lo) * scale, 0.0, 65535.0)))
            : 0;
  }
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_LINEAR_Y;  // 16-bit grey, written as is
  if (!png_image_write_to_file(&png, file.c_str(), 0, grey.data(), 0, nullptr)) {
    const std::string reason = png.message;
    png_image_free(&png);
    throw core::FileError("cannot write '" + file.string() + "': " + reason);
  }
  return image;
}

}  // namespace crawlbench::terrain
