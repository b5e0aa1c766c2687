// Rubble: debris dropped straight down one piece at a time until each rests on the ground or
// on earlier pieces (a stacking rule in pure geometry, no physics engine), until the requested
// share of the field is covered seen from above.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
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

// A placed convex piece: its vertices, triangles and edges in the piece frame P of the course.
struct Convex {
  std::vector<Vec3> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  double x0, x1, y0, y1;  // x-y bounds
};

Convex make_convex(const TerrainMesh& local, const core::Mat3& R) {
  Convex c;
  for (const Vec3& v : local.vertices_W) c.vertices.push_back(R * v);
  c.triangles = local.triangles;
  std::set<std::pair<uint32_t, uint32_t>> edges;
  for (const auto& t : c.triangles) {
    for (int e = 0; e < 3; ++e) {
      edges.insert({std::min(t[e], t[(e + 1) % 3]), std::max(t[e], t[(e + 1) % 3])});
    }
  }
  c.edges.assign(edges.begin(), edges.end());
  return c;
}

void update_bounds(Convex& c) {
  c.x0 = c.y0 = std::numeric_limits<double>::infinity();
  c.x1 = c.y1 = -c.x0;
  for (const Vec3& v : c.vertices) {
    c.x0 = std::min(c.x0, v.x());
    c.x1 = std::max(c.x1, v.x());
    c.y0 = std::min(c.y0, v.y());
    c.y1 = std::max(c.y1, v.y());
  }
}

// The z of the convex piece's surface over (x, y): the highest (top) or lowest (bottom) of its
// triangles there; nullopt outside its projection.
std::optional<double> envelope(const Convex& c, double x, double y, bool top) {
  std::optional<double> best;
  for (const auto& t : c.triangles) {
    const Vec3& a = c.vertices[t[0]];
    const Vec3& b = c.vertices[t[1]];
    const Vec3& d = c.vertices[t[2]];
    const double area = (b.x() - a.x()) * (d.y() - a.y()) - (b.y() - a.y()) * (d.x() - a.x());
    if (std::abs(area) < 1e-14) continue;
    const double l0 = ((b.x() - x) * (d.y() - y) - (b.y() - y) * (d.x() - x)) / area;
    const double l1 = ((d.x() - x) * (a.y() - y) - (d.y() - y) * (a.x() - x)) / area;
    const double l2 = 1.0 - l0 - l1;
    if (l0 < -kInsideSlack || l1 < -kInsideSlack || l2 < -kInsideSlack) continue;
    const double z = l0 * a.z() + l1 * b.z() + l2 * d.z();
    if (!best || (top ? z > *best : z < *best)) best = z;
  }
  return best;
}

// How far P must be raised so that it rests on Q (the largest top_Q - bottom_P over the
// overlap of their projections); nullopt if the projections do not overlap. The difference
// of a concave and a convex piecewise-linear function peaks at a vertex of the arrangement of
// their projected edges: a vertex of one piece over the other, or a crossing of two edges.
std::optional<double> lift_onto(const Convex& P, const Convex& Q) {
  std::optional<double> best;
  const auto take = [&](double v) {
    if (!best || v > *best) best = v;
  };
  for (const Vec3& v : Q.vertices) {
    if (auto b = envelope(P, v.x(), v.y(), false)) take(v.z() - *b);
  }
  for (const Vec3& u : P.vertices) {
    if (auto t = envelope(Q, u.x(), u.y(), true)) take(*t - u.z());
  }
  for (const auto& [qa, qb] : Q.edges) {
    const Vec3& a = Q.vertices[qa];
    const Vec3& b = Q.vertices[qb];
    for (const auto& [pa, pb] : P.edges) {
      const Vec3& c = P.vertices[pa];
      const Vec3& d = P.vertices[pb];
      const double r_x = b.x() - a.x(), r_y = b.y() - a.y();
      const double s_x = d.x() - c.x(), s_y = d.y() - c.y();
      const double denom = r_x * s_y - r_y * s_x;
      if (std::abs(denom) < 1e-14) continue;
      const double w_x = c.x() - a.x(), w_y = c.y() - a.y();
      const double t = (w_x * s_y - w_y * s_x) / denom;
      const double u = (w_x * r_y - w_y * r_x) / denom;
      if (t < 0 || t > 1 || u < 0 || u > 1) continue;
      take((a.z() + t * (b.z() - a.z())) - (c.z() + u * (d.z() - c.z())));
    }
  }
  return best;
}

// Convex hull of points in x-y (Andrew's monotone chain), counter-clockwise.
std::vector<Vec2> hull_2d(std::vector<Vec2> p) {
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

// One random piece in its own frame (centred at the origin), before yaw and tilt.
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

}  // namespace

Piece make_rubble_piece(const RubbleSpec& spec, core::Rng& rng) {
  Piece piece;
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
  const size_t static_target =
      static_cast<size_t>(std::ceil(spec.density * (1.0 - spec.loose_fraction) * covered.size()));

  std::vector<Convex> placed;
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
    // Static pieces first, loose ones after, so no static piece ever rests on a loose one.
    const bool loose_phase = covered_count >= static_target;
    std::string kind;
    const TerrainMesh shape = random_shape(spec, rng, kind);
    const double yaw = rng.uniform(0.0, 2 * core::kPi);
    const double roll = rng.uniform(-spec.tilt_max_rad, spec.tilt_max_rad);
    const double pitch = rng.uniform(-spec.tilt_max_rad, spec.tilt_max_rad);
    const core::Mat3 R = core::rotation_from_rpy(roll, pitch, yaw);
    Convex P = make_convex(shape, R);
    update_bounds(P);
    // Keep the whole footprint inside the field.
    const double cx0 = fx0 - P.x0, cx1 = fx1 - P.x1;
    const double cy0 = fy0 - P.y0, cy1 = fy1 - P.y1;
    const double cx = rng.uniform(0.0, 1.0);
    const double cy = rng.uniform(0.0, 1.0);
    if (cx1 <= cx0 || cy1 <= cy0) continue;  // larger than the field: draw another
    const Vec3 offset(cx0 + cx * (cx1 - cx0), cy0 + cy * (cy1 - cy0), 0.0);
    for (Vec3& v : P.vertices) v += offset;
    update_bounds(P);
    // Drop: the highest of resting on the ground (entry level 0) and on each earlier piece.
    double lift = -std::numeric_limits<double>::infinity();
    for (const Vec3& v : P.vertices) lift = std::max(lift, -v.z());
    for (const Convex& Q : placed) {
      if (Q.x1 < P.x0 || Q.x0 > P.x1 || Q.y1 < P.y0 || Q.y0 > P.y1) continue;
      if (auto l = lift_onto(P, Q)) lift = std::max(lift, *l);
    }
    for (Vec3& v : P.vertices) v.z() += lift;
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
        bool inside = true;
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
    // Static pieces join the mesh; loose ones keep their own frame for the simulation.
    const Vec3 position = offset + Vec3(0, 0, lift);
    if (loose_phase) {
      LoosePiece loose;
      loose.vertices_P = shape.vertices_W;
      loose.triangles = shape.triangles;
      loose.X_WP.linear() = R;
      loose.X_WP.translation() = position;
      double volume = 0.0;
      for (const auto& t : shape.triangles) {
        volume +=
            shape.vertices_W[t[0]].dot(shape.vertices_W[t[1]].cross(shape.vertices_W[t[2]])) / 6;
      }
      loose.mass_kg = spec.material_density_kg_m3 * volume;
      piece.mesh.loose_pieces.push_back(std::move(loose));
    } else {
      core::Pose X = core::Pose::Identity();
      X.linear() = R;
      X.translation() = position;
      append_mesh(piece.mesh, shape, X);
    }
    placed.push_back(std::move(P));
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
  return piece;
}

TerrainMesh generate_rubble(const RubbleSpec& spec, core::Rng& rng) {
  Piece piece = make_rubble_piece(spec, rng);
  std::string description = piece.mesh.description;
  return assemble_course({std::move(piece)}, description);
}

}  // namespace crawlbench::terrain
