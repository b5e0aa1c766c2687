#pragma once
/// The geometry of one terrain: a static triangle mesh in the world frame W, shared read-only by
/// the Bullet world, the Embree scene, the oracle map and the metrics (model side of the
/// model/data split: generated once per trial, never modified after).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/frames.hpp"

namespace crawlbench::terrain {

/// A rigid piece of debris that the simulation may move (rubble with loose pieces). Its
/// triangles are in the piece's own frame P; X_WP is where it starts.
struct LoosePiece {
  std::vector<core::Vec3> vertices_P;              ///< (n_vertices), convex hull points
  std::vector<std::array<uint32_t, 3>> triangles;  ///< indices into vertices_P
  core::Pose X_WP = core::Pose::Identity();        ///< initial pose in W
  double mass_kg = 1.0;                            ///< > 0
};

/// A closed convex solid among a TerrainMesh's triangles: [first_triangle, first_triangle +
/// triangle_count). The simulation collides it as one convex shape instead of as loose
/// triangles, so a body that sinks into it is pushed back out the way it came in, never on to
/// its far face (a thin slab's bottom pushing a flipper down while its top pushes up).
struct ConvexSolid {
  uint32_t first_triangle = 0;
  uint32_t triangle_count = 0;
};

/// Triangles with outward normals (counter-clockwise seen from outside, right-hand rule),
/// including a ground plane that extends beyond the course.
struct TerrainMesh {
  std::vector<core::Vec3> vertices_W;              ///< (n_vertices), metres, frame W
  std::vector<std::array<uint32_t, 3>> triangles;  ///< (n_triangles), indices into vertices_W
  std::vector<LoosePiece> loose_pieces;            ///< movable debris; empty for static terrain
  /// Static pieces that are convex solids (rubble), as ranges of `triangles`; the rest of the
  /// mesh (ground, steps, fields) is collided triangle by triangle.
  std::vector<ConvexSolid> convex_solids;
  std::string description;  ///< what it is, for logs and reports
  /// Where the course ends along +x in W, metres: the features lie in x in [0, course_length_m]
  /// and flat ground at the exit level follows for at least 3 m. Set by the generators.
  double course_length_m = 0.0;
  /// Half the width of the course across y in W, metres (features lie within |y| <= this).
  double course_half_width_m = 0.0;
};

}  // namespace crawlbench::terrain
