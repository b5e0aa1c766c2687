#pragma once
// Small analytic scenes shared by the sensors tests.

#include <array>
#include <cstdint>

#include "sensors/ray_scene.hpp"
#include "terrain/terrain_mesh.hpp"

namespace crawlbench::sensors::testing {

/// A box of the given half extents centred at the origin of its frame, outward normals.
inline RayMesh box_mesh(const core::Vec3& half) {
  RayMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) ? half.x() : -half.x(), (i & 2) ? half.y() : -half.y(),
                            (i & 4) ? half.z() : -half.z());
  }
  // Two counter-clockwise triangles per face, seen from outside.
  const uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.push_back({f[0], f[1], f[2]});
    m.triangles.push_back({f[0], f[2], f[3]});
  }
  return m;
}

/// A flat square of half size `half_size_m` at height z_m, split into n × n cells.
inline terrain::TerrainMesh flat_ground(double half_size_m, double z_m = 0.0, int n = 8) {
  terrain::TerrainMesh t;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      t.vertices_W.emplace_back(-half_size_m + 2.0 * half_size_m * i / n,
                                -half_size_m + 2.0 * half_size_m * j / n, z_m);
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const uint32_t a = j * (n + 1) + i, b = a + 1, c = a + (n + 1), d = c + 1;
      t.triangles.push_back({a, b, d});
      t.triangles.push_back({a, d, c});
    }
  }
  t.description = "flat ground";
  return t;
}

/// Appends a mesh transformed by X to a terrain (static boxes on the ground).
inline void append(terrain::TerrainMesh& t, const RayMesh& m, const core::Pose& X) {
  const uint32_t offset = static_cast<uint32_t>(t.vertices_W.size());
  for (const auto& v : m.vertices) t.vertices_W.push_back(X * v);
  for (const auto& tri : m.triangles) {
    t.triangles.push_back({tri[0] + offset, tri[1] + offset, tri[2] + offset});
  }
}

}  // namespace crawlbench::sensors::testing
