#pragma once
// Small hand-made terrains for the sim tests (the terrain generators live in another layer).
// All are height profiles z = h(x) over y in [-w, w], built from quads of at most 1 m, with
// outward (upward or forward-facing) counter-clockwise triangles.

#include <cmath>
#include <vector>

#include "terrain/terrain_mesh.hpp"

namespace crawlbench::sim::testing {

/// Adds the quad a, b, c, d (counter-clockwise seen from outside) as two triangles.
inline void add_quad(terrain::TerrainMesh& m, const core::Vec3& a, const core::Vec3& b,
                     const core::Vec3& c, const core::Vec3& d) {
  const auto i = static_cast<uint32_t>(m.vertices_W.size());
  m.vertices_W.insert(m.vertices_W.end(), {a, b, c, d});
  m.triangles.push_back({i, i + 1, i + 2});
  m.triangles.push_back({i, i + 2, i + 3});
}

/// A polyline profile (x_k, z_k), increasing x (vertical segments allowed), extruded over
/// y in [-half_width, half_width] in strips of at most 1 m.
inline terrain::TerrainMesh profile(const std::vector<std::pair<double, double>>& xz,
                                    double half_width = 4.0) {
  terrain::TerrainMesh m;
  const int ny = static_cast<int>(std::ceil(2 * half_width));
  for (size_t k = 0; k + 1 < xz.size(); ++k) {
    auto [x0, z0] = xz[k];
    auto [x1, z1] = xz[k + 1];
    const double len = std::hypot(x1 - x0, z1 - z0);
    const int nx = std::max(1, static_cast<int>(std::ceil(len)));
    for (int i = 0; i < nx; ++i) {
      double xa = x0 + (x1 - x0) * i / nx, za = z0 + (z1 - z0) * i / nx;
      double xb = x0 + (x1 - x0) * (i + 1) / nx, zb = z0 + (z1 - z0) * (i + 1) / nx;
      for (int j = 0; j < ny; ++j) {
        double ya = -half_width + 2 * half_width * j / ny;
        double yb = -half_width + 2 * half_width * (j + 1) / ny;
        // Seen from above/front: (xa,ya) -> (xb,ya) -> (xb,yb) -> (xa,yb) is counter-clockwise.
        add_quad(m, {xa, ya, za}, {xb, ya, zb}, {xb, yb, zb}, {xa, yb, za});
      }
    }
  }
  return m;
}

/// Flat ground at z = 0 over [-x, x] x [-x, x].
inline terrain::TerrainMesh flat(double half_size = 5.0) {
  auto m = profile({{-half_size, 0.0}, {half_size, 0.0}}, half_size);
  m.description = "flat";
  return m;
}

/// Flat until x = x0, then a plane rising at `angle_rad` up to height `height`, then flat.
inline terrain::TerrainMesh ramp(double angle_rad, double x0 = 0.6, double height = 1.5) {
  const double run = height / std::tan(angle_rad);
  auto m = profile({{-4.0, 0.0}, {x0, 0.0}, {x0 + run, height}, {x0 + run + 4.0, height}});
  m.description = "ramp";
  return m;
}

/// Flat at z = 0 until x = x0, then a vertical face and a flat top at z = height.
inline terrain::TerrainMesh step(double height, double x0 = 0.9) {
  auto m = profile({{-4.0, 0.0}, {x0, 0.0}, {x0, height}, {x0 + 4.0, height}});
  m.description = "step";
  return m;
}

/// Flat ground with a field of static boxes (heights 0.03..0.12 m) ahead of x = 0.5 m, placed
/// on a jittered grid by a fixed formula (no RNG needed).
inline terrain::TerrainMesh rubble() {
  auto m = flat(5.0);
  int n = 0;
  for (int i = 0; i < 10; ++i) {
    for (int j = -4; j <= 4; ++j, ++n) {
      const double cx = 0.6 + 0.25 * i + 0.05 * std::sin(1.7 * n);
      const double cy = 0.22 * j + 0.05 * std::cos(2.3 * n);
      const double h = 0.03 + 0.045 * (1 + std::sin(0.9 * n + 0.3));
      const double s = 0.06 + 0.03 * (1 + std::cos(1.3 * n));
      const double x0 = cx - s, x1 = cx + s, y0 = cy - s, y1 = cy + s;
      add_quad(m, {x0, y0, h}, {x1, y0, h}, {x1, y1, h}, {x0, y1, h});  // top
      add_quad(m, {x0, y0, 0}, {x1, y0, 0}, {x1, y0, h}, {x0, y0, h});  // -y face
      add_quad(m, {x1, y1, 0}, {x0, y1, 0}, {x0, y1, h}, {x1, y1, h});  // +y face
      add_quad(m, {x1, y0, 0}, {x1, y1, 0}, {x1, y1, h}, {x1, y0, h});  // +x face
      add_quad(m, {x0, y1, 0}, {x0, y0, 0}, {x0, y0, h}, {x0, y1, h});  // -x face
    }
  }
  m.description = "rubble";
  return m;
}

}  // namespace crawlbench::sim::testing
