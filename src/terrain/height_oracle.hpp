#pragma once
/// Exact height query of a terrain: h(x, y) = the highest surface point of the mesh above
/// (x, y) in W, as a ray cast straight down from above would find it. Used by the oracle map
/// source and the metrics, which ask thousands of points per control tick.

#include <array>
#include <cstdint>
#include <vector>

#include "terrain/terrain_mesh.hpp"

namespace crawlbench::terrain {

/// Built once from a TerrainMesh (it keeps its own copy of what it needs; the mesh may go away).
/// Triangles are sorted into a uniform x-y grid of buckets; a query visits one bucket and
/// tests each triangle there (point in the triangle's x-y projection, then its plane's z).
/// Vertical triangles (no x-y area) never give a height. Loose pieces are not included (they
/// move: DebrisHeights below). Thread-safe for concurrent queries.
class HeightOracle {
 public:
  /// `cell_m` is the bucket size in metres; 0 picks one from the mesh's triangle density.
  explicit HeightOracle(const TerrainMesh& mesh, double cell_m = 0.0);

  /// The highest surface z (metres, W) over (x, y) in W; -infinity where there is no surface.
  double height_at(double x, double y) const;

  /// The x-y bounds of the surface in W: [min_x, max_x] x [min_y, max_y].
  double min_x() const { return min_x_; }
  double min_y() const { return min_y_; }
  double max_x() const { return max_x_; }
  double max_y() const { return max_y_; }
  double cell_m() const { return cell_m_; }
  /// No upward surface at all (the bounds above are then 0).
  bool empty() const { return facets_.empty(); }

 private:
  // One non-vertical triangle: plane z = a x + b y + c, and its three edges as inward lines
  // n_x x + n_y y + d >= 0 (normalised, so the slack is a distance in metres). z is clamped to
  // [z_lo, z_hi], the triangle's own range, so steep facets cannot overshoot within the slack.
  struct Facet {
    double a, b, c;
    double z_lo, z_hi;
    double edge[3][3];
  };

  std::vector<Facet> facets_;
  std::vector<uint32_t> bucket_start_;  // (nx * ny + 1), offsets into bucket_facets_
  std::vector<uint32_t> bucket_facets_;
  double min_x_ = 0.0;
  double min_y_ = 0.0;
  double max_x_ = 0.0;
  double max_y_ = 0.0;
  double cell_m_ = 1.0;
  double inv_cell_ = 1.0;
  int nx_ = 0;
  int ny_ = 0;
};

/// The same query for the loose pieces of a terrain at their current poses (they move, so the
/// oracle map source sees them where the simulation has put them): the highest top surface of
/// any piece over (x, y), -infinity where there is none. set_poses() before querying; each
/// piece is convex, so its top over (x, y) is the highest of its upward facets there.
class DebrisHeights {
 public:
  explicit DebrisHeights(const std::vector<LoosePiece>& pieces);

  /// X_WP of every piece, in the order of the terrain's loose_pieces.
  void set_poses(const std::vector<core::Pose>& X_WP);
  double height_at(double x, double y) const;
  /// The same with the height below the pieces (the static terrain's) known: max(floor,
  /// height_at(x, y)), skipping every piece whose top is not above floor.
  double height_at(double x, double y, double floor) const;
  bool empty() const { return pieces_.empty(); }

 private:
  struct Piece {
    std::vector<core::Vec3> vertices_P;
    std::vector<std::array<uint32_t, 3>> triangles;
    std::vector<core::Vec3> vertices_W;  // at the last set_poses()
    double x0 = 0, x1 = -1, y0 = 0, y1 = -1;
    double z1 = -1;  // highest vertex
  };
  std::vector<Piece> pieces_;
  // A grid over the pieces' x-y boxes at the last set_poses(): the pieces whose box meets each
  // cell, so a query tests only those (a rubble field has hundreds of pieces, and the oracle map
  // asks for tens of thousands of heights per tick).
  double grid_x0_ = 0.0, grid_y0_ = 0.0, grid_inv_cell_ = 1.0;
  int grid_nx_ = 0, grid_ny_ = 0;
  std::vector<uint32_t> cell_start_, cell_pieces_;
};

}  // namespace crawlbench::terrain
