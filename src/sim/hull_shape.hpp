#pragma once
/// Convex hulls whose support mapping climbs the hull's edges instead of scanning its vertices.
///
/// GJK asks each shape of a pair for its support point several times per step. Bullet's
/// btConvexHullShape answers by testing every vertex, and the crawler's belt pieces have 92
/// (a chamfered half-stadium of 40 segments per circle): on the paper's step that scan was 18 %
/// of a closed-loop trial. On a convex polytope a vertex that no edge neighbour beats in a
/// direction is a maximum in that direction, so walking uphill along edges finds a support
/// vertex. The walk starts from a table: the support of the centre of each cell of a cube map
/// of directions, so it ends within a step or two. The vertices, the margin and the polyhedral
/// features (faces for contact clipping) are those of btConvexHullShape; only the search
/// differs. Where several vertices tie, the one returned may differ from the scan's (the value
/// is the same maximum). Hulls of few vertices, and single points, keep the scan.
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <LinearMath/btConvexHullComputer.h>

#include <memory>
#include <vector>

#include "core/frames.hpp"

namespace crawlbench::sim {

class ClimbingHullShape final : public btConvexHullShape {
 public:
  /// Below this many vertices the scan is as fast as a walk.
  static constexpr int kMinClimbingVertices = 24;
  /// The hull of `points` (interior points dropped), with `margin_m`; it climbs from
  /// `min_climbing_vertices` vertices on (at least 2).
  ClimbingHullShape(const std::vector<core::Vec3>& points, double margin_m,
                    int min_climbing_vertices = kMinClimbingVertices);

  btVector3 localGetSupportingVertexWithoutMargin(const btVector3& direction) const override;
  const char* getName() const override { return "ClimbingHull"; }

  /// Whether the search climbs (false: every vertex is scanned).
  bool climbs() const { return !first_neighbour_.empty(); }
  /// Edge neighbours of vertex i (indices into getPoints()).
  std::vector<int> neighbours(int i) const;

 private:
  bool build_edge_graph(const btConvexHullComputer& hull);
  int climb(int from, const btVector3& direction) const;
  static int cube_cell(const btVector3& direction);
  std::vector<int> first_neighbour_;  // per vertex, offsets into neighbours_, and one past the end
  std::vector<int> neighbours_;
  static constexpr int kCubeCells = 16;  // per edge of each cube face
  std::vector<int> start_of_cell_;       // per cube-map cell of directions, where a walk starts
};

}  // namespace crawlbench::sim
