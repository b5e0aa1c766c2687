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
#include "terrain/resting.hpp"

namespace crawlbench::terrain {

using core::Vec2;
using core::Vec3;

namespace {

using resting::bounds_overlap;
using resting::Contacts;
using resting::contacts_of;
using resting::Convex;
using resting::Edge;
using resting::for_each_arrangement_point;
using resting::hull_2d;
using resting::is_stable;
using resting::kContactTolerance;
using resting::kVertical;
using resting::lift_onto;
using resting::Plane;
using resting::stability_margin;
using resting::update_bounds;

constexpr double kCoverageCell = 0.02;  // m: raster on which coverage is counted
// Pattern search over the tilt: first step tilt_max / 2, halved until below this.
constexpr double kMinStep = core::deg_to_rad(0.2);  // rad
constexpr int kMaxEvaluations = 400;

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
