#include "sim/belt_seams.hpp"

#include <LinearMath/btConvexHullComputer.h>

#include <cmath>

namespace crawlbench::sim {

namespace {

constexpr double kParallel = 0.9999;  // cosine: two normals this close are one direction
// Points and planes this close are one: mesh files hold micrometres (the crawler's OBJ six
// decimals of a metre), so a chamfer's corners lie up to ~1e-6 m off its fitted plane.
constexpr double kCoplanar_m = 1e-5;

bool same_plane(const FacePlane& a, const FacePlane& b) {
  return a.n.dot(b.n) > kParallel && std::abs(a.d - b.d) < kCoplanar_m;
}

void add_unique(std::vector<FacePlane>& planes, const FacePlane& plane) {
  for (const FacePlane& p : planes) {
    if (same_plane(p, plane)) return;
  }
  planes.push_back(plane);
}

}  // namespace

std::vector<FacePlane> hull_face_planes(const std::vector<core::Vec3>& points) {
  std::vector<FacePlane> planes;
  if (points.size() < 4) return planes;
  std::vector<double> coords;
  coords.reserve(3 * points.size());
  core::Vec3 centroid = core::Vec3::Zero();
  for (const core::Vec3& p : points) {
    coords.insert(coords.end(), {p.x(), p.y(), p.z()});
    centroid += p;
  }
  centroid /= static_cast<double>(points.size());
  btConvexHullComputer hull;
  hull.compute(coords.data(), 3 * sizeof(double), static_cast<int>(points.size()), 0.0, 0.0);
  for (int f = 0; f < hull.faces.size(); ++f) {
    // Newell's normal of the face's polygon (robust for a polygon of many nearly collinear
    // vertices, as a chamfered arc's faces are).
    const btConvexHullComputer::Edge* first = &hull.edges[hull.faces[f]];
    const btConvexHullComputer::Edge* e = first;
    core::Vec3 n = core::Vec3::Zero();
    core::Vec3 mean = core::Vec3::Zero();
    int count = 0;
    do {
      const btVector3& a = hull.vertices[e->getSourceVertex()];
      const btVector3& b = hull.vertices[e->getTargetVertex()];
      n += core::Vec3((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()),
                      (a.x() - b.x()) * (a.y() + b.y()));
      mean += core::Vec3(a.x(), a.y(), a.z());
      ++count;
      e = e->getNextEdgeOfFace();
    } while (e != first && count <= hull.edges.size());
    if (count < 3 || !(n.norm() > 1e-15)) continue;
    mean /= count;
    FacePlane plane{n.normalized(), 0.0};
    if (plane.n.dot(centroid - mean) > 0) plane.n = -plane.n;  // outward
    plane.d = -plane.n.dot(mean);
    add_unique(planes, plane);
  }
  return planes;
}

std::vector<BeltPieceSeams> belt_seams(const std::vector<std::vector<core::Vec3>>& pieces) {
  std::vector<std::vector<FacePlane>> faces;
  for (const auto& points : pieces) faces.push_back(hull_face_planes(points));
  std::vector<BeltPieceSeams> out(pieces.size());
  for (size_t a = 0; a < pieces.size(); ++a) {
    for (size_t b = a + 1; b < pieces.size(); ++b) {
      for (const FacePlane& fa : faces[a]) {
        for (const FacePlane& fb : faces[b]) {
          // Opposite normals, one plane: n_b = −n_a and d_b = −d_a.
          if (fa.n.dot(fb.n) < -kParallel && std::abs(fa.d + fb.d) < kCoplanar_m) {
            add_unique(out[a].seams, fa);
            add_unique(out[b].seams, fb);
          }
        }
      }
    }
  }
  return out;
}

std::optional<core::Vec3> belt_seam_normal(const BeltPieceSeams& piece, const core::Vec3& p,
                                           const core::Vec3& n_out, double reach_m) {
  core::Vec3 n = n_out;
  bool near_seam = false;
  for (const FacePlane& seam : piece.seams) {
    if (!(std::abs(seam.distance(p)) < reach_m)) continue;
    near_seam = true;
    n -= n.dot(seam.n) * seam.n;
  }
  if (!near_seam || !(n.norm() > 1e-6)) return std::nullopt;
  n.normalize();
  if (n.dot(n_out) > 1.0 - 1e-12) return std::nullopt;
  return n;
}

}  // namespace crawlbench::sim
