#include "report/height_image.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace crawlbench::report {
namespace {

/// A perceptually ordered map from 0 (low) to 1 (high): dark blue, teal, green, yellow.
Rgb colour_map(double u) {
  static constexpr std::array<std::array<double, 3>, 5> kStops = {
      {{40, 50, 120}, {35, 110, 160}, {40, 165, 130}, {150, 200, 70}, {245, 225, 60}}};
  u = std::clamp(u, 0.0, 1.0) * (kStops.size() - 1);
  const size_t i = std::min(static_cast<size_t>(u), kStops.size() - 2);
  const double f = u - i;
  Rgb c;
  for (int k = 0; k < 3; ++k) {
    c[k] = static_cast<uint8_t>(std::lround(kStops[i][k] + f * (kStops[i + 1][k] - kStops[i][k])));
  }
  return c;
}

}  // namespace

Rgb mode_colour(const std::string& mode) {
  if (mode == "traversing") return {255, 120, 30};
  if (mode == "driving") return {255, 255, 255};
  if (mode == "none" || mode.empty()) return {170, 170, 170};
  static constexpr std::array<Rgb, 4> kPalette = {Rgb{230, 50, 200}, Rgb{255, 60, 60},
                                                  Rgb{120, 255, 255}, Rgb{255, 255, 120}};
  size_t h = 0;
  for (char c : mode) h = h * 31 + static_cast<unsigned char>(c);
  return kPalette[h % kPalette.size()];
}

TopDownView view_around(const std::vector<batch::TrajectoryRow>& path, double course_length_m,
                        double course_half_width_m, double margin_m, int max_pixels) {
  // Along x the whole course; across y the path with the margin, and the course only as far
  // as 1.5 m from the centre line: a wide course would otherwise make a tall, empty picture.
  double lo_x = 0.0, hi_x = std::max(course_length_m, 0.5);
  const double half_y = std::min(std::max(course_half_width_m, 0.5), 1.5);
  double lo_y = -half_y, hi_y = half_y;
  for (const batch::TrajectoryRow& r : path) {
    lo_x = std::min(lo_x, r.p_WR.x());
    hi_x = std::max(hi_x, r.p_WR.x());
    lo_y = std::min(lo_y, r.p_WR.y() - margin_m);
    hi_y = std::max(hi_y, r.p_WR.y() + margin_m);
  }
  TopDownView view;
  view.min_x_m = lo_x - margin_m;
  view.max_x_m = hi_x + margin_m;
  view.min_y_m = lo_y;
  view.max_y_m = hi_y;
  const double extent = std::max(view.max_x_m - view.min_x_m, view.max_y_m - view.min_y_m);
  view.cell_m = std::max(0.01, extent / std::max(16, max_pixels));
  return view;
}

TopDownImage height_image(const terrain::HeightOracle& oracle, const TopDownView& view) {
  TopDownImage out;
  out.view = view;
  const int w =
      std::max(1, static_cast<int>(std::ceil((view.max_x_m - view.min_x_m) / view.cell_m)));
  const int h =
      std::max(1, static_cast<int>(std::ceil((view.max_y_m - view.min_y_m) / view.cell_m)));
  std::vector<double> z(static_cast<size_t>(w) * h);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const double x = view.min_x_m + (c + 0.5) * view.cell_m;
      const double y = view.max_y_m - (r + 0.5) * view.cell_m;
      const double v = oracle.height_at(x, y);
      z[static_cast<size_t>(r) * w + c] = v;
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  if (!std::isfinite(lo)) lo = hi = 0.0;
  out.z_min_m = lo;
  out.z_max_m = hi;
  const double range = hi - lo > 1e-6 ? hi - lo : 1.0;
  out.image = RgbImage(w, h, {0, 0, 0});
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const double v = z[static_cast<size_t>(r) * w + c];
      if (!std::isfinite(v)) continue;
      // Hill shading from the slope towards the upper left: edges of steps stand out.
      auto at = [&](int rr, int cc) {
        rr = std::clamp(rr, 0, h - 1);
        cc = std::clamp(cc, 0, w - 1);
        const double q = z[static_cast<size_t>(rr) * w + cc];
        return std::isfinite(q) ? q : v;
      };
      const double dzdx = (at(r, c + 1) - at(r, c - 1)) / (2 * view.cell_m);
      const double dzdy = (at(r - 1, c) - at(r + 1, c)) / (2 * view.cell_m);
      double shade = std::clamp(1.0 + 0.35 * (-dzdx + dzdy) / std::sqrt(2.0), 0.55, 1.25);
      const Rgb base = colour_map((v - lo) / range);
      // A faint line every metre of W, for scale.
      const double x = view.min_x_m + (c + 0.5) * view.cell_m;
      const double y = view.max_y_m - (r + 0.5) * view.cell_m;
      const bool grid = std::abs(x - std::round(x)) < 0.5 * view.cell_m ||
                        std::abs(y - std::round(y)) < 0.5 * view.cell_m;
      if (grid) shade *= 0.8;
      out.image.set(c, r,
                    {static_cast<uint8_t>(std::min(255.0, base[0] * shade)),
                     static_cast<uint8_t>(std::min(255.0, base[1] * shade)),
                     static_cast<uint8_t>(std::min(255.0, base[2] * shade))});
    }
  }
  return out;
}

void draw_path(TopDownImage& picture, const std::vector<batch::TrajectoryRow>& path) {
  if (path.empty()) return;
  const double width = std::max(2.0, 0.03 / picture.view.cell_m);
  // A black edge first, then the mode colours on top.
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t i = 1; i < path.size(); ++i) {
      const auto& a = path[i - 1].p_WR;
      const auto& b = path[i].p_WR;
      draw_line(picture.image, picture.column(a.x()), picture.row(a.y()), picture.column(b.x()),
                picture.row(b.y()), pass == 0 ? width + 2 : width,
                pass == 0 ? Rgb{0, 0, 0} : mode_colour(path[i - 1].mode));
    }
  }
  const double r = std::max(4.0, 0.06 / picture.view.cell_m);
  const auto& s = path.front().p_WR;
  const auto& e = path.back().p_WR;
  fill_disc(picture.image, picture.column(s.x()), picture.row(s.y()), r + 1.5, {0, 0, 0});
  fill_disc(picture.image, picture.column(s.x()), picture.row(s.y()), r, {40, 200, 60});
  fill_disc(picture.image, picture.column(e.x()), picture.row(e.y()), r + 1.5, {0, 0, 0});
  fill_disc(picture.image, picture.column(e.x()), picture.row(e.y()), r, {230, 40, 40});
}

}  // namespace crawlbench::report
