// VideoEncoder and write_replay (src/report/video.cpp, pictures.cpp): clear errors without
// ffmpeg or a trajectory; frames sent in come back out of the file in order.
#include "report/video.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "report/pictures.hpp"
#include "terrain/terrain_spec.hpp"

namespace crawlbench::report {
namespace {

namespace fs = std::filesystem;

RecordedTrial flat_trial(bool with_trajectory) {
  RecordedTrial trial;
  trial.trial.id = "flat#0";
  core::Rng rng(1);
  trial.terrain = terrain::generate_terrain(terrain::FlatSpec{}, rng);
  trial.robot = std::make_shared<const robot::RobotModel>(
      robot::load_robot(CRAWLBENCH_SOURCE_DIR "/assets/crawler/robot.yaml"));
  if (with_trajectory) {
    trial.trajectory.resize(2);
    trial.trajectory[0].p_WR = core::Vec3(0, 0, 0.085);
    trial.trajectory[1].time_s = 0.5;
    trial.trajectory[1].p_WR = core::Vec3(0.1, 0, 0.085);
  }
  return trial;
}

TEST(Video, MissingFfmpegOrTrajectoryIsAClearError) {
  const fs::path out = fs::temp_directory_path() / "crawlbench_video_test_missing.mp4";
  try {
    VideoEncoder encoder(out, 32, 32, 10, "/nonexistent/ffmpeg");
    FAIL() << "no error without ffmpeg";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("apt-get install ffmpeg"), std::string::npos) << e.what();
  }
  ReplayOptions options;
  options.output = out;
  options.ffmpeg = "/nonexistent/ffmpeg";
  EXPECT_THROW(write_replay(flat_trial(true), options, sensors::make_embree_device()),
               core::InputError);
  try {
    write_replay(flat_trial(false), options, sensors::make_embree_device());
    FAIL() << "no error without a trajectory";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--record"), std::string::npos) << e.what();
  }
  EXPECT_THROW(VideoEncoder(out, 33, 32, 10, "/nonexistent/ffmpeg"), core::InputError);  // odd
  EXPECT_FALSE(fs::exists(out));
}

TEST(Video, FramesComeBackInOrder) {
  if (!fs::exists(kDefaultFfmpeg)) {
    const char* ci = std::getenv("CI");
    if (ci && std::string(ci) == "true") FAIL() << kDefaultFfmpeg << " missing; CI installs it";
    GTEST_SKIP() << kDefaultFfmpeg << " is missing (apt-get install ffmpeg)";
  }
  const fs::path dir =
      fs::temp_directory_path() / ("crawlbench_video_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::vector<Rgb> colours = {{200, 30, 30}, {30, 200, 30}, {30, 30, 200}, {220, 220, 40}};
  {
    VideoEncoder encoder(dir / "v.mp4", 64, 48, 5);
    EXPECT_TRUE(encoder.encoder() == "libx264" || encoder.encoder() == "mpeg4");
    for (const Rgb& c : colours) encoder.write(RgbImage(64, 48, c));
    EXPECT_THROW(encoder.write(RgbImage(32, 48)), std::invalid_argument);
    encoder.finish();
    EXPECT_EQ(encoder.frames(), 4);
  }
  ASSERT_EQ(std::system((std::string(kDefaultFfmpeg) + " -hide_banner -loglevel error -i " +
                         (dir / "v.mp4").string() + " " + (dir / "f%d.png").string())
                            .c_str()),
            0);
  for (size_t i = 0; i < colours.size(); ++i) {
    const RgbImage frame = read_png(dir / ("f" + std::to_string(i + 1) + ".png"));
    const Rgb c = frame.at(32, 24);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], colours[i][k], 12) << "frame " << i << " " << k;
  }
  EXPECT_FALSE(fs::exists(dir / "f5.png"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace crawlbench::report
