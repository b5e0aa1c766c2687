#pragma once
/// The seams of a belt made of several convex pieces.
///
/// A belt is split into convex pieces because Bullet keeps at most four contact points per
/// piece and terrain (assets/crawler/generate_crawler.py). Where two pieces meet, each has a
/// face that the other covers; the belt's surface runs on across it. But each piece is a
/// convex body of its own, so where a terrain edge (a stair's nosing) touches the belt at a
/// seam, GJK finds the corner of a piece there, with a normal anywhere between the running
/// surface's and the seam face's. On `paper_robustness.yaml`'s stairs at 1/200 s (stairs#924)
/// a nosing under the seam of a track's rear and middle pieces carried the robot on normals
/// 16-18° off the belt's, which pushed it back down the flight with a quarter of their load:
/// it stalled. A real belt has no corner there. Near a seam the belt's surface is a prism
/// across the seam (its faces and edges run through it), so every physical normal there is
/// perpendicular to the seam's: `belt_seam_normal` takes the seam's component out.

#include <optional>
#include <vector>

#include "core/frames.hpp"

namespace crawlbench::sim {

/// A plane n·x + d = 0 with unit outward normal n (a face of a convex piece).
struct FacePlane {
  core::Vec3 n = core::Vec3::UnitZ();
  double d = 0.0;
  double distance(const core::Vec3& p) const { return n.dot(p) + d; }
};

/// The face planes of the convex hull of `points` (coplanar facets merged), outward normals.
std::vector<FacePlane> hull_face_planes(const std::vector<core::Vec3>& points);

/// The faces of one piece of a belt that another piece of the same belt covers (empty for a
/// belt of one piece).
struct BeltPieceSeams {
  std::vector<FacePlane> seams;
};

/// For the pieces of one belt, each a set of points in one common frame: the seams of each.
/// Two pieces meet at a seam where a face of one and a face of the other lie in one plane
/// (within 1e-5 m) with opposite normals.
std::vector<BeltPieceSeams> belt_seams(const std::vector<std::vector<core::Vec3>>& pieces);

/// The outward normal of a contact at p (on the piece, its frame) with outward normal n_out,
/// within `reach_m` of a seam: n_out without its component along each such seam's normal,
/// unit. nullopt away from seams, where n_out has no such component, or where it has nothing
/// else (a normal along the seam, which no contact with the belt's surface gives).
std::optional<core::Vec3> belt_seam_normal(const BeltPieceSeams& piece, const core::Vec3& p,
                                           const core::Vec3& n_out, double reach_m);

}  // namespace crawlbench::sim
