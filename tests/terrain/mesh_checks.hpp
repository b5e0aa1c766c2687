#pragma once
// Independent checks of a TerrainMesh used by the terrain tests: a brute-force downward ray
// cast (Moller-Trumbore over every triangle), degenerate triangles, and closed outward solids.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "terrain/height_oracle.hpp"
#include "terrain/terrain_mesh.hpp"

namespace crawlbench::terrain::testing {

// The first hit of a ray cast straight down from far above (x, y): the highest surface.
inline double ray_cast_down(const TerrainMesh& mesh, double x, double y) {
  const core::Vec3 origin(x, y, 1e4);
  const core::Vec3 dir(0, 0, -1);
  double best_t = std::numeric_limits<double>::infinity();
  for (const auto& tri : mesh.triangles) {
    const core::Vec3& a = mesh.vertices_W[tri[0]];
    const core::Vec3& b = mesh.vertices_W[tri[1]];
    const core::Vec3& c = mesh.vertices_W[tri[2]];
    if (x < std::min({a.x(), b.x(), c.x()}) || x > std::max({a.x(), b.x(), c.x()}) ||
        y < std::min({a.y(), b.y(), c.y()}) || y > std::max({a.y(), b.y(), c.y()})) {
      continue;
    }
    const core::Vec3 e1 = b - a;
    const core::Vec3 e2 = c - a;
    const core::Vec3 p = dir.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-15) continue;
    const double inv = 1.0 / det;
    const core::Vec3 s = origin - a;
    const double u = s.dot(p) * inv;
    if (u < -1e-12 || u > 1 + 1e-12) continue;
    const core::Vec3 q = s.cross(e1);
    const double v = dir.dot(q) * inv;
    if (v < -1e-12 || u + v > 1 + 1e-12) continue;
    const double t = e2.dot(q) * inv;
    if (t > 0) best_t = std::min(best_t, t);
  }
  return std::isinf(best_t) ? -std::numeric_limits<double>::infinity() : origin.z() - best_t;
}

// Compares the oracle with the ray cast at `n` random points: half over the course, half over
// the mesh's whole x-y bounds.
// Returns the largest difference (metres); points where both find no surface agree.
inline double oracle_vs_ray_cast(const TerrainMesh& mesh, int n, uint64_t seed,
                                 int* mismatches = nullptr) {
  HeightOracle oracle(mesh);
  core::Rng rng(seed);
  double worst = 0.0;
  int bad = 0;
  for (int k = 0; k < n; ++k) {
    // Half the points on the course itself, half anywhere over the mesh.
    const bool course = k % 2 == 0 && mesh.course_length_m > 0;
    const double x = course ? rng.uniform(-0.5, mesh.course_length_m + 0.5)
                            : rng.uniform(oracle.min_x(), oracle.max_x());
    const double y = course ? rng.uniform(-mesh.course_half_width_m, mesh.course_half_width_m)
                            : rng.uniform(oracle.min_y(), oracle.max_y());
    const double h = oracle.height_at(x, y);
    const double r = ray_cast_down(mesh, x, y);
    if (std::isinf(h) && std::isinf(r)) continue;
    const double d = std::abs(h - r);
    if (!(d <= 1e-3)) ++bad;
    worst = std::max(worst, std::isfinite(d) ? d : 1e9);
  }
  if (mismatches) *mismatches = bad;
  return worst;
}

// Every triangle has three distinct valid indices, finite vertices, an area of at least
// 1e-9 m^2 and no altitude below 0.1 mm (no slivers).
inline void expect_no_degenerate_triangles(const TerrainMesh& mesh) {
  int bad = 0;
  for (const auto& t : mesh.triangles) {
    const bool indices_ok = t[0] != t[1] && t[1] != t[2] && t[0] != t[2] &&
                            std::max({t[0], t[1], t[2]}) < mesh.vertices_W.size();
    if (!indices_ok) {
      ++bad;
      continue;
    }
    const core::Vec3& a = mesh.vertices_W[t[0]];
    const core::Vec3& b = mesh.vertices_W[t[1]];
    const core::Vec3& c = mesh.vertices_W[t[2]];
    if (!a.allFinite() || !b.allFinite() || !c.allFinite()) {
      ++bad;
      continue;
    }
    const double double_area = (b - a).cross(c - a).norm();
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    if (double_area < 2e-9 || double_area / longest < 1e-4) ++bad;
  }
  EXPECT_EQ(bad, 0) << "degenerate triangles in " << mesh.description;
}

// Splits the triangles into connected components (shared vertex indices).
inline std::vector<std::vector<size_t>> components(const TerrainMesh& mesh) {
  std::vector<uint32_t> parent(mesh.vertices_W.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& t : mesh.triangles) {
    parent[find(t[1])] = find(t[0]);
    parent[find(t[2])] = find(t[0]);
  }
  std::map<uint32_t, std::vector<size_t>> groups;
  for (size_t k = 0; k < mesh.triangles.size(); ++k) {
    groups[find(mesh.triangles[k][0])].push_back(k);
  }
  std::vector<std::vector<size_t>> out;
  for (auto& [root, tris] : groups) out.push_back(std::move(tris));
  return out;
}

// Signed volume of a set of triangles (positive for a closed, outward-oriented solid).
inline double signed_volume(const TerrainMesh& mesh, const std::vector<size_t>& tris) {
  double v = 0.0;
  for (size_t k : tris) {
    const auto& t = mesh.triangles[k];
    v += mesh.vertices_W[t[0]].dot(mesh.vertices_W[t[1]].cross(mesh.vertices_W[t[2]])) / 6.0;
  }
  return v;
}

// Outward normals: every component is closed and consistently oriented (each directed edge is
// matched by exactly one reversed edge) and encloses a positive volume, so every normal points
// out of its solid.
inline void expect_closed_outward_solids(const TerrainMesh& mesh) {
  int open = 0;
  int inverted = 0;
  const auto parts = components(mesh);
  for (const auto& tris : parts) {
    std::map<std::pair<uint32_t, uint32_t>, int> edges;
    for (size_t k : tris) {
      const auto& t = mesh.triangles[k];
      for (int e = 0; e < 3; ++e) ++edges[{t[e], t[(e + 1) % 3]}];
    }
    bool closed = true;
    for (const auto& [edge, n] : edges) {
      auto it = edges.find({edge.second, edge.first});
      if (n != 1 || it == edges.end() || it->second != 1) closed = false;
    }
    if (!closed) ++open;
    if (!(signed_volume(mesh, tris) > 0)) ++inverted;
  }
  EXPECT_EQ(open, 0) << "open or inconsistently oriented components of " << parts.size() << " in "
                     << mesh.description;
  EXPECT_EQ(inverted, 0) << "inward-facing components of " << parts.size() << " in "
                         << mesh.description;
}

}  // namespace crawlbench::terrain::testing
