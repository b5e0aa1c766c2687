#pragma once
/// How a convex piece of rubble rests on the ground and on earlier pieces, in pure geometry:
/// pieces as vertices, edges and face planes; the height a piece must be lifted to rest on
/// another; its contacts with what lies below; whether its centre of mass is held inside them.
/// Used by the rubble generator (rubble.cpp), which lays pieces one by one. Inside terrain only.

#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "core/frames.hpp"

namespace crawlbench::terrain::resting {

using core::Vec2;
using core::Vec3;

inline constexpr double kInsideSlack = 1e-9;  // m
inline constexpr double kVertical = 1e-12;    // |n_z| below this: a vertical face
/// A gap below this is a contact, m.
inline constexpr double kContactTolerance = 0.002;
/// A contact supports only if its normal is within 60 deg of vertical (n_z >= cos 60): a piece
/// leaning on a steep side face or edge would slide off it.
inline constexpr double kSupportUp = 0.5;
/// Stability margin: the centre of mass lies this far inside the hull of the contacts seen from
/// above, at least kMinMargin and at least what a tilt of kTipAngle takes to carry it over the
/// hull's edge (height of the centre of mass above the contacts x tan(kTipAngle)).
inline constexpr double kMinMargin = 0.002;  // m
inline const double kTanTipAngle = std::tan(core::deg_to_rad(8.0));

using Edge = std::pair<uint32_t, uint32_t>;

struct Plane {
  Vec3 n;    // outward unit normal
  double d;  // n . x <= d inside
};

/// A convex piece in some pose: its vertices, its edges (between two different faces; the
/// diagonals of flat faces are left out) and its face planes.
struct Convex {
  std::vector<Vec3> vertices;
  std::vector<Edge> edges;
  std::vector<Plane> planes;
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;  // x-y bounds
  double z0 = 0, z1 = 0;                  // z bounds
  bool loose = false;
};

/// Sets c's x, y and z bounds from its vertices.
void update_bounds(Convex& c);

/// Whether the x-y bounds of a and b overlap.
bool bounds_overlap(const Convex& a, const Convex& b);

/// The z range [lo, hi] of the vertical line through (x, y) inside the convex piece; false if
/// the line misses it.
bool column(const Convex& c, double x, double y, double& lo, double& hi);

/// Where the x-y projections of segments a-b and c-d cross: the parameters (t along a-b, u along
/// c-d), both in [0, 1]; none when they are parallel or do not meet.
std::optional<std::pair<double, double>> crossing_xy(const Vec3& a, const Vec3& b, const Vec3& c,
                                                     const Vec3& d);

/// As column, and the vertical components of the (unit) normals of the faces that bound the
/// line there: up_lo of the bottom face (pointing down, so up_lo = -n_z), up_hi of the top face.
/// Where two faces meet (an edge, a vertex) the flatter counts.
bool column_normals(const Convex& c, double x, double y, double& lo, double& hi, double& up_lo,
                    double& up_hi);

/// Visits the vertices of the arrangement of the projected edges of P (above) and Q (below)
/// where both have surface: a vertex of one piece over or under the other, or a crossing of two
/// edges. visit(x, y, z_P, z_Q, up) gets P's bottom and Q's top there (at an edge crossing the
/// two edges' heights, which bound the gap from above) and the vertical component of the unit
/// normal a contact there would have (of the face touched, or across two crossing edges). The
/// difference of a concave and a convex piecewise-linear function (bottom of P minus top of Q)
/// has its extremes at such points.
template <class Visit>
void for_each_arrangement_point(const Convex& P, const Convex& Q, Visit&& visit) {
  double lo, hi, up_lo, up_hi;
  for (const Vec3& v : Q.vertices) {
    if (v.x() < P.x0 || v.x() > P.x1 || v.y() < P.y0 || v.y() > P.y1) continue;
    if (column_normals(P, v.x(), v.y(), lo, hi, up_lo, up_hi)) {
      visit(v.x(), v.y(), lo, v.z(), up_lo);
    }
  }
  for (const Vec3& u : P.vertices) {
    if (u.x() < Q.x0 || u.x() > Q.x1 || u.y() < Q.y0 || u.y() > Q.y1) continue;
    if (column_normals(Q, u.x(), u.y(), lo, hi, up_lo, up_hi)) {
      visit(u.x(), u.y(), u.z(), hi, up_hi);
    }
  }
  for (const auto& [qa, qb] : Q.edges) {
    const Vec3& a = Q.vertices[qa];
    const Vec3& b = Q.vertices[qb];
    if (std::max(a.x(), b.x()) < P.x0 || std::min(a.x(), b.x()) > P.x1 ||
        std::max(a.y(), b.y()) < P.y0 || std::min(a.y(), b.y()) > P.y1) {
      continue;
    }
    for (const auto& [pa, pb] : P.edges) {
      const Vec3& c = P.vertices[pa];
      const Vec3& d = P.vertices[pb];
      const auto crossing = crossing_xy(a, b, c, d);
      if (!crossing) continue;
      const auto [t, u] = *crossing;
      const Vec3 n = (b - a).cross(d - c);
      visit(a.x() + t * (b.x() - a.x()), a.y() + t * (b.y() - a.y()), c.z() + u * (d.z() - c.z()),
            a.z() + t * (b.z() - a.z()), std::abs(n.z()) / n.norm());
    }
  }
}

/// How far P must be raised so that it rests on Q (the largest top_Q - bottom_P over the
/// overlap of their projections, at the points for_each_arrangement_point visits), or `best` if
/// that is larger: candidates that cannot beat `best` are skipped.
double lift_onto(const Convex& P, const Convex& Q, double best);

/// Convex hull of points in x-y (Andrew's monotone chain), counter-clockwise, without collinear
/// points.
std::vector<Vec2> hull_2d(std::vector<Vec2> p);

/// The smallest signed distance from q to the edges of a counter-clockwise convex polygon
/// (> 0 inside); -inf for fewer than 3 corners.
double inside_distance(const std::vector<Vec2>& hull, const Vec2& q);

/// The margin by which the centre of mass must lie inside its support: kMinMargin, and at least
/// what keeps it from tipping over when tilted by the tip angle.
double stability_margin(double height_above_support);

/// Where a piece touches what lies below it: the contact points (on the piece), whether it
/// touches the ground and which earlier pieces it touches.
struct Contacts {
  std::vector<Vec3> points;
  bool ground = false;
  std::vector<size_t> pieces;
};

/// static_only: leave the loose pieces out (what holds up a static piece).
Contacts contacts_of(const Convex& P, const std::vector<Convex>& placed,
                     const std::vector<size_t>& near, bool static_only);

/// Whether the centre of mass c is over the hull of the contacts, with the stability margin.
bool is_stable(const Contacts& contacts, const Vec3& c);

}  // namespace crawlbench::terrain::resting
