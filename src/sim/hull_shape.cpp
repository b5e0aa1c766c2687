#include "sim/hull_shape.hpp"

#include <algorithm>

#include "sim/bullet_convert.hpp"

namespace crawlbench::sim {

ClimbingHullShape::ClimbingHullShape(const std::vector<core::Vec3>& points, double margin_m,
                                     int min_climbing_vertices) {
  for (const core::Vec3& p : points) addPoint(to_bt(p), false);
  // What optimizeConvexHull() does (the hull's vertices replace the points, in the computer's
  // order and rounding), keeping the computer's edges, which join those very vertices.
  btConvexHullComputer hull;
  if (m_unscaledPoints.size() > 0) {
    hull.compute(&m_unscaledPoints[0].getX(), sizeof(btVector3), m_unscaledPoints.size(), 0.0, 0.0);
    m_unscaledPoints.resize(0);
    for (int v = 0; v < hull.vertices.size(); ++v) m_unscaledPoints.push_back(hull.vertices[v]);
  }
  recalcLocalAabb();
  initializePolyhedralFeatures();
  setMargin(margin_m);
  if (hull.vertices.size() < std::max(2, min_climbing_vertices) || !build_edge_graph(hull)) {
    return;
  }
  // Bullet's narrow phase calls its vertex scan directly for btConvexHullShape's own type and
  // this shape's virtual function for a custom polyhedral one; the polyhedral contact clipping
  // stays (the type is still polyhedral).
  m_shapeType = CUSTOM_POLYHEDRAL_SHAPE_TYPE;
}

bool ClimbingHullShape::build_edge_graph(const btConvexHullComputer& hull) {
  const int n = hull.vertices.size();
  std::vector<std::vector<int>> adjacent(static_cast<size_t>(n));
  for (int e = 0; e < hull.edges.size(); ++e) {
    const btConvexHullComputer::Edge& edge = hull.edges[e];
    // Each edge comes as two half-edges, so this lists both ends' neighbours.
    adjacent[static_cast<size_t>(edge.getSourceVertex())].push_back(edge.getTargetVertex());
  }
  std::vector<int> first(1, 0), all;
  for (auto& list : adjacent) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    if (list.empty()) return false;
    all.insert(all.end(), list.begin(), list.end());
    first.push_back(static_cast<int>(all.size()));
  }
  first_neighbour_ = std::move(first);
  neighbours_ = std::move(all);
  // The table: a support vertex of each cell's centre direction, each found by climbing from
  // the previous cell's (the climb's answer is a maximum wherever it starts).
  start_of_cell_.assign(6 * kCubeCells * kCubeCells, 0);
  int previous = 0;
  for (int face = 0; face < 6; ++face) {
    for (int iu = 0; iu < kCubeCells; ++iu) {
      for (int iv = 0; iv < kCubeCells; ++iv) {
        const double u = -1.0 + (iu + 0.5) * 2.0 / kCubeCells;
        const double v = -1.0 + (iv + 0.5) * 2.0 / kCubeCells;
        btVector3 d(0, 0, 0);
        const int axis = face / 2;
        d[axis] = face % 2 == 0 ? 1.0 : -1.0;
        d[(axis + 1) % 3] = u;
        d[(axis + 2) % 3] = v;
        previous = climb(previous, d);
        start_of_cell_[static_cast<size_t>(cube_cell(d))] = previous;
      }
    }
  }
  return true;
}

int ClimbingHullShape::cube_cell(const btVector3& d) {
  const btVector3 a = d.absolute();
  const int axis = a.x() >= a.y() ? (a.x() >= a.z() ? 0 : 2) : (a.y() >= a.z() ? 1 : 2);
  const int face = 2 * axis + (d[axis] < 0 ? 1 : 0);
  if (!(a[axis] > 0)) return 0;  // the zero (or a non-finite) direction: any start will do
  const double scale = 0.5 * kCubeCells / a[axis];
  const auto cell = [&](double w) {
    const double f = (w + a[axis]) * scale;  // in [0, kCubeCells] for a finite direction
    return f >= kCubeCells ? kCubeCells - 1 : f > 0 ? static_cast<int>(f) : 0;
  };
  return (face * kCubeCells + cell(d[(axis + 1) % 3])) * kCubeCells + cell(d[(axis + 2) % 3]);
}

std::vector<int> ClimbingHullShape::neighbours(int i) const {
  if (!climbs()) return {};
  return std::vector<int>(neighbours_.begin() + first_neighbour_[static_cast<size_t>(i)],
                          neighbours_.begin() + first_neighbour_[static_cast<size_t>(i) + 1]);
}

int ClimbingHullShape::climb(int at, const btVector3& direction) const {
  const btVector3* points = getUnscaledPoints();
  double best = direction.dot(points[at]);
  // Uphill along edges: each move strictly raises the value, so the walk ends, and it ends at a
  // vertex no neighbour beats, which on a convex polytope is a maximum.
  for (bool moved = true; moved;) {
    moved = false;
    const int end = first_neighbour_[static_cast<size_t>(at) + 1];
    for (int k = first_neighbour_[static_cast<size_t>(at)]; k < end; ++k) {
      const int next = neighbours_[static_cast<size_t>(k)];
      const double value = direction.dot(points[next]);
      if (value > best) {
        best = value;
        at = next;
        moved = true;
      }
    }
  }
  return at;
}

btVector3 ClimbingHullShape::localGetSupportingVertexWithoutMargin(
    const btVector3& direction) const {
  if (!climbs()) return btConvexHullShape::localGetSupportingVertexWithoutMargin(direction);
  // With a scaling S the support of the scaled hull in d is S times the support of the points
  // in S d, as Bullet's scan computes it.
  const btVector3 scaled = direction * getLocalScaling();
  const int at = climb(start_of_cell_[static_cast<size_t>(cube_cell(scaled))], scaled);
  return getUnscaledPoints()[at] * getLocalScaling();
}

}  // namespace crawlbench::sim
