// Rubble: coverage density, every piece resting on something (none floating, none sunk into
// another), loose pieces, and seeds.
#include <gtest/gtest.h>

#include <cmath>

#include "mesh_checks.hpp"
#include "terrain/mesh_builder.hpp"
#include "terrain/terrain_spec.hpp"

namespace crawlbench::terrain {
namespace {

using core::Vec3;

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

// Highest surface of `part` at (x, y) not above z (a downward ray from z); -inf if none.
double support_below(const TerrainMesh& mesh, const Part& part, double x, double y, double z) {
  double best = -std::numeric_limits<double>::infinity();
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
    const double h = l0 * a.z() + l1 * b.z() + l2 * c.z();
    if (h <= z + 1e-7) best = std::max(best, h);
  }
  return best;
}

// Lowest surface of `part` at (x, y) not below z (an upward ray from z); +inf if none.
double lowest_above(const TerrainMesh& mesh, const Part& part, double x, double y, double z) {
  double best = std::numeric_limits<double>::infinity();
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
    const double h = l0 * a.z() + l1 * b.z() + l2 * c.z();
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
    // Sunk: a vertex of this piece more than 1 mm inside another (convex) piece.
    for (size_t q = 0; q < parts.size(); ++q) {
      if (q == p || parts[q].lo.z() < -1e-9) continue;
      for (size_t k : parts[p].triangles) {
        for (uint32_t v : mesh.triangles[k]) {
          const Vec3& x = mesh.vertices_W[v];
          bool inside = true;
          for (size_t f : parts[q].triangles) {
            const auto& t = mesh.triangles[f];
            const Vec3& a = mesh.vertices_W[t[0]];
            const Vec3 n =
                (mesh.vertices_W[t[1]] - a).cross(mesh.vertices_W[t[2]] - a).normalized();
            if (n.dot(x - a) > -1e-3) {
              inside = false;
              break;
            }
          }
          sunk += inside;
        }
      }
    }
  }
  EXPECT_GT(pieces, 5);
  EXPECT_EQ(floating, 0) << "of " << pieces << " pieces; worst gap " << worst_gap << " m";
  EXPECT_EQ(sunk, 0);
}

TEST(Rubble, DensityWithinTenPercent) {
  for (double density : {0.1, 0.3, 0.5}) {
    const RubbleSpec s = spec_with(density);
    core::Rng rng(17);
    const TerrainMesh mesh = generate_rubble(s, rng);
    const double measured = measured_density(mesh, s);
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
  RubbleSpec s = spec_with(0.3);
  s.loose_fraction = 0.5;
  core::Rng rng(8);
  const TerrainMesh mesh = generate_rubble(s, rng);
  ASSERT_FALSE(mesh.loose_pieces.empty());
  // Put the loose pieces where they start and check the whole pile.
  TerrainMesh all = mesh;
  for (const LoosePiece& loose : mesh.loose_pieces) {
    EXPECT_GT(loose.mass_kg, 0.0);
    TerrainMesh piece;
    piece.vertices_W = loose.vertices_P;
    piece.triangles = loose.triangles;
    testing::expect_closed_outward_solids(piece);
    append_mesh(all, piece, loose.X_WP);
  }
  expect_every_piece_rests(all);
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
