#pragma once
/// Top-down pictures of a terrain: heights from terrain::HeightOracle, colour-mapped and
/// hill-shaded, with the robot's recorded path drawn on them, coloured by controller mode.
/// Image x runs along +x of W, image up along +y of W.

#include <string>
#include <vector>

#include "batch/metrics.hpp"
#include "report/image.hpp"
#include "terrain/height_oracle.hpp"

namespace crawlbench::report {

/// A rectangle of W's x-y plane and the size of one pixel in it, metres.
struct TopDownView {
  double min_x_m = -1.0, max_x_m = 5.0;  ///< max > min
  double min_y_m = -1.5, max_y_m = 1.5;  ///< max > min
  double cell_m = 0.02;                  ///< > 0
};

/// A top-down image and where it lies in W.
struct TopDownImage {
  RgbImage image;
  TopDownView view;
  double z_min_m = 0.0, z_max_m = 0.0;  ///< the height range of the colour map
  /// Pixel coordinates (x right, y down) of a point of W's x-y plane.
  double column(double x_m) const { return (x_m - view.min_x_m) / view.cell_m; }
  double row(double y_m) const { return (view.max_y_m - y_m) / view.cell_m; }
};

/// The colour of a controller mode label on pictures and plots ("traversing" orange,
/// "driving" white, "none" grey, others from a fixed palette by name).
Rgb mode_colour(const std::string& mode);

/// A view that holds the path with a margin of `margin_m` and the course along x (x in
/// [0, course_length]) and across y up to 1.5 m from the centre line, at most `max_pixels`
/// wide or high.
TopDownView view_around(const std::vector<batch::TrajectoryRow>& path, double course_length_m,
                        double course_half_width_m, double margin_m = 1.0, int max_pixels = 900);

/// Heights colour-mapped (blue low, yellow high) and shaded by their slope, with a faint line
/// every metre of W. Cells without surface are black.
TopDownImage height_image(const terrain::HeightOracle& oracle, const TopDownView& view);

/// Draws the path of the robot origin (a black-edged line coloured by mode), a green disc at
/// the start and a red one at the end.
void draw_path(TopDownImage& picture, const std::vector<batch::TrajectoryRow>& path);

}  // namespace crawlbench::report
