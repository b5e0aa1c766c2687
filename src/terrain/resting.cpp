#include "terrain/resting.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace crawlbench::terrain::resting {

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

double stability_margin(double height_above_support) {
  return std::max(kMinMargin, std::max(0.0, height_above_support) * kTanTipAngle);
}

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

}  // namespace crawlbench::terrain::resting
