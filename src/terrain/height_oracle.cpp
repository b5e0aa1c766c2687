#include "terrain/height_oracle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace crawlbench::terrain {
namespace {

// Points this close (metres) outside a triangle's projection still count as inside, so a query
// exactly on a shared edge is never lost between two triangles.
constexpr double kEdgeSlack = 1e-9;
// Triangles whose x-y projection is thinner than this are vertical: they hold no height.
constexpr double kMinProjectedDoubleArea = 1e-14;
constexpr double kMinRelativeNormalZ = 1e-12;
constexpr int kMaxBuckets = 4'000'000;

// x-y bounds [x0, x1, y0, y1].
using Box = std::array<double, 4>;

// A grid's bucket table (count, then fill: no per-bucket allocation): every box is listed, by
// its index in `boxes`, in each cell of the nx x ny grid at `origin_x`, `origin_y` (cells of
// 1 / inv_cell) that it meets grown by `slack`; start has nx * ny + 1 offsets into items.
void fill_buckets(const std::vector<Box>& boxes, double origin_x, double origin_y, double inv_cell,
                  int nx, int ny, double slack, std::vector<uint32_t>& start,
                  std::vector<uint32_t>& items) {
  const auto cell_range = [&](double lo, double hi, double origin, int n) {
    const int a = static_cast<int>(std::floor((lo - slack - origin) * inv_cell));
    const int b = static_cast<int>(std::floor((hi + slack - origin) * inv_cell));
    return std::pair<int, int>(std::clamp(a, 0, n - 1), std::clamp(b, 0, n - 1));
  };
  const auto for_each_cell = [&](const Box& box, auto&& visit) {
    const auto [i0, i1] = cell_range(box[0], box[1], origin_x, nx);
    const auto [j0, j1] = cell_range(box[2], box[3], origin_y, ny);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) visit(static_cast<size_t>(j) * nx + i);
    }
  };
  start.assign(static_cast<size_t>(nx) * ny + 1, 0);
  for (const Box& box : boxes) for_each_cell(box, [&](size_t cell) { ++start[cell + 1]; });
  for (size_t cell = 1; cell < start.size(); ++cell) start[cell] += start[cell - 1];
  items.resize(start.back());
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (uint32_t k = 0; k < boxes.size(); ++k) {
    for_each_cell(boxes[k], [&](size_t cell) { items[fill[cell]++] = k; });
  }
}

}  // namespace

HeightOracle::HeightOracle(const TerrainMesh& mesh, double cell_m) {
  double lo_x = std::numeric_limits<double>::infinity();
  double lo_y = lo_x;
  double hi_x = -lo_x;
  double hi_y = -lo_x;
  std::vector<Box> boxes;  // x-y bounds of each kept facet
  for (const auto& t : mesh.triangles) {
    const core::Vec3& p0 = mesh.vertices_W[t[0]];
    const core::Vec3& p1 = mesh.vertices_W[t[1]];
    const core::Vec3& p2 = mesh.vertices_W[t[2]];
    const core::Vec3 n = (p1 - p0).cross(p2 - p0);
    if (std::abs(n.z()) < kMinProjectedDoubleArea ||
        std::abs(n.z()) < kMinRelativeNormalZ * n.norm()) {
      continue;
    }
    Facet f;
    f.z_lo = std::min({p0.z(), p1.z(), p2.z()});
    f.z_hi = std::max({p0.z(), p1.z(), p2.z()});
    f.a = -n.x() / n.z();
    f.b = -n.y() / n.z();
    f.c = p0.z() - f.a * p0.x() - f.b * p0.y();
    const double orientation = n.z() > 0 ? 1.0 : -1.0;  // counter-clockwise seen from above?
    const core::Vec3* p[3] = {&p0, &p1, &p2};
    for (int e = 0; e < 3; ++e) {
      const core::Vec3& s = *p[e];
      const core::Vec3& q = *p[(e + 1) % 3];
      // Inward normal of edge s->q of a counter-clockwise triangle: (-dy, dx).
      double nx = -(q.y() - s.y()) * orientation;
      double ny = (q.x() - s.x()) * orientation;
      const double len = std::hypot(nx, ny);
      nx /= len;
      ny /= len;
      f.edge[e][0] = nx;
      f.edge[e][1] = ny;
      f.edge[e][2] = -(nx * s.x() + ny * s.y());
    }
    facets_.push_back(f);
    const double bx0 = std::min({p0.x(), p1.x(), p2.x()});
    const double bx1 = std::max({p0.x(), p1.x(), p2.x()});
    const double by0 = std::min({p0.y(), p1.y(), p2.y()});
    const double by1 = std::max({p0.y(), p1.y(), p2.y()});
    boxes.push_back({bx0, bx1, by0, by1});
    lo_x = std::min(lo_x, bx0);
    hi_x = std::max(hi_x, bx1);
    lo_y = std::min(lo_y, by0);
    hi_y = std::max(hi_y, by1);
  }
  if (facets_.empty()) {
    nx_ = ny_ = 0;
    bucket_start_.assign(1, 0);
    return;
  }
  const double span_x = std::max(hi_x - lo_x, 1e-6);
  const double span_y = std::max(hi_y - lo_y, 1e-6);
  if (!(cell_m > 0)) {
    // Aim at a few small facets per bucket; big ones (the ground) fall in many buckets anyway.
    double small_area = 0.0;
    size_t small = 0;
    for (const auto& b : boxes) {
      const double area = (b[1] - b[0]) * (b[3] - b[2]);
      if (area < 1.0) {
        small_area += area;
        ++small;
      }
    }
    const double mean = small > 0 ? small_area / static_cast<double>(small) : 1.0;
    cell_m = std::clamp(2.0 * std::sqrt(mean), 0.02, 1.0);
  }
  while (std::ceil(span_x / cell_m) * std::ceil(span_y / cell_m) > kMaxBuckets) cell_m *= 1.5;
  cell_m_ = cell_m;
  inv_cell_ = 1.0 / cell_m;
  min_x_ = lo_x - 1e-9;
  min_y_ = lo_y - 1e-9;
  max_x_ = hi_x;
  max_y_ = hi_y;
  nx_ = std::max(1, static_cast<int>(std::ceil((hi_x + 1e-9 - min_x_) * inv_cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((hi_y + 1e-9 - min_y_) * inv_cell_)));

  fill_buckets(boxes, min_x_, min_y_, inv_cell_, nx_, ny_, kEdgeSlack + 1e-12, bucket_start_,
               bucket_facets_);
  // Highest facet top first: a query stops at the first facet whose top is not above its best
  // height so far, as none after it can raise it (the same maximum, fewer facets tested).
  for (size_t bucket = 0; bucket + 1 < bucket_start_.size(); ++bucket) {
    std::sort(bucket_facets_.begin() + bucket_start_[bucket],
              bucket_facets_.begin() + bucket_start_[bucket + 1], [&](uint32_t a, uint32_t b) {
                return facets_[a].z_hi != facets_[b].z_hi ? facets_[a].z_hi > facets_[b].z_hi
                                                          : a < b;
              });
  }
}

double HeightOracle::height_at(double x, double y) const {
  double best = -std::numeric_limits<double>::infinity();
  const double fx = (x - min_x_) * inv_cell_;
  const double fy = (y - min_y_) * inv_cell_;
  if (!(fx >= 0 && fy >= 0 && fx < nx_ && fy < ny_)) return best;
  const size_t bucket = static_cast<size_t>(fy) * nx_ + static_cast<size_t>(fx);
  for (uint32_t k = bucket_start_[bucket]; k < bucket_start_[bucket + 1]; ++k) {
    const Facet& f = facets_[bucket_facets_[k]];
    if (f.z_hi <= best) break;
    bool inside = true;
    for (const auto& e : f.edge) {
      if (e[0] * x + e[1] * y + e[2] < -kEdgeSlack) {
        inside = false;
        break;
      }
    }
    if (inside) best = std::max(best, std::clamp(f.a * x + f.b * y + f.c, f.z_lo, f.z_hi));
  }
  return best;
}

DebrisHeights::DebrisHeights(const std::vector<LoosePiece>& pieces) {
  for (const LoosePiece& p : pieces) {
    Piece piece;
    piece.vertices_P = p.vertices_P;
    piece.triangles = p.triangles;
    pieces_.push_back(std::move(piece));
  }
  std::vector<core::Pose> start;
  for (const LoosePiece& p : pieces) start.push_back(p.X_WP);
  set_poses(start);
}

void DebrisHeights::set_poses(const std::vector<core::Pose>& X_WP) {
  for (size_t k = 0; k < pieces_.size() && k < X_WP.size(); ++k) {
    Piece& piece = pieces_[k];
    piece.vertices_W.resize(piece.vertices_P.size());
    piece.x0 = piece.y0 = std::numeric_limits<double>::infinity();
    piece.x1 = piece.y1 = piece.z1 = -std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < piece.vertices_P.size(); ++i) {
      const core::Vec3 v = X_WP[k] * piece.vertices_P[i];
      piece.vertices_W[i] = v;
      piece.x0 = std::min(piece.x0, v.x());
      piece.x1 = std::max(piece.x1, v.x());
      piece.y0 = std::min(piece.y0, v.y());
      piece.y1 = std::max(piece.y1, v.y());
      piece.z1 = std::max(piece.z1, v.z());
    }
  }
  // Cells of kDebrisCell_m over the finite boxes (a diverged piece's box is not finite; its
  // facets could not match a query anyway).
  constexpr double kDebrisCell_m = 0.25;
  constexpr int kMaxCells = 1 << 20;
  std::vector<Box> boxes;
  std::vector<uint32_t> piece_of_box;
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (uint32_t k = 0; k < pieces_.size(); ++k) {
    const Piece& p = pieces_[k];
    if (!(std::isfinite(p.x0) && std::isfinite(p.x1) && std::isfinite(p.y0) &&
          std::isfinite(p.y1))) {
      continue;
    }
    boxes.push_back({p.x0, p.x1, p.y0, p.y1});
    piece_of_box.push_back(k);
    x0 = std::min(x0, p.x0);
    y0 = std::min(y0, p.y0);
    x1 = std::max(x1, p.x1);
    y1 = std::max(y1, p.y1);
  }
  grid_nx_ = grid_ny_ = 0;
  cell_start_.assign(1, 0);
  cell_pieces_.clear();
  if (boxes.empty()) return;
  double cell = kDebrisCell_m;
  while (((x1 - x0) / cell + 1) * ((y1 - y0) / cell + 1) > kMaxCells) cell *= 2;
  grid_x0_ = x0;
  grid_y0_ = y0;
  grid_inv_cell_ = 1.0 / cell;
  grid_nx_ = static_cast<int>((x1 - x0) * grid_inv_cell_) + 1;
  grid_ny_ = static_cast<int>((y1 - y0) * grid_inv_cell_) + 1;
  fill_buckets(boxes, x0, y0, grid_inv_cell_, grid_nx_, grid_ny_, 0.0, cell_start_, cell_pieces_);
  for (uint32_t& k : cell_pieces_) k = piece_of_box[k];
}

double DebrisHeights::height_at(double x, double y) const {
  return height_at(x, y, -std::numeric_limits<double>::infinity());
}

double DebrisHeights::height_at(double x, double y, double floor) const {
  // A facet's height is a combination of its corners' with weights down to -1e-9 (the edge
  // tolerance below), so it exceeds the piece's highest vertex by under 1e-8 m for pieces
  // smaller than a metre: a piece whose top is that far below the best cannot raise it.
  constexpr double kTopSlack_m = 1e-8;
  double best = floor;
  const double fx = (x - grid_x0_) * grid_inv_cell_;
  const double fy = (y - grid_y0_) * grid_inv_cell_;
  // Outside the grid no box reaches (x, y); the boxes' own test below stays exact.
  if (!(fx >= 0 && fy >= 0 && fx < grid_nx_ && fy < grid_ny_)) return best;
  const size_t cell = static_cast<size_t>(fy) * grid_nx_ + static_cast<size_t>(fx);
  for (uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
    const Piece& piece = pieces_[cell_pieces_[k]];
    if (x < piece.x0 || x > piece.x1 || y < piece.y0 || y > piece.y1) continue;
    if (piece.z1 + kTopSlack_m <= best) continue;
    for (const auto& t : piece.triangles) {
      const core::Vec3& a = piece.vertices_W[t[0]];
      const core::Vec3& b = piece.vertices_W[t[1]];
      const core::Vec3& c = piece.vertices_W[t[2]];
      const double area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
      if (area < 1e-12) continue;  // facing down or vertical: not a top surface
      const double l0 = ((b.x() - x) * (c.y() - y) - (b.y() - y) * (c.x() - x)) / area;
      const double l1 = ((c.x() - x) * (a.y() - y) - (c.y() - y) * (a.x() - x)) / area;
      const double l2 = 1.0 - l0 - l1;
      if (l0 < -1e-9 || l1 < -1e-9 || l2 < -1e-9) continue;
      best = std::max(best, l0 * a.z() + l1 * b.z() + l2 * c.z());
    }
  }
  return best;
}

}  // namespace crawlbench::terrain
