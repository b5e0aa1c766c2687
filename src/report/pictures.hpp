#pragma once
/// Pictures and replays of recorded trials: the top-down height image with the path, Embree
/// renders of the robot on its terrain at chosen moments, and replay videos frame by frame.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "report/height_image.hpp"
#include "report/image.hpp"
#include "report/recorded_trial.hpp"
#include "report/renderer.hpp"
#include "sensors/embree_device.hpp"

namespace crawlbench::report {

/// How a perspective view follows the robot.
enum class CameraMode {
  kFollow,    ///< behind-right of the robot, 2.6 m away, fixed in direction, moving along
  kOverview,  ///< fixed for the whole trial, seeing the whole path from the side
};

/// The main direction of a trajectory in W, rad: start to end (the first yaw if it hardly
/// moved).
double path_heading(const std::vector<batch::TrajectoryRow>& trajectory);

/// A camera following the robot at a recorded row (see CameraMode::kFollow): 55 deg round
/// from straight behind (along `heading_rad`) towards the right, 22 deg above.
Camera follow_camera(const batch::TrajectoryRow& row, double heading_rad);

/// The top-down height image of the trial's terrain with its path (if recorded) drawn on it.
TopDownImage top_down_picture(const RecordedTrial& trial, int max_pixels = 900);

/// Moments worth a picture, s: the start, the moment of the largest |pitch| and the end (fewer
/// if they coincide). Empty without a trajectory.
std::vector<double> chosen_moments(const std::vector<batch::TrajectoryRow>& trajectory);

/// One render of the robot at time t_s of its trajectory (which must not be empty).
RgbImage perspective_picture(SceneRenderer& renderer, const RecordedTrial& trial, double t_s,
                             CameraMode mode, int width, int height, int supersample = 2);

/// What a replay is made of.
struct ReplayOptions {
  std::filesystem::path output;  ///< the video file (.mp4)
  double fps = 20.0;             ///< frames per second of the video, in (0, 240]
  double speed = 1.0;            ///< simulated seconds per video second, in (0, 100]
  int width = 960;               ///< px, even, in [16, 3840]
  int height = 540;              ///< px, even, in [16, 2160]
  int supersample = 1;           ///< rays per pixel along each axis, in [1, 4]
  CameraMode camera = CameraMode::kFollow;
  std::filesystem::path ffmpeg = "/usr/bin/ffmpeg";
};

/// What a replay wrote.
struct ReplayStats {
  int frames = 0;
  double duration_s = 0.0;  ///< simulated time covered
  std::string encoder;      ///< libx264 or mpeg4
};

/// Renders the recorded trajectory frame by frame (interpolated at the video's frame times)
/// and encodes it with ffmpeg; a thin bar at the bottom shows progress, coloured by mode.
/// Throws core::InputError without a trajectory or without ffmpeg.
ReplayStats write_replay(const RecordedTrial& trial, const ReplayOptions& options,
                         std::shared_ptr<const sensors::EmbreeDevice> device);

}  // namespace crawlbench::report
