// Generators of the procedural terrain types (everything but rubble, meshes and heightmaps).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "terrain/course.hpp"
#include "terrain/mesh_builder.hpp"

namespace crawlbench::terrain {

using core::Vec2;
using core::Vec3;

namespace {

std::string format(const char* pattern, double a = 0, double b = 0, double c = 0, double d = 0) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), pattern, a, b, c, d);
  return buffer;
}

// The band between two lines turned by yaw about +z, clipped to |y| <= half_width: the points
// p with s0 <= n.(p - (x0, 0)) <= s1, n = (cos yaw, sin yaw). Counter-clockwise from above.
std::array<Vec2, 4> oblique_band(double x0, double s0, double s1, double yaw, double half_width) {
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  const auto x_at = [&](double offset, double y) { return x0 + (offset - s * y) / c; };
  return {Vec2(x_at(s0, -half_width), -half_width), Vec2(x_at(s1, -half_width), -half_width),
          Vec2(x_at(s1, half_width), half_width), Vec2(x_at(s0, half_width), half_width)};
}

double max_x(std::span<const Vec2> polygon) {
  double m = -1e300;
  for (const Vec2& p : polygon) m = std::max(m, p.x());
  return m;
}
double min_x(std::span<const Vec2> polygon) {
  double m = 1e300;
  for (const Vec2& p : polygon) m = std::min(m, p.x());
  return m;
}

// Evenly spaced values from a to b (inclusive) no further apart than `step`.
void append_range(std::vector<double>& out, double a, double b, double step) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a) / step - 1e-9)));
  for (int i = 0; i <= n; ++i) {
    const double v = a + (b - a) * i / n;
    if (out.empty() || v > out.back() + 1e-9) out.push_back(v);
  }
}

}  // namespace

// ---- flat ------------------------------------------------------------------------------------

Piece make_flat_piece(const FlatSpec& spec) {
  Piece piece;
  piece.length_m = spec.length_m;
  piece.half_width_m = spec.width_m / 2;
  piece.mesh.description = format("flat %.2f m", spec.length_m);
  return piece;
}

// ---- slope -----------------------------------------------------------------------------------

Piece make_slope_piece(const SlopeSpec& spec) {
  Piece piece;
  const double hw = spec.width_m / 2;
  const double t = spec.cross_slope_rad != 0.0 ? spec.transition_m : 0.0;
  const double d = spec.distance_m;
  const double L = spec.length_m;
  const double tan_pitch = std::tan(spec.inclination_rad);
  const double tan_roll = std::tan(spec.cross_slope_rad);
  const double end = d + 2 * t + L;
  // Cross-slope weight: 0 before, rising over the first transition, 1 along the section,
  // falling back to 0 over the second transition.
  const auto weight = [&](double x) {
    if (t <= 0) return (x >= d && x <= d + L) ? 1.0 : 0.0;
    if (x <= d || x >= end) return 0.0;
    if (x < d + t) return (x - d) / t;
    if (x > d + t + L) return (end - x) / t;
    return 1.0;
  };
  const auto height = [&](double x, double y) {
    return tan_pitch * std::clamp(x - d - t, 0.0, L) + tan_roll * y * weight(x);
  };
  std::vector<double> xs = {0.0};
  if (t > 0) {
    append_range(xs, d, d + t, 0.1);
    append_range(xs, d + t, d + t + L, L);
    append_range(xs, d + t + L, end, 0.1);
  } else {
    append_range(xs, d, end, L);
  }
  std::vector<double> ys;
  append_range(ys, -hw, 0.0, t > 0 ? 0.25 : hw);
  append_range(ys, 0.0, hw, t > 0 ? 0.25 : hw);
  std::vector<double> z;
  double lowest = 0.0;
  for (double y : ys) {
    for (double x : xs) {
      z.push_back(height(x, y));
      lowest = std::min(lowest, z.back());
    }
  }
  piece.exit_level_m = tan_pitch * L;
  piece.base_level_m = std::min({0.0, piece.exit_level_m, lowest});
  add_heightfield(piece.mesh, xs, ys, z, piece.base_level_m - kEmbedDepth);
  piece.length_m = end;
  piece.half_width_m = hw;
  piece.mesh.description =
      format("slope %.1f deg pitch, %.1f deg roll over %.2f m",
             core::rad_to_deg(spec.inclination_rad), core::rad_to_deg(spec.cross_slope_rad), L);
  return piece;
}

// ---- step ------------------------------------------------------------------------------------

Piece make_step_piece(const StepSpec& spec) {
  Piece piece;
  const double hw = spec.width_m / 2;
  piece.half_width_m = hw;
  if (spec.up) {
    const auto block = oblique_band(spec.distance_m, 0.0, spec.length_m, spec.yaw_rad, hw);
    add_vertical_prism(piece.mesh, block, -kEmbedDepth, spec.height_m);
    piece.length_m = max_x(block);
    piece.x_min_m = std::min(0.0, min_x(block));
  } else {
    // The robot starts on top: level 0 up to the edge, then the drop to -height.
    const auto edge = oblique_band(spec.distance_m, 0.0, 0.0, spec.yaw_rad, hw);
    const double back = std::min(0.0, min_x(edge) - 0.5);
    const std::array<Vec2, 4> top = {Vec2(back, -hw), edge[0], edge[3], Vec2(back, hw)};
    add_vertical_prism(piece.mesh, top, -spec.height_m - kEmbedDepth, 0.0);
    piece.length_m = max_x(edge);
    piece.x_min_m = back;
    piece.exit_level_m = -spec.height_m;
    piece.base_level_m = -spec.height_m;
  }
  piece.mesh.description = std::string("step ") + (spec.up ? "up" : "down") +
                           format(" %.2f m at %.2f m, edge yaw %.1f deg", spec.height_m,
                                  spec.distance_m, core::rad_to_deg(spec.yaw_rad));
  return piece;
}

// ---- stairs ----------------------------------------------------------------------------------

Piece make_stairs_piece(const StairsSpec& spec) {
  Piece piece;
  const double hw = spec.width_m / 2;
  const int n = spec.count;
  const double r = spec.riser_m;
  const double t = spec.tread_m;
  const auto edge_x = [&](int k) { return spec.distance_m + (k - 1) * t; };  // k = 1..n
  piece.half_width_m = hw;
  piece.length_m = edge_x(n) + spec.landing_m;
  if (spec.up) {
    for (int k = 1; k <= n; ++k) {
      const double x1 = k < n ? edge_x(k + 1) : piece.length_m;
      add_box(piece.mesh, Vec3(edge_x(k), -hw, -kEmbedDepth), Vec3(x1, hw, k * r));
      if (spec.nosing_m > 0) {
        add_box(piece.mesh, Vec3(edge_x(k) - spec.nosing_m, -hw, k * r - spec.nosing_thickness_m),
                Vec3(edge_x(k), hw, k * r));
      }
    }
    piece.exit_level_m = n * r;
  } else {
    const double bottom = -n * r - kEmbedDepth;
    add_box(piece.mesh, Vec3(0.0, -hw, bottom), Vec3(edge_x(1), hw, 0.0));
    for (int k = 1; k < n; ++k) {
      add_box(piece.mesh, Vec3(edge_x(k), -hw, bottom), Vec3(edge_x(k + 1), hw, -k * r));
    }
    for (int k = 1; spec.nosing_m > 0 && k <= n; ++k) {
      const double top = -(k - 1) * r;
      add_box(piece.mesh, Vec3(edge_x(k), -hw, top - spec.nosing_thickness_m),
              Vec3(edge_x(k) + spec.nosing_m, hw, top));
    }
    piece.exit_level_m = -n * r;
    piece.base_level_m = -n * r;
  }
  piece.mesh.description = std::string("stairs ") + (spec.up ? "up" : "down") +
                           format(" %.0f x %.3f m risers, %.3f m treads (%.1f deg)", n, r, t,
                                  core::rad_to_deg(std::atan2(r, t)));
  return piece;
}

// ---- stepfield -------------------------------------------------------------------------------

Piece make_stepfield_piece(const StepfieldSpec& spec, core::Rng& rng) {
  Piece piece;
  const int c = spec.columns;
  const int rows = spec.rows;
  const int m = spec.max_units;
  std::vector<int> units(static_cast<size_t>(c) * rows, 1);
  const auto at = [&](int i, int j) -> int& { return units[static_cast<size_t>(j) * c + i]; };
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < c; ++i) {
      switch (spec.layout) {
        case StepfieldSpec::Layout::kFlat:
          // Random in the first quadrant, mirrored in x and y: the same from either side.
          if (i < (c + 1) / 2 && j < (rows + 1) / 2)
            at(i, j) = static_cast<int>(rng.uniform_int(1, m));
          break;
        case StepfieldSpec::Layout::kHill: {
          const double u = std::abs(i + 0.5 - c / 2.0) / (c / 2.0);
          const double v = std::abs(j + 0.5 - rows / 2.0) / (rows / 2.0);
          at(i, j) = 1 + static_cast<int>(std::lround((m - 1) * (1.0 - std::max(u, v))));
          break;
        }
        case StepfieldSpec::Layout::kDiagonalHill: {
          const double s = std::abs((i + 0.5) / c - (j + 0.5) / rows);
          at(i, j) = 1 + static_cast<int>(std::lround((m - 1) * (1.0 - s)));
          break;
        }
      }
    }
  }
  if (spec.layout == StepfieldSpec::Layout::kFlat) {
    for (int j = 0; j < rows; ++j) {
      for (int i = 0; i < c; ++i) at(i, j) = at(std::min(i, c - 1 - i), std::min(j, rows - 1 - j));
    }
  }
  const double y0 = -rows * spec.unit_m / 2;
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < c; ++i) {
      const double x = spec.distance_m + i * spec.unit_m;
      const double y = y0 + j * spec.unit_m;
      add_box(piece.mesh, Vec3(x, y, -kEmbedDepth),
              Vec3(x + spec.unit_m, y + spec.unit_m, at(i, j) * spec.height_unit_m));
    }
  }
  piece.length_m = spec.distance_m + c * spec.unit_m;
  piece.half_width_m = std::max(spec.width_m / 2, -y0);
  static const char* kLayouts[] = {"flat", "hill", "diagonal hill"};
  piece.mesh.description = std::string("stepfield ") + kLayouts[static_cast<int>(spec.layout)] +
                           format(" %.0f x %.0f posts of %.3f m, up to %.2f m", c, rows,
                                  spec.unit_m, m * spec.height_unit_m);
  return piece;
}

// ---- crossing ramps --------------------------------------------------------------------------

Piece make_crossing_ramps_piece(const CrossingRampsSpec& spec) {
  Piece piece;
  const double c = spec.cell_m;
  const double h = c * std::tan(spec.angle_rad);
  const double y0 = -spec.rows * c / 2;
  for (int j = 0; j < spec.rows; ++j) {
    for (int i = 0; i < spec.columns; ++i) {
      const double x = spec.distance_m + i * c;
      const double y = y0 + j * c;
      // Corner heights (x0y0, x1y0, x0y1, x1y1): pitch ramps on even cells, roll ramps on odd
      // ones, each direction alternating, so the robot meets pitch and roll in turn.
      std::array<double, 4> z;
      if ((i + j) % 2 == 0) {
        z = (j % 2 == 0) ? std::array<double, 4>{0, h, 0, h} : std::array<double, 4>{h, 0, h, 0};
      } else {
        z = (i % 2 == 0) ? std::array<double, 4>{0, 0, h, h} : std::array<double, 4>{h, h, 0, 0};
      }
      const std::array<double, 2> xs = {x, x + c};
      const std::array<double, 2> ys = {y, y + c};
      add_heightfield(piece.mesh, xs, ys, z, -kEmbedDepth);
    }
  }
  piece.length_m = spec.distance_m + spec.columns * c;
  piece.half_width_m = std::max(spec.width_m / 2, -y0);
  piece.mesh.description = format("crossing ramps %.0f x %.0f of %.2f m at %.1f deg", spec.columns,
                                  spec.rows, c, core::rad_to_deg(spec.angle_rad));
  return piece;
}

// ---- gap -------------------------------------------------------------------------------------

Piece make_gap_piece(const GapSpec& spec) {
  Piece piece;
  const double hw = spec.width_m / 2;
  const double bottom = -spec.depth_m - kEmbedDepth;
  const double far_x = spec.distance_m + spec.gap_m;
  add_box(piece.mesh, Vec3(0, -hw, bottom), Vec3(spec.distance_m, hw, 0));
  add_box(piece.mesh, Vec3(far_x, -hw, bottom), Vec3(far_x + spec.far_length_m, hw, 0));
  piece.length_m = far_x + spec.far_length_m;
  piece.half_width_m = hw;
  piece.base_level_m = -spec.depth_m;
  piece.mesh.description =
      format("gap %.2f m wide, %.2f m deep at %.2f m", spec.gap_m, spec.depth_m, spec.distance_m);
  return piece;
}

// ---- rails -----------------------------------------------------------------------------------

Piece make_rails_piece(const RailsSpec& spec) {
  Piece piece;
  const double hw = spec.width_m / 2;
  // A rail at angle a to the path is an oblique band whose edge yaw is a - 90 deg.
  const double yaw = spec.angle_rad - core::kPi / 2;
  const double w = spec.rail_width_m;
  double end = 0.0;
  double begin = 0.0;
  for (int k = 0; k < spec.count; ++k) {
    const double x = spec.distance_m + k * spec.spacing_m;
    const auto band = oblique_band(x, -w / 2, w / 2, yaw, hw);
    add_vertical_prism(piece.mesh, band, -kEmbedDepth, spec.height_m);
    end = std::max(end, max_x(band));
    begin = std::min(begin, min_x(band));
  }
  piece.length_m = end;
  piece.x_min_m = begin;
  piece.half_width_m = hw;
  piece.mesh.description = format("rails %.0f x %.2f m high at %.1f deg to the path", spec.count,
                                  spec.height_m, core::rad_to_deg(spec.angle_rad));
  return piece;
}

// ---- random heightfield ----------------------------------------------------------------------

Piece make_random_heightfield_piece(const RandomHeightfieldSpec& spec, core::Rng& rng) {
  Piece piece;
  std::vector<double> xs;
  std::vector<double> ys;
  append_range(xs, spec.distance_m, spec.distance_m + spec.length_m, spec.cell_m);
  append_range(ys, -spec.field_width_m / 2, spec.field_width_m / 2, spec.cell_m);
  const size_t nx = xs.size();
  const size_t ny = ys.size();
  std::vector<double> z(nx * ny, 0.0);
  if (spec.noise == RandomHeightfieldSpec::Noise::kUniform) {
    for (size_t j = 1; j + 1 < ny; ++j) {
      for (size_t i = 1; i + 1 < nx; ++i) z[j * nx + i] = rng.uniform(0.0, spec.amplitude_m);
    }
  } else {
    // Value noise: uniform values on a lattice of spacing `wavelength`, blended with
    // smoothstep weights (continuous slope), scaled to [0, amplitude].
    const double lambda = spec.wavelength_m;
    const size_t lx = static_cast<size_t>(std::ceil(spec.length_m / lambda)) + 2;
    const size_t ly = static_cast<size_t>(std::ceil(spec.field_width_m / lambda)) + 2;
    std::vector<double> lattice(lx * ly);
    for (double& v : lattice) v = rng.uniform();
    const auto smooth = [](double u) { return u * u * (3 - 2 * u); };
    for (size_t j = 1; j + 1 < ny; ++j) {
      for (size_t i = 1; i + 1 < nx; ++i) {
        const double u = (xs[i] - xs[0]) / lambda;
        const double v = (ys[j] - ys[0]) / lambda;
        const size_t a = std::min(static_cast<size_t>(u), lx - 2);
        const size_t b = std::min(static_cast<size_t>(v), ly - 2);
        const double fu = smooth(std::clamp(u - a, 0.0, 1.0));
        const double fv = smooth(std::clamp(v - b, 0.0, 1.0));
        const double top = lattice[b * lx + a] * (1 - fu) + lattice[b * lx + a + 1] * fu;
        const double bot =
            lattice[(b + 1) * lx + a] * (1 - fu) + lattice[(b + 1) * lx + a + 1] * fu;
        z[j * nx + i] = spec.amplitude_m * (top * (1 - fv) + bot * fv);
      }
    }
  }
  add_heightfield(piece.mesh, xs, ys, z, -kEmbedDepth);
  piece.length_m = xs.back();
  piece.half_width_m = std::max(spec.width_m / 2, spec.field_width_m / 2);
  const std::string noise =
      spec.noise == RandomHeightfieldSpec::Noise::kUniform ? "uniform" : "smooth";
  piece.mesh.description =
      "random heightfield (" + noise + ")" +
      format(" up to %.3f m, %.2f x %.2f m", spec.amplitude_m, spec.length_m, spec.field_width_m);
  return piece;
}

// ---- the generators --------------------------------------------------------------------------

namespace {
TerrainMesh single(Piece piece) {
  std::string description = piece.mesh.description;
  return assemble_course({std::move(piece)}, description);
}
}  // namespace

TerrainMesh generate_flat(const FlatSpec& spec, core::Rng&) {
  return single(make_flat_piece(spec));
}
TerrainMesh generate_slope(const SlopeSpec& spec, core::Rng&) {
  return single(make_slope_piece(spec));
}
TerrainMesh generate_step(const StepSpec& spec, core::Rng&) {
  return single(make_step_piece(spec));
}
TerrainMesh generate_stairs(const StairsSpec& spec, core::Rng&) {
  return single(make_stairs_piece(spec));
}
TerrainMesh generate_stepfield(const StepfieldSpec& spec, core::Rng& rng) {
  return single(make_stepfield_piece(spec, rng));
}
TerrainMesh generate_crossing_ramps(const CrossingRampsSpec& spec, core::Rng&) {
  return single(make_crossing_ramps_piece(spec));
}
TerrainMesh generate_gap(const GapSpec& spec, core::Rng&) { return single(make_gap_piece(spec)); }
TerrainMesh generate_rails(const RailsSpec& spec, core::Rng&) {
  return single(make_rails_piece(spec));
}
TerrainMesh generate_random_heightfield(const RandomHeightfieldSpec& spec, core::Rng& rng) {
  return single(make_random_heightfield_piece(spec, rng));
}

}  // namespace crawlbench::terrain
