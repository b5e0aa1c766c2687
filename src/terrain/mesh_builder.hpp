#pragma once
/// Building blocks for terrain meshes: closed, outward-oriented solids (boxes, prisms,
/// heightfield blocks) appended to a TerrainMesh. Every solid gets its own vertices, so each
/// connected component of a generated mesh is one closed solid (what the geometry tests check).

#include <span>
#include <vector>

#include "core/frames.hpp"
#include "terrain/terrain_mesh.hpp"

namespace crawlbench::terrain {

/// Appends a vertex (frame W) and returns its index.
uint32_t add_vertex(TerrainMesh& mesh, const core::Vec3& p_W);

/// Appends an axis-aligned box [min, max] (frame W). Requires min < max on every axis.
void add_box(TerrainMesh& mesh, const core::Vec3& min_W, const core::Vec3& max_W);

/// Appends a prism: the strictly convex polygon `polygon_F` (counter-clockwise in the x-y plane
/// of frame F) extruded along +z_F from 0 to depth_m > 0, placed at X_WF (a proper rotation).
void add_prism(TerrainMesh& mesh, std::span<const core::Vec2> polygon_F, double depth_m,
               const core::Pose& X_WF);

/// Appends a vertical prism: the convex polygon `polygon_W` (counter-clockwise seen from
/// above, x-y in W) between z = bottom_z and z = top_z > bottom_z.
void add_vertical_prism(TerrainMesh& mesh, std::span<const core::Vec2> polygon_W, double bottom_z,
                        double top_z);

/// Appends a closed block whose top is the heightfield z = heights[j * xs.size() + i] at
/// (xs[i], ys[j]) (xs, ys strictly increasing, at least 2 each), with vertical walls and a flat
/// bottom at bottom_z (strictly below every height). Each grid cell becomes two triangles.
void add_heightfield(TerrainMesh& mesh, std::span<const double> xs, std::span<const double> ys,
                     std::span<const double> heights, double bottom_z);

/// Appends every vertex, triangle and convex solid of `other`, moved by X_WO (loose pieces are
/// not copied).
void append_mesh(TerrainMesh& mesh, const TerrainMesh& other, const core::Pose& X_WO);

/// Twice the area of triangle t (0 for a degenerate one).
double triangle_double_area(const TerrainMesh& mesh, size_t t);

}  // namespace crawlbench::terrain
