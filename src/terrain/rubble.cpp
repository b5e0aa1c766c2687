// Rubble: debris laid out one piece at a time as it could lie (a stacking rule in pure
// geometry, no physics engine), until the requested share of the field is covered seen from
// above. Each piece is turned on to a face it can stand on, given a random yaw and position and
// dropped straight down. On the ground it lies flat on that face. On earlier pieces it settles:
// a pattern search over its tilt (about its centre of mass, at most tilt_max) for the lowest
// centre of mass after the drop, a local minimum of potential energy without penetration, i.e.
// a resting pose. Then its contacts (where the gap to what lies below is under 2 mm and the
// surface is no steeper than 60 deg) must hold its centre of mass inside their convex hull seen
// from above, with a margin; otherwise the draw is rejected (it would tip over, slide off or
// stands on a corner or an edge). A static piece must do so on the ground and static pieces
// alone, and one that lands on a loose piece is rejected, so no static piece rests on a loose one.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <vector>

#include "core/error.hpp"
#include "terrain/course.hpp"
#include "terrain/mesh_builder.hpp"

namespace crawlbench::terrain {

using core::Vec2;
using core::Vec3;

namespace {

constexpr double kCoverageCell = 0.02;  // m: raster on which coverage is counted
constexpr double kInsideSlack = 1e-9;   // m
constexpr double kVertical = 1e-12;     // |n_z| below this: a vertical face
// A gap below this is a contact, m.
constexpr double kContactTolerance = 0.002;
// A contact supports only if its normal is within 60 deg of vertical (n_z >= cos 60): a piece
// leaning on a steep side face or edge would slide off it.
constexpr double kSupportUp = 0.5;
// Stability margin: the centre of mass lies this far inside the hull of the contacts seen from
// above, at least kMinMargin and at least what a tilt of kTipAngle takes to carry it over the
// hull's edge (height of the centre of mass above the contacts x tan(kTipAngle)).
constexpr double kMinMargin = 0.002;  // m
const double kTanTipAngle = std::tan(core::deg_to_rad(8.0));
// Pattern search over the tilt: first step tilt_max / 2, halved until below this.
constexpr double kMinStep = core::deg_to_rad(0.2);  // rad
constexpr int kMaxEvaluations = 400;

using Edge = std::pair<uint32_t, uint32_t>;

struct Plane {
  Vec3 n;    // outward unit normal
  double d;  // n . x <= d inside
};

// A convex piece in some pose: its vertices, its edges (between two different faces; the
// diagonals of flat faces are left out) and its face planes.
struct Convex {
  std::vector<Vec3> vertices;
  std::vector<Edge> edges;
  std::vector<Plane> planes;
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;  // x-y bounds
  double z0 = 0, z1 = 0;                  // z bounds
  bool loose = false;
};

void update_bounds(Convex& c) {
  c.x0 = c.y0 = c.z0 = std::numeric_limits<double>::infinity();
  c.x1 = c.y1 = c.z1 = -c.x0;
  for (const Vec3& v : c.vertices) {
    c.x0 = std::min(c.x0, v.x());
    c.x1 = std::max(c.x1, v.x());
    c.y0 = std::min(c.y0, v.y());
    c.y1 = std::max(c.y1, v.y());
    c.z0 = std::min(c.z0, v.z());
    c.z1 = std::max(c.z1, v.z());
  }
}

bool bounds_overlap(const Convex& a, const Convex& b) {
  return a.x1 >= b.x0 && a.x0 <= b.x1 && a.y1 >= b.y0 && a.y0 <= b.y1;
}

// The z range [lo, hi] of the vertical line through (x, y) inside the convex piece; false if
// the line misses it.
bool column(const Convex& c, double x, double y, double& lo, double& hi) {
  lo = -std::numeric_limits<double>::infinity();
  hi = std::numeric_limits<double>::infinity();
  for (const Plane& p : c.planes) {
    const double rhs = p.d - p.n.x() * x - p.n.y() * y;
    if (p.n.z() > kVertical) {
      hi = std::min(hi, rhs / p.n.z());
    } else if (p.n.z() < -kVertical) {
      lo = std::max(lo, rhs / p.n.z());
    } else if (rhs < -kInsideSlack) {
      return false;
    }
  }
  return lo <= hi + kInsideSlack;
}

// Where the x-y projections of segments a-b and c-d cross: the parameters (t along a-b, u along
// c-d), both in [0, 1]; none when they are parallel or do not meet.
std::optional<std::pair<double, double>> crossing_xy(const Vec3& a, const Vec3& b, const Vec3& c,
                                                     const Vec3& d) {
  const double r_x = b.x() - a.x(), r_y = b.y() - a.y();
  const double s_x = d.x() - c.x(), s_y = d.y() - c.y();
  const double denom = r_x * s_y - r_y * s_x;
  if (std::abs(denom) < 1e-14) return std::nullopt;
  const double w_x = c.x() - a.x(), w_y = c.y() - a.y();
  const double t = (w_x * s_y - w_y * s_x) / denom;
  if (t < 0 || t > 1) return std::nullopt;
  const double u = (w_x * r_y - w_y * r_x) / denom;
  if (u < 0 || u > 1) return std::nullopt;
  return std::pair{t, u};
}

// As column, and the vertical components of the (unit) normals of the faces that bound the
// line there: up_lo of the bottom face (pointing down, so up_lo = -n_z), up_hi of the top face.
// Where two faces meet (an edge, a vertex) the flatter counts.
bool column_normals(const Convex& c, double x, double y, double& lo, double& hi, double& up_lo,
                    double& up_hi) {
  lo = -std::numeric_limits<double>::infinity();
  hi = std::numeric_limits<double>::infinity();
  up_lo = up_hi = 0.0;
  for (const Plane& p : c.planes) {
    const double rhs = p.d - p.n.x() * x - p.n.y() * y;
    if (p.n.z() > kVertical) {
      const double z = rhs / p.n.z();
      if (z < hi - 1e-12 || (z <= hi + 1e-12 && p.n.z() > up_hi)) {
        hi = std::min(hi, z);
        up_hi = p.n.z();
      }
    } else if (p.n.z() < -kVertical) {
      const double z = rhs / p.n.z();
      if (z > lo + 1e-12 || (z >= lo - 1e-12 && -p.n.z() > up_lo)) {
        lo = std::max(lo, z);
        up_lo = -p.n.z();
      }
    } else if (rhs < -kInsideSlack) {
      return false;
    }
  }
  return lo <= hi + kInsideSlack;
}

// Visits the vertices of the arrangement of the projected edges of P (above) and Q (below)
// where both have surface: a vertex of one piece over or under the other, or a crossing of two
// edges. visit(x, y, z_P, z_Q, up) gets P's bottom and Q's top there (at an edge crossing the
// two edges' heights, which bound the gap from above) and the vertical component of the unit
// normal a contact there would have (of the face touched, or across two crossing edges). The
// difference of a concave and a convex piecewise-linear function (bottom of P minus top of Q)
// has its extremes at such points.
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

// How far P must be raised so that it rests on Q (the largest top_Q - bottom_P over the
// overlap of their projections, at the points for_each_arrangement_point visits), or `best` if
// that is larger: candidates that cannot beat `best` are skipped.
double lift_onto(const Convex& P, const Convex& Q, double best) {
  double lo, hi;
  for (const Vec3& v : Q.vertices) {
    if (v.z() - P.z0 <= best) continue;
    if (v.x() < P.x0 || v.x() > P.x1 || v.y() < P.y0 || v.y() > P.y1) continue;
    if (column(P, v.x(), v.y(), lo, hi)) best = std::max(best, v.z() - lo);
  }
  for (const Vec3& u : P.vertices) {
    if (Q.z1 - u.z() <= best) continue;
    if (u.x() < Q.x0 || u.x() > Q.x1 || u.y() < Q.y0 || u.y() > Q.y1) continue;
    if (column(Q, u.x(), u.y(), lo, hi)) best = std::max(best, hi - u.z());
  }
  // P's edges that can matter: over Q's bounds and low enough to beat `best`.
  constexpr size_t kMaxEdges = 64;
  std::array<uint32_t, kMaxEdges> near_edges;
  size_t n_near = 0;
  for (size_t k = 0; k < P.edges.size() && n_near < kMaxEdges; ++k) {
    const Vec3& c = P.vertices[P.edges[k].first];
    const Vec3& d = P.vertices[P.edges[k].second];
    if (Q.z1 - std::min(c.z(), d.z()) <= best) continue;
    if (std::max(c.x(), d.x()) < Q.x0 || std::min(c.x(), d.x()) > Q.x1 ||
        std::max(c.y(), d.y()) < Q.y0 || std::min(c.y(), d.y()) > Q.y1) {
      continue;
    }
    near_edges[n_near++] = static_cast<uint32_t>(k);
  }
  const bool all_edges = P.edges.size() > kMaxEdges;  // never for rubble shapes
  const size_t n_edges = all_edges ? P.edges.size() : n_near;
  for (const auto& [qa, qb] : Q.edges) {
    const Vec3& a = Q.vertices[qa];
    const Vec3& b = Q.vertices[qb];
    if (std::max(a.z(), b.z()) - P.z0 <= best) continue;
    if (std::max(a.x(), b.x()) < P.x0 || std::min(a.x(), b.x()) > P.x1 ||
        std::max(a.y(), b.y()) < P.y0 || std::min(a.y(), b.y()) > P.y1) {
      continue;
    }
    for (size_t k = 0; k < n_edges; ++k) {
      const auto& [pa, pb] = P.edges[all_edges ? k : near_edges[k]];
      const Vec3& c = P.vertices[pa];
      const Vec3& d = P.vertices[pb];
      if (std::max(a.z(), b.z()) - std::min(c.z(), d.z()) <= best) continue;
      const auto crossing = crossing_xy(a, b, c, d);
      if (!crossing) continue;
      const auto [t, u] = *crossing;
      best = std::max(best, (a.z() + t * (b.z() - a.z())) - (c.z() + u * (d.z() - c.z())));
    }
  }
  return best;
}

// Convex hull of points in x-y (Andrew's monotone chain), counter-clockwise, without collinear
// points.
std::vector<Vec2> hull_2d(std::vector<Vec2> p) {
  if (p.size() < 3) return p;
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::vector<Vec2> h(2 * p.size());
  size_t k = 0;
  const auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k > 0 ? k - 1 : 0);
  return h;
}

// The smallest signed distance from q to the edges of a counter-clockwise convex polygon
// (> 0 inside); -inf for fewer than 3 corners.
double inside_distance(const std::vector<Vec2>& hull, const Vec2& q) {
  if (hull.size() < 3) return -std::numeric_limits<double>::infinity();
  double best = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < hull.size(); ++k) {
    const Vec2& a = hull[k];
    const Vec2& b = hull[(k + 1) % hull.size()];
    const Vec2 e = b - a;
    const double length = e.norm();
    if (length < 1e-12) continue;
    best = std::min(best, (e.x() * (q.y() - a.y()) - e.y() * (q.x() - a.x())) / length);
  }
  return best;
}

// The margin by which the centre of mass must lie inside its support: kMinMargin, and at least
// what keeps it from tipping over when tilted by the tip angle.
double stability_margin(double height_above_support) {
  return std::max(kMinMargin, std::max(0.0, height_above_support) * kTanTipAngle);
}

// One random piece in its own frame (about the origin; z is its thickness), before it is laid
// on a face.
TerrainMesh random_shape(const RubbleSpec& spec, core::Rng& rng, std::string& kind) {
  const double weights[4] = {spec.box_weight, spec.slab_weight, spec.prism_weight,
                             spec.pipe_weight};
  double pick = rng.uniform(0.0, weights[0] + weights[1] + weights[2] + weights[3]);
  int type = 0;
  while (type < 3 && pick >= weights[type]) pick -= weights[type++];
  while (weights[type] <= 0) --type;  // rounding at the very top of the range
  TerrainMesh shape;
  const double size_mid = 0.5 * (spec.size_min_m + spec.size_max_m);
  const double length = rng.uniform(spec.size_min_m, spec.size_max_m);
  const double height = rng.uniform(spec.height_min_m, spec.height_max_m);
  // The x-z plane of P as the x-y plane of a prism frame F (z_F = -y_P): prisms and pipes
  // lie on their side.
  core::Pose X_PF = core::Pose::Identity();
  X_PF.linear() << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  switch (type) {
    case 0: {
      kind = "box";
      const double w = rng.uniform(spec.size_min_m, spec.size_max_m);
      add_box(shape, Vec3(-length / 2, -w / 2, -height / 2), Vec3(length / 2, w / 2, height / 2));
      break;
    }
    case 1: {
      kind = "slab";
      const double l = rng.uniform(size_mid, spec.size_max_m);
      const double w = rng.uniform(size_mid, spec.size_max_m);
      const double t = std::max(0.5 * height, 0.5 * spec.height_min_m);
      add_box(shape, Vec3(-l / 2, -w / 2, -t / 2), Vec3(l / 2, w / 2, t / 2));
      break;
    }
    case 2: {
      kind = "prism";
      const double base = rng.uniform(spec.size_min_m, spec.size_max_m);
      const double apex = rng.uniform(-0.4, 0.4) * base;
      const std::array<Vec2, 3> triangle = {Vec2(-base / 2, -height / 2),
                                            Vec2(base / 2, -height / 2), Vec2(apex, height / 2)};
      X_PF.translation() = Vec3(0, length / 2, 0);
      add_prism(shape, triangle, length, X_PF);
      break;
    }
    default: {
      kind = "pipe";
      std::vector<Vec2> circle;
      for (int k = 0; k < 12; ++k) {
        const double a = 2 * core::kPi * k / 12;
        circle.emplace_back(0.5 * height * std::cos(a), 0.5 * height * std::sin(a));
      }
      X_PF.translation() = Vec3(0, length / 2, 0);
      add_prism(shape, circle, length, X_PF);
      break;
    }
  }
  return shape;
}

// A face of a shape on which it can be laid: its outward normal and its area.
struct Face {
  Vec3 n;
  double area;
};

// A random shape ready to be laid: its mesh with the centre of mass (of the uniform solid) at
// the origin, its edges and planes, its volume and the faces it can stand on.
struct Shape {
  TerrainMesh mesh;
  std::string kind;  // box, slab, prism or pipe
  std::vector<Edge> edges;
  std::vector<Plane> planes;
  std::vector<Face> faces;  // stable ones not thicker than allowed
  double volume = 0.0;
  double radius = 0.0;  // largest distance of a vertex from the centre of mass
};

Shape make_shape(const RubbleSpec& spec, core::Rng& rng) {
  Shape s;
  s.mesh = random_shape(spec, rng, s.kind);
  std::vector<Vec3>& v = s.mesh.vertices_W;
  // Centre of mass: tetrahedra from the origin to every triangle.
  Vec3 moment = Vec3::Zero();
  for (const auto& t : s.mesh.triangles) {
    const double volume = v[t[0]].dot(v[t[1]].cross(v[t[2]])) / 6;
    s.volume += volume;
    moment += volume * (v[t[0]] + v[t[1]] + v[t[2]]) / 4;
  }
  const Vec3 centroid = moment / s.volume;
  double z_lo = std::numeric_limits<double>::infinity(), z_hi = -z_lo;
  for (Vec3& p : v) {
    z_lo = std::min(z_lo, p.z());
    z_hi = std::max(z_hi, p.z());
    p -= centroid;
    s.radius = std::max(s.radius, p.norm());
  }
  const double thickest = std::max(spec.height_max_m, z_hi - z_lo) + 1e-9;
  // Faces: triangles grouped by plane.
  std::vector<int> face_of(s.mesh.triangles.size());
  std::vector<double> areas;
  for (size_t k = 0; k < s.mesh.triangles.size(); ++k) {
    const auto& t = s.mesh.triangles[k];
    const Vec3 cross = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]);
    const Vec3 n = cross.normalized();
    const double d = n.dot(v[t[0]]);
    int f = 0;
    while (f < static_cast<int>(s.planes.size()) &&
           !((s.planes[f].n - n).norm() < 1e-9 && std::abs(s.planes[f].d - d) < 1e-9)) {
      ++f;
    }
    if (f == static_cast<int>(s.planes.size())) {
      s.planes.push_back({n, d});
      areas.push_back(0.0);
    }
    face_of[k] = f;
    areas[f] += 0.5 * cross.norm();
  }
  // Edges between different faces; each face's boundary (directed, counter-clockwise seen from
  // outside) gives the distance of the centre of mass's projection from its border.
  std::vector<std::pair<Edge, size_t>> directed;  // (from, to) -> triangle, sorted
  for (size_t k = 0; k < s.mesh.triangles.size(); ++k) {
    const auto& t = s.mesh.triangles[k];
    for (int e = 0; e < 3; ++e) directed.push_back({{t[e], t[(e + 1) % 3]}, k});
  }
  std::sort(directed.begin(), directed.end());
  const auto triangle_of = [&](const Edge& e) -> std::optional<size_t> {
    const auto it =
        std::lower_bound(directed.begin(), directed.end(), std::pair<Edge, size_t>{e, 0});
    if (it == directed.end() || it->first != e) return std::nullopt;
    return it->second;
  };
  std::vector<double> border(s.planes.size(), std::numeric_limits<double>::infinity());
  for (const auto& [edge, k] : directed) {
    const auto twin = triangle_of({edge.second, edge.first});
    if (twin && face_of[*twin] == face_of[k]) continue;
    if (edge.first < edge.second) s.edges.push_back(edge);
    const Plane& p = s.planes[face_of[k]];
    const Vec3& a = v[edge.first];
    const Vec3 e = v[edge.second] - a;
    const Vec3 foot = p.d * p.n;  // the centre of mass projected on to the face's plane
    border[face_of[k]] = std::min(border[face_of[k]], e.cross(foot - a).dot(p.n) / e.norm());
  }
  for (size_t f = 0; f < s.planes.size(); ++f) {
    const Plane& p = s.planes[f];
    double thickness = 0.0;
    for (const Vec3& q : v) thickness = std::max(thickness, p.d - p.n.dot(q));
    if (border[f] >= stability_margin(p.d) && thickness <= thickest) {
      s.faces.push_back({p.n, areas[f]});
    }
  }
  return s;
}

// Puts a shape in a pose (rotation R, centre of mass at c) into P (whose edges must be the
// shape's).
void place(const Shape& s, const core::Mat3& R, const Vec3& c, Convex& P) {
  P.vertices.resize(s.mesh.vertices_W.size());
  for (size_t i = 0; i < P.vertices.size(); ++i) P.vertices[i] = R * s.mesh.vertices_W[i] + c;
  P.planes.resize(s.planes.size());
  for (size_t i = 0; i < P.planes.size(); ++i) {
    const Vec3 n = R * s.planes[i].n;
    P.planes[i] = {n, s.planes[i].d + n.dot(c)};
  }
  update_bounds(P);
}

// Where a piece touches what lies below it: the contact points (on the piece), whether it
// touches the ground and which earlier pieces it touches.
struct Contacts {
  std::vector<Vec3> points;
  bool ground = false;
  std::vector<size_t> pieces;
};

// static_only: leave the loose pieces out (what holds up a static piece).
Contacts contacts_of(const Convex& P, const std::vector<Convex>& placed,
                     const std::vector<size_t>& near, bool static_only) {
  Contacts c;
  for (const Vec3& u : P.vertices) {
    if (u.z() < kContactTolerance) {
      c.points.push_back(u);
      c.ground = true;
    }
  }
  for (size_t q : near) {
    const Convex& Q = placed[q];
    if ((static_only && Q.loose) || !bounds_overlap(P, Q)) continue;
    bool touches = false;
    for_each_arrangement_point(P, Q, [&](double x, double y, double z_p, double z_q, double up) {
      if (z_p - z_q < kContactTolerance && up >= kSupportUp) {
        c.points.emplace_back(x, y, z_p);
        touches = true;
      }
    });
    if (touches) c.pieces.push_back(q);
  }
  return c;
}

// Whether the centre of mass c is over the hull of the contacts, with the stability margin.
bool is_stable(const Contacts& contacts, const Vec3& c) {
  if (contacts.points.size() < 3) return false;
  std::vector<Vec2> xy;
  double z = 0.0;
  for (const Vec3& p : contacts.points) {
    xy.emplace_back(p.x(), p.y());
    z += p.z();
  }
  z /= static_cast<double>(contacts.points.size());
  return inside_distance(hull_2d(std::move(xy)), Vec2(c.x(), c.y())) >= stability_margin(c.z() - z);
}

}  // namespace

Piece make_rubble_piece(const RubbleSpec& spec, core::Rng& rng, RubbleStats* stats) {
  Piece piece;
  RubbleStats counts;
  const double fx0 = spec.distance_m;
  const double fx1 = spec.distance_m + spec.length_m;
  const double fy1 = spec.field_width_m / 2;
  const double fy0 = -fy1;
  const int cells_x = std::max(1, static_cast<int>(std::round(spec.length_m / kCoverageCell)));
  const int cells_y = std::max(1, static_cast<int>(std::round(spec.field_width_m / kCoverageCell)));
  const double cell_x = spec.length_m / cells_x;
  const double cell_y = spec.field_width_m / cells_y;
  std::vector<uint8_t> covered(static_cast<size_t>(cells_x) * cells_y, 0);
  size_t covered_count = 0;
  const size_t target = static_cast<size_t>(std::ceil(spec.density * covered.size()));

  std::vector<Convex> placed;
  std::vector<size_t> near;
  Convex P;
  int attempts = 0;
  int pieces = 0;
  while (covered_count < target) {
    if (pieces >= spec.max_pieces || attempts > 20 * spec.max_pieces) {
      char message[256];
      std::snprintf(message, sizeof(message),
                    "rubble: covered only %.1f%% of the field with %d pieces (density %.2f "
                    "requested); raise max_pieces or lower the density",
                    100.0 * covered_count / covered.size(), pieces, spec.density);
      throw core::InputError(message);
    }
    ++attempts;
    const Shape shape = make_shape(spec, rng);
    const bool loose = spec.material_density_kg_m3 * shape.volume <= spec.loose_max_mass_kg;
    // A face to lie on, chosen by area, turned face down, and a random yaw.
    double total_area = 0.0;
    for (const Face& f : shape.faces) total_area += f.area;
    double pick = rng.uniform(0.0, total_area);
    size_t face = 0;
    while (face + 1 < shape.faces.size() && pick >= shape.faces[face].area) {
      pick -= shape.faces[face++].area;
    }
    const double yaw = rng.uniform(0.0, 2 * core::kPi);
    const double cx = rng.uniform(0.0, 1.0);
    const double cy = rng.uniform(0.0, 1.0);
    if (shape.faces.empty()) {
      ++counts.rejected_unstable;
      continue;
    }
    const core::Mat3 R_flat =
        core::rot_z(yaw) *
        Eigen::Quaterniond::FromTwoVectors(shape.faces[face].n, -Vec3::UnitZ()).toRotationMatrix();
    // Keep the whole footprint inside the field.
    P.edges = shape.edges;
    place(shape, R_flat, Vec3::Zero(), P);
    const double px0 = fx0 - P.x0, px1 = fx1 - P.x1;
    const double py0 = fy0 - P.y0, py1 = fy1 - P.y1;
    if (px1 <= px0 || py1 <= py0) {  // larger than the field: draw another
      ++counts.rejected_outside;
      continue;
    }
    const double x = px0 + cx * (px1 - px0);
    const double y = py0 + cy * (py1 - py0);
    near.clear();
    for (size_t q = 0; q < placed.size(); ++q) {
      const Convex& Q = placed[q];
      if (Q.x1 >= x - shape.radius && Q.x0 <= x + shape.radius && Q.y1 >= y - shape.radius &&
          Q.y0 <= y + shape.radius) {
        near.push_back(q);
      }
    }
    // Highest first, so that the bound below skips most of the others.
    std::sort(near.begin(), near.end(), [&](size_t a, size_t b) {
      return placed[a].z1 > placed[b].z1 || (placed[a].z1 == placed[b].z1 && a < b);
    });
    // The height of the centre of mass after a straight drop with rotation R; leaves the
    // dropped piece in P. `on_ground`: it rests on the ground alone.
    int evaluations = 0;
    const auto drop = [&](const core::Mat3& R, bool* on_ground = nullptr) {
      ++evaluations;
      place(shape, R, Vec3(x, y, 0.0), P);
      const double ground = -P.z0;
      double lift = ground;
      for (size_t q : near) {
        const Convex& Q = placed[q];
        // Q cannot raise P more than its top above P's bottom.
        if (Q.z1 - P.z0 > lift && bounds_overlap(P, Q)) lift = lift_onto(P, Q, lift);
      }
      for (Vec3& v : P.vertices) v.z() += lift;
      for (Plane& p : P.planes) p.d += p.n.z() * lift;
      P.z0 += lift;
      P.z1 += lift;
      if (on_ground) *on_ground = lift <= ground;
      return lift;
    };
    bool on_ground = false;
    double best = drop(R_flat, &on_ground);
    core::Mat3 R = R_flat;
    bool settled = false;
    if (!on_ground && !loose) {
      // A static piece that lands on a loose one is rejected before it settles: it would still
      // lean on it (or tip off it) in nearly every case.
      bool on_loose = false;
      for (size_t q : near) {
        const Convex& Q = placed[q];
        if (Q.loose && Q.z1 + kContactTolerance > P.z0 && bounds_overlap(P, Q)) {
          for_each_arrangement_point(P, Q, [&](double, double, double z_p, double z_q, double) {
            on_loose = on_loose || z_p - z_q < kContactTolerance;
          });
        }
      }
      if (on_loose) {
        ++counts.rejected_on_loose;
        continue;
      }
    }
    if (!on_ground) {
      // Settle: a pattern search over the tilt (a rotation vector (a, b, 0) applied about the
      // centre of mass, |(a, b)| <= tilt_max) for the lowest centre of mass.
      const auto rotation = [&](double a, double b) {
        const double angle = std::hypot(a, b);
        if (angle < 1e-15) return R_flat;
        return core::Mat3(Eigen::AngleAxisd(angle, Vec3(a / angle, b / angle, 0)) * R_flat);
      };
      static const double kDirections[8][2] = {{1, 0},
                                               {0, 1},
                                               {-1, 0},
                                               {0, -1},
                                               {M_SQRT1_2, M_SQRT1_2},
                                               {-M_SQRT1_2, M_SQRT1_2},
                                               {-M_SQRT1_2, -M_SQRT1_2},
                                               {M_SQRT1_2, -M_SQRT1_2}};
      double a = 0.0, b = 0.0;
      double step = 0.25 * spec.tilt_max_rad;
      int first = 0;  // the direction that last improved is polled first
      while (step >= kMinStep && evaluations < kMaxEvaluations) {
        bool improved = false;
        for (int k = 0; k < 8 && !improved; ++k) {
          const int dir = (first + k) % 8;
          double ta = a + step * kDirections[dir][0], tb = b + step * kDirections[dir][1];
          const double angle = std::hypot(ta, tb);
          if (angle > spec.tilt_max_rad) {
            ta *= spec.tilt_max_rad / angle;
            tb *= spec.tilt_max_rad / angle;
          }
          if (std::abs(ta - a) + std::abs(tb - b) < 1e-12) continue;
          const double h = drop(rotation(ta, tb));
          if (h < best - 1e-7) {
            a = ta;
            b = tb;
            best = h;
            first = dir;
            improved = true;
          }
        }
        if (!improved) step *= 0.5;
      }
      R = rotation(a, b);
      best = drop(R);
      settled = true;
      ++counts.settled;
    }
    counts.drops += evaluations;
    if (P.x0 < fx0 || P.x1 > fx1 || P.y0 < fy0 || P.y1 > fy1) {
      ++counts.rejected_outside;  // tilted out of the field
      continue;
    }
    const Vec3 position(x, y, best);
    if (settled) {
      // A static piece must rest stably on the ground and static pieces alone.
      const Contacts contacts = contacts_of(P, placed, near, !loose);
      if (!is_stable(contacts, position)) {
        ++counts.rejected_unstable;
        continue;
      }
      const size_t supports = contacts.pieces.size() + (contacts.ground ? 1 : 0);
      ++(supports >= 2 ? counts.wedged : counts.on_one_piece);
    } else {
      ++counts.flat_on_ground;
    }
    // Coverage seen from above.
    std::vector<Vec2> xy;
    for (const Vec3& v : P.vertices) xy.emplace_back(v.x(), v.y());
    const std::vector<Vec2> hull = hull_2d(std::move(xy));
    const int i0 = std::max(0, static_cast<int>(std::floor((P.x0 - fx0) / cell_x)));
    const int i1 = std::min(cells_x - 1, static_cast<int>(std::floor((P.x1 - fx0) / cell_x)));
    const int j0 = std::max(0, static_cast<int>(std::floor((P.y0 - fy0) / cell_y)));
    const int j1 = std::min(cells_y - 1, static_cast<int>(std::floor((P.y1 - fy0) / cell_y)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        uint8_t& c = covered[static_cast<size_t>(j) * cells_x + i];
        if (c) continue;
        const Vec2 q(fx0 + (i + 0.5) * cell_x, fy0 + (j + 0.5) * cell_y);
        bool inside = hull.size() >= 3;
        for (size_t k = 0; k < hull.size() && inside; ++k) {
          const Vec2& a = hull[k];
          const Vec2& b = hull[(k + 1) % hull.size()];
          inside = (b.x() - a.x()) * (q.y() - a.y()) - (b.y() - a.y()) * (q.x() - a.x()) >= 0;
        }
        if (inside) {
          c = 1;
          ++covered_count;
        }
      }
    }
    // Light pieces are loose and keep their own frame (origin at the centre of mass) for the
    // simulation; heavy ones join the mesh, each one closed convex solid.
    core::Pose X = core::Pose::Identity();
    X.linear() = R;
    X.translation() = position;
    if (loose) {
      LoosePiece l;
      l.vertices_P = shape.mesh.vertices_W;
      l.triangles = shape.mesh.triangles;
      l.X_WP = X;
      l.mass_kg = spec.material_density_kg_m3 * shape.volume;
      piece.mesh.loose_pieces.push_back(std::move(l));
    } else {
      const auto first = static_cast<uint32_t>(piece.mesh.triangles.size());
      append_mesh(piece.mesh, shape.mesh, X);
      piece.mesh.convex_solids.push_back(
          {first, static_cast<uint32_t>(piece.mesh.triangles.size()) - first});
    }
    placed.push_back(P);
    placed.back().loose = loose;
    ++pieces;
  }
  piece.length_m = fx1;
  piece.half_width_m = std::max(spec.width_m / 2, fy1);
  char description[200];
  std::snprintf(description, sizeof(description),
                "rubble %d pieces (%zu loose) over %.2f x %.2f m, %.0f%% covered", pieces,
                piece.mesh.loose_pieces.size(), spec.length_m, spec.field_width_m,
                100.0 * covered_count / covered.size());
  piece.mesh.description = description;
  counts.pieces = pieces;
  counts.loose = static_cast<int>(piece.mesh.loose_pieces.size());
  counts.attempts = attempts;
  if (stats) *stats = counts;
  return piece;
}

TerrainMesh generate_rubble(const RubbleSpec& spec, core::Rng& rng) {
  Piece piece = make_rubble_piece(spec, rng);
  std::string description = piece.mesh.description;
  return assemble_course({std::move(piece)}, description);
}

}  // namespace crawlbench::terrain
