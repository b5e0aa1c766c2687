// Rubble: coverage density, every piece resting on something (none floating, none sunk into
// another) in a stable pose (its centre of mass over the hull of its contacts, never on a corner
// or one edge), loose pieces by mass, convex solids, and seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "mesh_checks.hpp"
#include "terrain/course.hpp"
#include "terrain/library.hpp"
#include "terrain/mesh_builder.hpp"
#include "terrain/resting.hpp"
#include "terrain/terrain_spec.hpp"

namespace crawlbench::terrain {
namespace {

using core::Vec2;
using core::Vec3;

const std::filesystem::path kLibrary = CRAWLBENCH_SOURCE_DIR "/terrains";

RubbleSpec preset(const std::string& name) {
  return std::get<RubbleSpec>(resolve_terrain(name, kLibrary));
}

RubbleSpec spec_with(double density) {
  RubbleSpec s;
  s.distance_m = 1.0;
  s.length_m = 2.0;
  s.field_width_m = 2.0;
  s.density = density;
  return s;
}

// Share of the field covered seen from above: oracle heights on a 1 cm grid.
double measured_density(const TerrainMesh& mesh, const RubbleSpec& s) {
  HeightOracle oracle(mesh);
  int covered = 0;
  int total = 0;
  for (double x = s.distance_m + 0.005; x < s.distance_m + s.length_m; x += 0.01) {
    for (double y = -s.field_width_m / 2 + 0.005; y < s.field_width_m / 2; y += 0.01) {
      covered += oracle.height_at(x, y) > 1e-9;
      ++total;
    }
  }
  return static_cast<double>(covered) / total;
}

struct Part {
  std::vector<size_t> triangles;
  Vec3 lo, hi;  // bounds
};

std::vector<Part> parts_of(const TerrainMesh& mesh) {
  std::vector<Part> parts;
  for (auto& tris : testing::components(mesh)) {
    Part p{tris, Vec3::Constant(1e300), Vec3::Constant(-1e300)};
    for (size_t k : tris) {
      for (uint32_t v : mesh.triangles[k]) {
        p.lo = p.lo.cwiseMin(mesh.vertices_W[v]);
        p.hi = p.hi.cwiseMax(mesh.vertices_W[v]);
      }
    }
    parts.push_back(std::move(p));
  }
  return parts;
}

// Heights at (x, y) of the triangles of `part` that lie over that point.
std::vector<double> surface_heights(const TerrainMesh& mesh, const Part& part, double x, double y) {
  std::vector<double> heights;
  for (size_t k : part.triangles) {
    const auto& t = mesh.triangles[k];
    const Vec3& a = mesh.vertices_W[t[0]];
    const Vec3& b = mesh.vertices_W[t[1]];
    const Vec3& c = mesh.vertices_W[t[2]];
    const double area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (std::abs(area) < 1e-14) continue;
    const double l0 = ((b.x() - x) * (c.y() - y) - (b.y() - y) * (c.x() - x)) / area;
    const double l1 = ((c.x() - x) * (a.y() - y) - (c.y() - y) * (a.x() - x)) / area;
    const double l2 = 1 - l0 - l1;
    if (l0 < -1e-12 || l1 < -1e-12 || l2 < -1e-12) continue;
    heights.push_back(l0 * a.z() + l1 * b.z() + l2 * c.z());
  }
  return heights;
}

// Highest surface of `part` at (x, y) not above z (a downward ray from z); -inf if none.
double support_below(const TerrainMesh& mesh, const Part& part, double x, double y, double z) {
  double best = -std::numeric_limits<double>::infinity();
  for (double h : surface_heights(mesh, part, x, y)) {
    if (h <= z + 1e-7) best = std::max(best, h);
  }
  return best;
}

// Lowest surface of `part` at (x, y) not below z (an upward ray from z); +inf if none.
double lowest_above(const TerrainMesh& mesh, const Part& part, double x, double y, double z) {
  double best = std::numeric_limits<double>::infinity();
  for (double h : surface_heights(mesh, part, x, y)) {
    if (h >= z - 1e-7) best = std::min(best, h);
  }
  return best;
}

// For every piece (all parts but the ground, the one reaching below z = 0): the smallest
// vertical gap between its surface (vertices, points every 1 mm along its edges) and whatever
// lies below, and between its faces and the vertices of pieces below them. A resting piece touches:
// gap ~ 0. Also: no vertex strictly inside another piece.
void expect_every_piece_rests(const TerrainMesh& mesh) {
  const auto parts = parts_of(mesh);
  int floating = 0;
  int sunk = 0;
  int pieces = 0;
  double worst_gap = 0.0;
  for (size_t p = 0; p < parts.size(); ++p) {
    if (parts[p].lo.z() < -1e-9) continue;  // the ground slab
    ++pieces;
    std::vector<Vec3> samples;
    for (size_t k : parts[p].triangles) {
      const auto& t = mesh.triangles[k];
      for (int e = 0; e < 3; ++e) {
        const Vec3& a = mesh.vertices_W[t[e]];
        const Vec3& b = mesh.vertices_W[t[(e + 1) % 3]];
        const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.001)));
        for (int i = 0; i <= n; ++i) samples.push_back(a + (b - a) * (static_cast<double>(i) / n));
      }
    }
    double gap = std::numeric_limits<double>::infinity();
    for (const Vec3& s : samples) {
      for (size_t q = 0; q < parts.size(); ++q) {
        if (q == p || s.x() < parts[q].lo.x() || s.x() > parts[q].hi.x() ||
            s.y() < parts[q].lo.y() || s.y() > parts[q].hi.y() || parts[q].lo.z() > s.z()) {
          continue;
        }
        gap = std::min(gap, s.z() - support_below(mesh, parts[q], s.x(), s.y(), s.z()));
      }
    }
    // Contacts where a vertex of a piece below touches the inside of one of this piece's faces.
    for (size_t q = 0; q < parts.size(); ++q) {
      if (q == p) continue;
      for (size_t k : parts[q].triangles) {
        for (uint32_t v : mesh.triangles[k]) {
          const Vec3& x = mesh.vertices_W[v];
          if (x.x() < parts[p].lo.x() || x.x() > parts[p].hi.x() || x.y() < parts[p].lo.y() ||
              x.y() > parts[p].hi.y()) {
            continue;
          }
          const double bottom = lowest_above(mesh, parts[p], x.x(), x.y(), x.z());
          gap = std::min(gap, bottom - x.z());
        }
      }
    }
    worst_gap = std::max(worst_gap, gap);
    if (!(gap <= 2e-3)) ++floating;
    // Sunk: a point of this piece's edges (every 1 mm) more than 1 mm inside another (convex)
    // piece: catches a corner in a face and an edge through an edge.
    for (size_t q = 0; q < parts.size(); ++q) {
      if (q == p || parts[q].lo.z() < -1e-9) continue;
      const Part& o = parts[q];
      for (const Vec3& x : samples) {
        if (x.x() < o.lo.x() || x.x() > o.hi.x() || x.y() < o.lo.y() || x.y() > o.hi.y() ||
            x.z() < o.lo.z() || x.z() > o.hi.z()) {
          continue;
        }
        bool inside = true;
        for (size_t f : o.triangles) {
          const auto& t = mesh.triangles[f];
          const Vec3& a = mesh.vertices_W[t[0]];
          const Vec3 n = (mesh.vertices_W[t[1]] - a).cross(mesh.vertices_W[t[2]] - a).normalized();
          if (n.dot(x - a) > -1e-3) {
            inside = false;
            break;
          }
        }
        sunk += inside;
      }
    }
  }
  EXPECT_GT(pieces, 5);
  EXPECT_EQ(floating, 0) << "of " << pieces << " pieces; worst gap " << worst_gap << " m";
  EXPECT_EQ(sunk, 0);
}

// The static mesh with the loose pieces put where they start; loose_from: the first triangle
// of a loose piece.
TerrainMesh with_loose_pieces(const TerrainMesh& mesh, size_t* loose_from = nullptr) {
  TerrainMesh all = mesh;
  if (loose_from) *loose_from = all.triangles.size();
  for (const LoosePiece& loose : mesh.loose_pieces) {
    TerrainMesh piece;
    piece.vertices_W = loose.vertices_P;
    piece.triangles = loose.triangles;
    append_mesh(all, piece, loose.X_WP);
  }
  return all;
}

TEST(Rubble, DensityWithinTenPercent) {
  for (double density : {0.1, 0.3, 0.5}) {
    const RubbleSpec s = spec_with(density);
    core::Rng rng(17);
    const TerrainMesh mesh = generate_rubble(s, rng);
    const double measured = measured_density(with_loose_pieces(mesh), s);
    EXPECT_NEAR(measured, density, 0.1 * density) << mesh.description;
  }
}

TEST(Rubble, NoPieceFloatsOrSinks) {
  RubbleSpec s = spec_with(0.4);
  s.tilt_max_rad = core::deg_to_rad(30);
  core::Rng rng(3);
  const TerrainMesh mesh = generate_rubble(s, rng);
  expect_every_piece_rests(mesh);
  testing::expect_closed_outward_solids(mesh);
}

TEST(Rubble, LoosePiecesRestToo) {
  const RubbleSpec s = spec_with(0.3);  // by default the light pieces are loose
  core::Rng rng(8);
  const TerrainMesh mesh = generate_rubble(s, rng);
  ASSERT_FALSE(mesh.loose_pieces.empty());
  for (const LoosePiece& loose : mesh.loose_pieces) {
    EXPECT_GT(loose.mass_kg, 0.0);
    TerrainMesh piece;
    piece.vertices_W = loose.vertices_P;
    piece.triangles = loose.triangles;
    testing::expect_closed_outward_solids(piece);
  }
  expect_every_piece_rests(with_loose_pieces(mesh));
}

// Centre of mass of a closed solid (tetrahedra from the origin).
Vec3 centroid_of(const TerrainMesh& mesh, const std::vector<size_t>& tris) {
  Vec3 moment = Vec3::Zero();
  double volume = 0.0;
  for (size_t k : tris) {
    const auto& t = mesh.triangles[k];
    const Vec3& a = mesh.vertices_W[t[0]];
    const Vec3& b = mesh.vertices_W[t[1]];
    const Vec3& c = mesh.vertices_W[t[2]];
    const double v = a.dot(b.cross(c)) / 6;
    volume += v;
    moment += v * (a + b + c) / 4;
  }
  return moment / volume;
}

// How a piece rests: its contacts with what lies below it (points where the gap between its
// underside and a surface below is under 3 mm), found independently of the generator: points
// every 2 mm along its edges on its underside over the other parts, and the vertices of the
// other parts under its underside.
struct Rest {
  std::vector<Vec3> contacts;
  std::vector<size_t> contact_part;  // per contact: the part touched below
  std::set<size_t> supports;         // parts touched below (the ground included)
  Vec3 centroid;
  double hull_width = 0.0;  // smallest width of the contacts' hull, m (0: a point or line)
  double inside = 0.0;      // distance of the centroid inside the hull (< 0 outside), m
  double height = 0.0;      // of the centroid above the mean contact, m
};

constexpr double kTolerance = 0.003;

// Lowest surface of `part` at (x, y) (+inf outside its projection).
double underside(const TerrainMesh& mesh, const Part& part, double x, double y) {
  return lowest_above(mesh, part, x, y, -1e9);
}

// Highest surface of `part` at (x, y) (-inf outside its projection).
double top_of(const TerrainMesh& mesh, const Part& part, double x, double y) {
  return support_below(mesh, part, x, y, 1e9);
}

// ignore(q): leave part q out (it holds nothing up).
template <class Ignore>
Rest rest_of(const TerrainMesh& mesh, const std::vector<Part>& parts, size_t p, Ignore&& ignore) {
  Rest r;
  r.centroid = centroid_of(mesh, parts[p].triangles);
  const Part& me = parts[p];
  const auto overlaps = [&](const Part& q) {
    return q.hi.x() >= me.lo.x() && q.lo.x() <= me.hi.x() && q.hi.y() >= me.lo.y() &&
           q.lo.y() <= me.hi.y() && q.lo.z() < me.hi.z();
  };
  std::set<std::pair<uint32_t, uint32_t>> edges;
  for (size_t k : me.triangles) {
    const auto& t = mesh.triangles[k];
    for (int e = 0; e < 3; ++e)
      edges.insert({std::min(t[e], t[(e + 1) % 3]), std::max(t[e], t[(e + 1) % 3])});
  }
  std::vector<Vec3> samples;
  for (const auto& [i, j] : edges) {
    const Vec3& a = mesh.vertices_W[i];
    const Vec3& b = mesh.vertices_W[j];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.002)));
    for (int k = 0; k <= n; ++k) {
      const Vec3 s = a + (b - a) * (static_cast<double>(k) / n);
      if (s.z() <= underside(mesh, me, s.x(), s.y()) + 1e-6) samples.push_back(s);
    }
  }
  for (size_t q = 0; q < parts.size(); ++q) {
    if (q == p || !overlaps(parts[q]) || ignore(q)) continue;
    for (const Vec3& s : samples) {
      if (s.x() < parts[q].lo.x() || s.x() > parts[q].hi.x() || s.y() < parts[q].lo.y() ||
          s.y() > parts[q].hi.y()) {
        continue;
      }
      // Below: the other part's top there is under the sample (a part resting on this one
      // touches the rim of its underside too, from above).
      if (s.z() - support_below(mesh, parts[q], s.x(), s.y(), s.z()) < kTolerance &&
          top_of(mesh, parts[q], s.x(), s.y()) <= s.z() + 1e-6) {
        r.contacts.push_back(s);
        r.supports.insert(q);
        r.contact_part.push_back(q);
      }
    }
    for (size_t k : parts[q].triangles) {
      for (uint32_t v : mesh.triangles[k]) {
        const Vec3& x = mesh.vertices_W[v];
        if (x.x() < me.lo.x() || x.x() > me.hi.x() || x.y() < me.lo.y() || x.y() > me.hi.y()) {
          continue;
        }
        const double bottom = underside(mesh, me, x.x(), x.y());
        if (bottom >= x.z() - 1e-6 && bottom - x.z() < kTolerance &&
            top_of(mesh, parts[q], x.x(), x.y()) <= x.z() + 1e-6) {
          r.contacts.emplace_back(x.x(), x.y(), bottom);
          r.supports.insert(q);
          r.contact_part.push_back(q);
        }
      }
    }
  }
  std::vector<Vec2> xy;
  double z = 0.0;
  for (const Vec3& c : r.contacts) {
    xy.emplace_back(c.x(), c.y());
    z += c.z();
  }
  r.height = r.contacts.empty() ? 0.0 : r.centroid.z() - z / r.contacts.size();
  const std::vector<Vec2> hull = resting::hull_2d(xy);  // tested on its own: resting_test
  r.inside = -1.0;
  if (hull.size() >= 3) {
    // Width: the smallest extent across any hull edge; inside: the distance to the nearest edge.
    r.hull_width = std::numeric_limits<double>::infinity();
    r.inside = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < hull.size(); ++k) {
      const Vec2 a = hull[k];
      const Vec2 e = (hull[(k + 1) % hull.size()] - a).normalized();
      double extent = 0.0;
      for (const Vec2& h : hull)
        extent = std::max(extent, e.x() * (h.y() - a.y()) - e.y() * (h.x() - a.x()));
      r.hull_width = std::min(r.hull_width, extent);
      const Vec2 c(r.centroid.x(), r.centroid.y());
      r.inside = std::min(r.inside, e.x() * (c.y() - a.y()) - e.y() * (c.x() - a.x()));
    }
  }
  return r;
}

// The parts of a mesh that are pieces (not the ground slab), with how each rests.
struct Pile {
  std::vector<Part> parts;
  std::vector<size_t> pieces;  // indices into parts
  std::vector<Rest> rests;     // per piece
};

// loose_from: the first triangle of the loose pieces; a static piece's rest leaves them out.
Pile pile_of(const TerrainMesh& mesh, size_t loose_from = std::numeric_limits<size_t>::max()) {
  Pile pile;
  pile.parts = parts_of(mesh);
  const auto is_loose = [&](size_t q) { return pile.parts[q].triangles[0] >= loose_from; };
  for (size_t p = 0; p < pile.parts.size(); ++p) {
    if (pile.parts[p].lo.z() < -1e-9) continue;  // the ground slab
    pile.pieces.push_back(p);
    const bool loose = is_loose(p);
    pile.rests.push_back(
        rest_of(mesh, pile.parts, p, [&](size_t q) { return !loose && is_loose(q); }));
  }
  return pile;
}

// Stable: at least three contacts not on one line (the hull at least 1 mm wide), the centre of
// mass at least 1 mm inside their hull and far enough inside that a tilt of 4 degrees does not
// carry it over the edge.
void expect_stable(const Pile& pile, const std::string& what) {
  int on_corner_or_edge = 0;
  int unstable = 0;
  double worst = std::numeric_limits<double>::infinity();
  for (const Rest& r : pile.rests) {
    if (r.contacts.size() < 3 || r.hull_width < 1e-3) {
      ++on_corner_or_edge;
      continue;
    }
    const double margin = std::max(1e-3, std::max(0.0, r.height) * std::tan(core::deg_to_rad(4)));
    if (!(r.inside >= margin) && ++unstable <= 3) {
      ADD_FAILURE() << what << ": centroid " << r.centroid.transpose() << " contacts "
                    << r.contacts.size() << " supports " << r.supports.size() << " width "
                    << r.hull_width << " inside " << r.inside << " height " << r.height;
    }
    worst = std::min(worst, r.inside);
  }
  EXPECT_GT(pile.rests.size(), 5u) << what;
  EXPECT_EQ(on_corner_or_edge, 0) << what << ": pieces on a corner or one edge, of "
                                  << pile.rests.size();
  EXPECT_EQ(unstable, 0) << what << ": centre of mass outside the support (worst " << worst
                         << " m inside), of " << pile.rests.size();
}

TEST(Rubble, EveryStaticPieceRestsStably) {
  for (const char* name : {"rubble_light", "rubble_medium", "rubble_heavy"}) {
    RubbleSpec s = preset(name);
    s.loose_max_mass_kg = 0;  // every piece static
    for (uint64_t seed : {1, 2, 3}) {
      core::Rng rng(seed);
      const TerrainMesh mesh = generate_rubble(s, rng);
      ASSERT_TRUE(mesh.loose_pieces.empty());
      expect_stable(pile_of(mesh), std::string(name) + " seed " + std::to_string(seed));
      expect_every_piece_rests(mesh);
    }
  }
}

TEST(Rubble, LoosePiecesRestStablyAndNoStaticPieceOnALooseOne) {
  for (const char* name : {"rubble_medium", "rubble_loose"}) {
    const RubbleSpec s = preset(name);
    for (uint64_t seed : {1, 2}) {
      const std::string what = std::string(name) + " seed " + std::to_string(seed);
      core::Rng rng(seed);
      const TerrainMesh mesh = generate_rubble(s, rng);
      ASSERT_FALSE(mesh.loose_pieces.empty()) << what;
      size_t loose_from = 0;
      const TerrainMesh all = with_loose_pieces(mesh, &loose_from);
      // Static pieces rest stably on the ground and static pieces alone: a loose piece pushed
      // away takes nothing with it.
      expect_stable(pile_of(all, loose_from), what);
      expect_every_piece_rests(all);
    }
  }
}

TEST(Rubble, HeavyRubbleStillStacks) {
  RubbleSpec s = preset("rubble_heavy");
  core::Rng rng(1);
  const TerrainMesh mesh = generate_rubble(s, rng);
  const Pile pile = pile_of(with_loose_pieces(mesh));
  int on_pieces = 0;  // entirely off the ground
  int wedged = 0;     // on two or more supports
  for (size_t i = 0; i < pile.pieces.size(); ++i) {
    on_pieces += pile.parts[pile.pieces[i]].lo.z() > 0.01;
    wedged += pile.rests[i].supports.size() >= 2;
  }
  EXPECT_GE(on_pieces, 5) << mesh.description;
  EXPECT_GE(wedged, 10) << mesh.description;
}

TEST(Rubble, PiecesRestAtMostTiltMax) {
  // Some face of every piece (the one it lies on) is tilted at most tilt_max from face down.
  RubbleSpec s = preset("rubble_heavy");
  s.loose_max_mass_kg = 0;
  core::Rng rng(4);
  const TerrainMesh mesh = generate_rubble(s, rng);
  const Pile pile = pile_of(mesh);
  int too_steep = 0;
  for (size_t p : pile.pieces) {
    double best = 0.0;
    for (size_t k : pile.parts[p].triangles) {
      const auto& t = mesh.triangles[k];
      const Vec3 n = (mesh.vertices_W[t[1]] - mesh.vertices_W[t[0]])
                         .cross(mesh.vertices_W[t[2]] - mesh.vertices_W[t[0]])
                         .normalized();
      best = std::max(best, -n.z());
    }
    too_steep += best < std::cos(s.tilt_max_rad + 1e-6);
  }
  EXPECT_EQ(too_steep, 0);
}

TEST(Rubble, LightPiecesAreLooseByMass) {
  // Boxes of 0.2 x 0.2 x 0.05 m of concrete (2400 kg/m^3): 4.8 kg each, loose by default.
  RubbleSpec s = spec_with(0.2);
  s.box_weight = 1;
  s.slab_weight = s.prism_weight = s.pipe_weight = 0;
  s.size_min_m = s.size_max_m = 0.2;
  s.height_min_m = s.height_max_m = 0.05;
  EXPECT_EQ(s.material_density_kg_m3, 2400.0);
  EXPECT_EQ(s.loose_max_mass_kg, 10.0);
  {
    core::Rng rng(1);
    const TerrainMesh mesh = generate_rubble(s, rng);
    EXPECT_TRUE(mesh.convex_solids.empty());
    ASSERT_GT(mesh.loose_pieces.size(), 5u);
    for (const LoosePiece& l : mesh.loose_pieces) EXPECT_NEAR(l.mass_kg, 4.8, 1e-9);
  }
  for (double limit : {4.7, 0.0}) {
    s.loose_max_mass_kg = limit;
    core::Rng rng(1);
    const TerrainMesh mesh = generate_rubble(s, rng);
    EXPECT_TRUE(mesh.loose_pieces.empty()) << limit;
    EXPECT_GT(mesh.convex_solids.size(), 5u) << limit;
  }
  // Mixed sizes: loose exactly the pieces of at most 10 kg, mass = density x volume.
  const RubbleSpec medium = preset("rubble_medium");
  core::Rng rng(2);
  const TerrainMesh mesh = generate_rubble(medium, rng);
  ASSERT_FALSE(mesh.loose_pieces.empty());
  ASSERT_FALSE(mesh.convex_solids.empty());
  for (const LoosePiece& l : mesh.loose_pieces) {
    TerrainMesh piece;
    piece.vertices_W = l.vertices_P;
    piece.triangles = l.triangles;
    std::vector<size_t> all(piece.triangles.size());
    std::iota(all.begin(), all.end(), size_t{0});
    EXPECT_NEAR(l.mass_kg, 2400.0 * testing::signed_volume(piece, all), 1e-9);
    EXPECT_LE(l.mass_kg, 10.0);
    // Its frame's origin is its centre of mass.
    EXPECT_LT(centroid_of(piece, all).norm(), 1e-9);
  }
  for (const ConvexSolid& solid : mesh.convex_solids) {
    std::vector<size_t> tris(solid.triangle_count);
    std::iota(tris.begin(), tris.end(), size_t{solid.first_triangle});
    EXPECT_GT(2400.0 * testing::signed_volume(mesh, tris), 10.0);
  }
}

TEST(Rubble, SameSeedSameRubble) {
  for (const char* name : {"rubble_medium", "rubble_heavy"}) {
    const RubbleSpec s = preset(name);
    core::Rng a(5);
    core::Rng b(5);
    const TerrainMesh ma = generate_rubble(s, a);
    const TerrainMesh mb = generate_rubble(s, b);
    EXPECT_EQ(ma.vertices_W, mb.vertices_W) << name;
    EXPECT_EQ(ma.triangles, mb.triangles) << name;
    ASSERT_EQ(ma.loose_pieces.size(), mb.loose_pieces.size()) << name;
    for (size_t k = 0; k < ma.loose_pieces.size(); ++k) {
      EXPECT_EQ(ma.loose_pieces[k].vertices_P, mb.loose_pieces[k].vertices_P);
      EXPECT_TRUE(ma.loose_pieces[k].X_WP.matrix() == mb.loose_pieces[k].X_WP.matrix());
      EXPECT_EQ(ma.loose_pieces[k].mass_kg, mb.loose_pieces[k].mass_kg);
    }
    ASSERT_EQ(ma.convex_solids.size(), mb.convex_solids.size());
    EXPECT_EQ(ma.description, mb.description);
  }
}

TEST(Rubble, OneClosedConvexSolidPerStaticPiece) {
  RubbleSpec s = preset("rubble_heavy");
  core::Rng rng(6);
  const TerrainMesh mesh = generate_rubble(s, rng);
  const Pile pile = pile_of(mesh);
  ASSERT_EQ(mesh.convex_solids.size(), pile.pieces.size());
  std::vector<bool> used(mesh.triangles.size(), false);
  for (const ConvexSolid& solid : mesh.convex_solids) {
    ASSERT_LE(solid.first_triangle + solid.triangle_count, mesh.triangles.size());
    TerrainMesh one;
    std::vector<size_t> tris;
    for (uint32_t k = solid.first_triangle; k < solid.first_triangle + solid.triangle_count; ++k) {
      EXPECT_FALSE(used[k]);
      used[k] = true;
      tris.push_back(k);
    }
    one.vertices_W = mesh.vertices_W;
    for (size_t k : tris) one.triangles.push_back(mesh.triangles[k]);
    // Closed and outward (one component), and convex: every vertex on the inner side of every
    // face's plane.
    EXPECT_EQ(testing::components(one).size(), 1u);
    testing::expect_closed_outward_solids(one);
    int outside = 0;
    for (size_t f : tris) {
      const auto& t = mesh.triangles[f];
      const Vec3& a = mesh.vertices_W[t[0]];
      const Vec3 n = (mesh.vertices_W[t[1]] - a).cross(mesh.vertices_W[t[2]] - a).normalized();
      for (size_t k : tris) {
        for (uint32_t v : mesh.triangles[k]) outside += n.dot(mesh.vertices_W[v] - a) > 1e-9;
      }
    }
    EXPECT_EQ(outside, 0);
  }
}

TEST(Rubble, StatsAddUp) {
  const RubbleSpec s = preset("rubble_medium");
  core::Rng rng(3);
  RubbleStats stats;
  const Piece piece = make_rubble_piece(s, rng, &stats);
  EXPECT_EQ(stats.pieces, stats.flat_on_ground + stats.on_one_piece + stats.wedged);
  EXPECT_EQ(stats.attempts, stats.pieces + stats.rejected_unstable + stats.rejected_on_loose +
                                stats.rejected_outside);
  EXPECT_EQ(stats.loose, static_cast<int>(piece.mesh.loose_pieces.size()));
  EXPECT_EQ(stats.pieces - stats.loose, static_cast<int>(piece.mesh.convex_solids.size()));
}

TEST(Rubble, DifferentSeedsDifferentRubble) {
  const RubbleSpec s = spec_with(0.3);
  core::Rng a(1);
  core::Rng b(2);
  const TerrainMesh ma = generate_rubble(s, a);
  const TerrainMesh mb = generate_rubble(s, b);
  const bool same = ma.vertices_W.size() == mb.vertices_W.size() &&
                    std::equal(ma.vertices_W.begin(), ma.vertices_W.end(), mb.vertices_W.begin());
  EXPECT_FALSE(same);
  // And they differ where it matters: the surface.
  HeightOracle oa(ma);
  HeightOracle ob(mb);
  int differ = 0;
  for (double x = 1.0; x < 3.0; x += 0.05) {
    for (double y = -1.0; y < 1.0; y += 0.05) differ += oa.height_at(x, y) != ob.height_at(x, y);
  }
  EXPECT_GT(differ, 100);
}

TEST(Rubble, ImpossibleDensityIsAnError) {
  RubbleSpec s = spec_with(0.9);
  s.max_pieces = 5;
  core::Rng rng(1);
  EXPECT_THROW(generate_rubble(s, rng), core::InputError);
}

}  // namespace
}  // namespace crawlbench::terrain
