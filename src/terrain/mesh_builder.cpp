#include "terrain/mesh_builder.hpp"

#include <cassert>
#include <stdexcept>

namespace crawlbench::terrain {

using core::Vec2;
using core::Vec3;

uint32_t add_vertex(TerrainMesh& mesh, const Vec3& p_W) {
  mesh.vertices_W.push_back(p_W);
  return static_cast<uint32_t>(mesh.vertices_W.size() - 1);
}

namespace {

void add_triangle(TerrainMesh& mesh, uint32_t a, uint32_t b, uint32_t c) {
  mesh.triangles.push_back({a, b, c});
}

// Quad a-b-c-d counter-clockwise seen from outside.
void add_quad(TerrainMesh& mesh, uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
  add_triangle(mesh, a, b, c);
  add_triangle(mesh, a, c, d);
}

}  // namespace

void add_prism(TerrainMesh& mesh, std::span<const Vec2> polygon_F, double depth_m,
               const core::Pose& X_WF) {
  const size_t n = polygon_F.size();
  if (n < 3 || !(depth_m > 0)) throw std::logic_error("add_prism: bad polygon or depth");
  const uint32_t first = static_cast<uint32_t>(mesh.vertices_W.size());
  for (size_t i = 0; i < n; ++i) {
    add_vertex(mesh, X_WF * Vec3(polygon_F[i].x(), polygon_F[i].y(), 0.0));
  }
  for (size_t i = 0; i < n; ++i) {
    add_vertex(mesh, X_WF * Vec3(polygon_F[i].x(), polygon_F[i].y(), depth_m));
  }
  const auto bottom = [&](size_t i) { return first + static_cast<uint32_t>(i % n); };
  const auto top = [&](size_t i) { return first + static_cast<uint32_t>(n + i % n); };
  // Caps as fans: the bottom (z_F = 0) faces -z_F, so it runs clockwise seen from +z_F.
  for (size_t i = 1; i + 1 < n; ++i) {
    add_triangle(mesh, bottom(0), bottom(i + 1), bottom(i));
    add_triangle(mesh, top(0), top(i), top(i + 1));
  }
  for (size_t i = 0; i < n; ++i) add_quad(mesh, bottom(i), bottom(i + 1), top(i + 1), top(i));
}

void add_vertical_prism(TerrainMesh& mesh, std::span<const Vec2> polygon_W, double bottom_z,
                        double top_z) {
  core::Pose X = core::Pose::Identity();
  X.translation() = Vec3(0, 0, bottom_z);
  add_prism(mesh, polygon_W, top_z - bottom_z, X);
}

void add_box(TerrainMesh& mesh, const Vec3& min_W, const Vec3& max_W) {
  if (!(min_W.array() < max_W.array()).all()) throw std::logic_error("add_box: empty box");
  const std::array<Vec2, 4> rectangle = {Vec2(min_W.x(), min_W.y()), Vec2(max_W.x(), min_W.y()),
                                         Vec2(max_W.x(), max_W.y()), Vec2(min_W.x(), max_W.y())};
  add_vertical_prism(mesh, rectangle, min_W.z(), max_W.z());
}

void add_heightfield(TerrainMesh& mesh, std::span<const double> xs, std::span<const double> ys,
                     std::span<const double> heights, double bottom_z) {
  const size_t nx = xs.size();
  const size_t ny = ys.size();
  if (nx < 2 || ny < 2 || heights.size() != nx * ny) {
    throw std::logic_error("add_heightfield: bad grid");
  }
  const uint32_t top0 = static_cast<uint32_t>(mesh.vertices_W.size());
  for (size_t j = 0; j < ny; ++j) {
    for (size_t i = 0; i < nx; ++i) add_vertex(mesh, Vec3(xs[i], ys[j], heights[j * nx + i]));
  }
  const auto top = [&](size_t i, size_t j) { return top0 + static_cast<uint32_t>(j * nx + i); };
  for (size_t j = 0; j + 1 < ny; ++j) {
    for (size_t i = 0; i + 1 < nx; ++i) {
      add_quad(mesh, top(i, j), top(i + 1, j), top(i + 1, j + 1), top(i, j + 1));
    }
  }
  // The boundary ring of the top, counter-clockwise seen from above, and a bottom vertex under
  // each; the walls join them and the bottom is a fan around its centre (a fan from a corner
  // would make zero-area triangles along the straight sides).
  std::vector<uint32_t> ring;
  for (size_t i = 0; i + 1 < nx; ++i) ring.push_back(top(i, 0));
  for (size_t j = 0; j + 1 < ny; ++j) ring.push_back(top(nx - 1, j));
  for (size_t i = nx - 1; i > 0; --i) ring.push_back(top(i, ny - 1));
  for (size_t j = ny - 1; j > 0; --j) ring.push_back(top(0, j));
  std::vector<uint32_t> under;
  for (uint32_t v : ring) {
    Vec3 p = mesh.vertices_W[v];
    assert(p.z() > bottom_z);
    p.z() = bottom_z;
    under.push_back(add_vertex(mesh, p));
  }
  const uint32_t centre = add_vertex(
      mesh, Vec3(0.5 * (xs.front() + xs.back()), 0.5 * (ys.front() + ys.back()), bottom_z));
  const size_t m = ring.size();
  for (size_t k = 0; k < m; ++k) {
    const size_t k1 = (k + 1) % m;
    add_quad(mesh, under[k], under[k1], ring[k1], ring[k]);
    add_triangle(mesh, centre, under[k1], under[k]);
  }
}

void append_mesh(TerrainMesh& mesh, const TerrainMesh& other, const core::Pose& X_WO) {
  const uint32_t offset = static_cast<uint32_t>(mesh.vertices_W.size());
  const uint32_t triangle_offset = static_cast<uint32_t>(mesh.triangles.size());
  for (const ConvexSolid& solid : other.convex_solids) {
    mesh.convex_solids.push_back({solid.first_triangle + triangle_offset, solid.triangle_count});
  }
  for (const Vec3& p : other.vertices_W) mesh.vertices_W.push_back(X_WO * p);
  for (const auto& t : other.triangles) {
    mesh.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  }
}

double triangle_double_area(const TerrainMesh& mesh, size_t t) {
  const auto& tri = mesh.triangles[t];
  const Vec3& a = mesh.vertices_W[tri[0]];
  return (mesh.vertices_W[tri[1]] - a).cross(mesh.vertices_W[tri[2]] - a).norm();
}

}  // namespace crawlbench::terrain
