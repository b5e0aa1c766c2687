#pragma once
/// Mesh files read with assimp (STL, OBJ, PLY, Collada, ...), for terrains and robot links
/// alike, with the checks assimp 5.2 needs and a bound on their size.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

struct aiScene;
namespace Assimp {
class Importer;
}

namespace crawlbench::core {

/// The most triangles a mesh file may hold: 2^23, as many as the largest heightmap terrain
/// (2048 x 2048 samples) makes. Its terrain mesh, collision tree and ray scene take some GB;
/// beyond it a file would ask for more memory than a run should, so it is refused instead.
constexpr uint64_t kMaxMeshTriangles = uint64_t{1} << 23;

/// The largest mesh file read: 2 GiB (an ASCII STL of kMaxMeshTriangles is about that).
constexpr uint64_t kMaxMeshFileBytes = uint64_t{2} << 30;

/// One mesh file, read and post-processed by assimp.
///
/// Before assimp sees the file: the file must be a non-empty regular file of at most
/// kMaxMeshFileBytes; a binary STL or a PLY may declare at most kMaxMeshTriangles faces; a PLY
/// must be whole (assimp 5.2 loops or crashes on some truncated ones) and a Collada file's
/// number lists must hold numbers (it loops on other characters, growing memory). The scene is
/// then validated (assimp passes on face indices beyond the vertex count) and refused if a face
/// has no vertices (Triangulate would abort the process), before `post_processing` (a set of
/// aiPostProcessSteps) runs. Every refusal is a FileError "cannot read mesh 'FILE': why".
class MeshImport {
 public:
  struct Options {
    unsigned post_processing = 0;
    bool ignore_collada_up_axis = false;  ///< keep a Collada file's own axes
  };
  MeshImport(const std::filesystem::path& file, const Options& options);
  ~MeshImport();
  MeshImport(const MeshImport&) = delete;
  MeshImport& operator=(const MeshImport&) = delete;

  const aiScene& scene() const { return *scene_; }
  /// Triangles of every mesh of the scene (faces of three vertices).
  uint64_t triangle_count() const;

 private:
  std::unique_ptr<Assimp::Importer> importer_;
  const aiScene* scene_ = nullptr;
};

}  // namespace crawlbench::core
