#include "report/pictures.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "report/height_image.hpp"
#include "report/video.hpp"
#include "terrain/height_oracle.hpp"

namespace crawlbench::report {

double path_heading(const std::vector<batch::TrajectoryRow>& trajectory) {
  if (trajectory.size() < 2) return trajectory.empty() ? 0.0 : trajectory.front().yaw_rad;
  const core::Vec3 d = trajectory.back().p_WR - trajectory.front().p_WR;
  if (std::hypot(d.x(), d.y()) < 0.1) return trajectory.front().yaw_rad;
  return std::atan2(d.y(), d.x());
}

Camera follow_camera(const batch::TrajectoryRow& row, double heading_rad) {
  // Fixed in direction (not turning with the robot's yaw), so the terrain's motion is seen.
  const core::Vec3 ahead(std::cos(heading_rad), std::sin(heading_rad), 0.0);
  const core::Vec3 target = row.p_WR + 0.15 * ahead + core::Vec3(0.0, 0.0, 0.05);
  return orbit_camera(target, 2.6, heading_rad + core::deg_to_rad(55.0), core::deg_to_rad(22.0));
}

TopDownImage top_down_picture(const RecordedTrial& trial, int max_pixels) {
  const terrain::HeightOracle oracle(trial.terrain);
  std::vector<batch::TrajectoryRow> path = trial.trajectory;
  if (path.empty()) {
    batch::TrajectoryRow start;
    start.p_WR = core::Vec3(trial.trial.start.x_m, trial.trial.start.y_m, 0.0);
    path.push_back(start);
  }
  TopDownImage picture =
      height_image(oracle, view_around(path, trial.terrain.course_length_m,
                                       trial.terrain.course_half_width_m, 1.0, max_pixels));
  draw_path(picture, path);
  return picture;
}

std::vector<double> chosen_moments(const std::vector<batch::TrajectoryRow>& trajectory) {
  if (trajectory.empty()) return {};
  size_t peak = 0;
  for (size_t i = 0; i < trajectory.size(); ++i) {
    if (std::abs(trajectory[i].pitch_rad) > std::abs(trajectory[peak].pitch_rad)) peak = i;
  }
  std::vector<double> t = {trajectory.front().time_s, trajectory[peak].time_s,
                           trajectory.back().time_s};
  // Drop moments closer than half a second to the previous one.
  std::vector<double> out;
  for (double x : t) {
    if (out.empty() || x - out.back() > 0.5) out.push_back(x);
  }
  return out;
}

RgbImage perspective_picture(SceneRenderer& renderer, const RecordedTrial& trial, double t_s,
                             CameraMode mode, int width, int height, int supersample) {
  const batch::TrajectoryRow row = state_at(trial.trajectory, t_s);
  Camera camera;
  if (mode == CameraMode::kFollow) {
    camera = follow_camera(row, path_heading(trial.trajectory));
  } else {
    std::vector<core::Vec3> path;
    for (const auto& r : trial.trajectory) path.push_back(r.p_WR);
    camera = overview_camera(path, static_cast<double>(width) / height);
  }
  const std::vector<core::Pose> X_WL = link_poses_W(*trial.robot, row);
  const std::vector<core::Pose> X_WP = debris_poses_at(trial.terrain, trial.debris_track, t_s);
  return renderer.render(camera, X_WL, width, height, supersample, X_WP);
}

ReplayStats write_replay(const RecordedTrial& trial, const ReplayOptions& options,
                         std::shared_ptr<const sensors::EmbreeDevice> device) {
  if (trial.trajectory.empty()) {
    throw core::InputError("trial '" + trial.trial.id +
                           "' has no recorded trajectory; run it with --record all (or "
                           "--record failures) first");
  }
  if (!(options.fps > 0 && options.fps <= 240)) throw core::InputError("--fps must be in (0, 240]");
  if (!(options.speed > 0 && options.speed <= 100)) {
    throw core::InputError("--speed must be in (0, 100]");
  }
  // Open ffmpeg first, so a missing ffmpeg is reported before any rendering.
  VideoEncoder encoder(options.output, options.width, options.height, options.fps, options.ffmpeg);
  SceneRenderer renderer(std::move(device), trial.terrain, *trial.robot);
  const double t0 = trial.trajectory.front().time_s;
  const double t1 = trial.trajectory.back().time_s;
  const double step = options.speed / options.fps;
  const int frames = static_cast<int>(std::floor((t1 - t0) / step + 1e-9)) + 1;
  const int bar = std::max(2, options.height / 90);
  for (int k = 0; k < frames; ++k) {
    const double t = std::min(t1, t0 + k * step);
    RgbImage frame = perspective_picture(renderer, trial, t, options.camera, options.width,
                                         options.height, options.supersample);
    // Progress bar: elapsed part in the colour of the mode at that moment, the rest dark.
    const double fraction = t1 > t0 ? (t - t0) / (t1 - t0) : 1.0;
    const int filled = static_cast<int>(std::lround(fraction * options.width));
    const Rgb mode = mode_colour(state_at(trial.trajectory, t).mode);
    for (int y = options.height - bar; y < options.height; ++y) {
      for (int x = 0; x < options.width; ++x) frame.set(x, y, x < filled ? mode : Rgb{60, 60, 60});
    }
    encoder.write(frame);
  }
  encoder.finish();
  return {frames, t1 - t0, encoder.encoder()};
}

}  // namespace crawlbench::report
