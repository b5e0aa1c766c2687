// Fuzz target `mesh`: mesh files through the mesh terrain (assimp: STL, OBJ, PLY, Collada).
#include <string>
#include <string_view>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "fuzz/fuzz_targets.hpp"
#include "terrain/terrain_spec.hpp"

namespace crawlbench::fuzz {
namespace {

// The extension a user's file of this content would have; assimp picks its importer by it.
std::string extension_for(std::string_view bytes) {
  const auto starts = [&](std::string_view prefix) { return bytes.rfind(prefix, 0) == 0; };
  if (starts("ply")) return ".ply";
  if (starts("<")) return ".dae";
  if (starts("solid")) return ".stl";  // ASCII STL
  for (std::string_view obj : {"v ", "vn ", "vt ", "f ", "o ", "g ", "#", "mtllib ", "usemtl "}) {
    if (starts(obj)) return ".obj";
  }
  return ".stl";  // binary STL: an 80-byte header of anything
}

}  // namespace

// Input: the bytes of a mesh file, written to the scratch folder under an extension that
// follows from its content (above) and loaded as a `type: mesh` terrain.
void mesh_body(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  terrain::MeshSpec spec;
  spec.file = write_scratch_file("mesh" + extension_for(bytes), bytes).string();
  core::Rng rng(1);
  try {
    (void)terrain::generate_mesh(spec, rng);
  } catch (const core::InputError& e) {  // FileError: cannot be read, no triangles, ...
    note_refusal(e);
  }
}

}  // namespace crawlbench::fuzz
