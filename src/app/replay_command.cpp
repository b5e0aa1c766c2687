#include "app/replay_command.hpp"

#include <iomanip>
#include <iostream>
#include <memory>

#include "report/pictures.hpp"
#include "sensors/embree_device.hpp"

namespace crawlbench::app {
namespace {

struct ReplayArguments {
  std::string dir;
  std::string trial;
  std::string video;
  std::string png;
  std::string top_down;
  double at_s = -1.0;
  std::string camera = "follow";
  report::ReplayOptions replay;
};

}  // namespace

void add_replay_command(CLI::App& app, CommandResult& result) {
  CLI::App* command = app.add_subcommand(
      "replay",
      "Render a recorded trial headless with Embree: a video (frame by frame, encoded by "
      "/usr/bin/ffmpeg) and/or still pictures. The trial needs a trajectory: run the suite with "
      "--record all or --record failures (or one trial: crawlbench run SUITE --trial ID "
      "--record all)");
  auto a = std::make_shared<ReplayArguments>();
  command->add_option("results", a->dir, "Results folder of crawlbench run")
      ->required()
      ->check(CLI::ExistingDirectory);
  command->add_option("--trial", a->trial, "Trial id, SCENARIO#INDEX")->required();
  command->add_option("--video", a->video, "Video file to write (.mp4)");
  command->add_option("--png", a->png, "Perspective picture to write (PNG), at --at");
  command->add_option("--top-down", a->top_down,
                      "Top-down height picture with the path to write (PNG)");
  command->add_option("--at", a->at_s,
                      "Time of the --png picture in s (default: the moment of largest |pitch|)");
  command->add_option("--fps", a->replay.fps, "Video frames per second (default 20)")
      ->check(CLI::Range(1.0, 240.0));
  command->add_option("--speed", a->replay.speed, "Simulated seconds per video second (default 1)")
      ->check(CLI::Range(0.01, 100.0));
  command->add_option("--width", a->replay.width, "Frame width in pixels, even (default 960)")
      ->check(CLI::Range(16, 3840));
  command->add_option("--height", a->replay.height, "Frame height in pixels, even (default 540)")
      ->check(CLI::Range(16, 2160));
  command
      ->add_option("--supersample", a->replay.supersample,
                   "Rays per pixel along each axis, 1-4 (default 1; 2 is smoother, 4x slower)")
      ->check(CLI::Range(1, 4));
  command
      ->add_option("--camera", a->camera,
                   "follow (behind the robot, moving along) or overview (fixed, whole path)")
      ->check(CLI::IsMember({"follow", "overview"}));
  command->callback([a, &result]() {
    if (a->video.empty() && a->png.empty() && a->top_down.empty()) {
      throw CLI::ValidationError("--video/--png/--top-down", "give at least one output");
    }
    if (a->replay.width % 2 != 0 || a->replay.height % 2 != 0) {
      throw CLI::ValidationError("--width/--height", "must be even (H.264 needs it)");
    }
    const report::CameraMode mode =
        a->camera == "overview" ? report::CameraMode::kOverview : report::CameraMode::kFollow;
    const report::ResultsFolder results(a->dir);
    const report::RecordedTrial trial = results.load(a->trial, true);
    auto device = sensors::make_embree_device();
    if (!a->top_down.empty()) {
      report::write_png(report::top_down_picture(trial).image, a->top_down);
      std::cout << "wrote " << a->top_down << "\n";
    }
    if (!a->png.empty()) {
      const std::vector<double> moments = report::chosen_moments(trial.trajectory);
      const double t = a->at_s >= 0 ? a->at_s : moments[moments.size() > 1 ? 1 : 0];
      report::SceneRenderer renderer(device, trial.terrain, *trial.robot);
      report::write_png(report::perspective_picture(renderer, trial, t, mode, a->replay.width,
                                                    a->replay.height, 2),
                        a->png);
      std::cout << "wrote " << a->png << " (t = " << std::fixed << std::setprecision(2) << t
                << " s)\n";
    }
    if (!a->video.empty()) {
      report::ReplayOptions o = a->replay;
      o.output = a->video;
      o.camera = mode;
      const report::ReplayStats stats = report::write_replay(trial, o, device);
      std::cout << "wrote " << a->video << ": " << stats.frames << " frames, " << std::fixed
                << std::setprecision(2) << stats.duration_s << " s of the trial, " << stats.encoder
                << "\n";
    }
    result.exit_code = core::ExitCode::kOk;
  });
}

}  // namespace crawlbench::app
