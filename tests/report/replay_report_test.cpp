// End to end: a tiny real run (two short trials of the paper's 0.20 m step, trajectories
// recorded), then `crawlbench replay` to a video whose frames (decoded with ffmpeg) show the
// robot moving along +x over the terrain, and `crawlbench report` to a report.html that headless
// Chromium renders with its tables and plots. Without ffmpeg or Chromium the test skips, except
// under CI=true, where both are installed (scripts/install-deps.sh) and their absence fails.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "common/files.hpp"
#include "report/image.hpp"
#include "report/recorded_trial.hpp"
#include "report/renderer.hpp"

namespace crawlbench::report {
namespace {

using crawlbench::testing::read_text;

namespace fs = std::filesystem;

const char* kFfmpeg = "/usr/bin/ffmpeg";
const char* kChromium = "/usr/bin/chromium";

bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

int sh(const std::string& command) {
  const int rc = std::system(command.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// One results folder for every test of this file, made once.
class ReplayReportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: ctest runs every test of this file in its own process.
    dir_ =
        fs::temp_directory_path() / ("crawlbench_replay_report_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // The paper's 0.20 m step (configs/suites/paper.yaml), cut short: "climb" ends at 9 s
    // on top of the step (a timeout, so the report has a failure), "approach" succeeds at
    // x = 0.6 m at 0.2 and 0.3 m/s (a sweep, so the report has a parameter plot).
    std::ofstream(dir_ / "suite.yaml") << R"(kind: suite
name: tiny
seed: 1
robot: )" << CRAWLBENCH_SOURCE_DIR << R"(/assets/crawler/robot.yaml
controller: kanazawa2025
map_source: {type: oracle}
physics: {belt_friction: 1.5}
success: {time_limit_s: 9, tilt_limit_deg: 80, stuck: {distance_m: 0.05, window_s: 8}}
scenarios:
  - name: climb
    terrain: {type: step, height_m: 0.20, distance_m: 1.0, length_m: 1.5}
    command: {type: constant, v_mps: 0.2}
    success: {goal: {x_min_m: 4.0}}
    trials: 1
  - name: approach
    terrain: {type: step, height_m: 0.20, distance_m: 1.0, length_m: 1.5}
    command: {type: constant, v_mps: {grid: [0.2, 0.3]}}
    success: {goal: {x_min_m: 0.6}}
    trials: 1
)";
    results_ = dir_ / "results";
    run_rc_ =
        sh(std::string(CRAWLBENCH_BINARY) + " run " + (dir_ / "suite.yaml").string() + " -o " +
           results_.string() + " --record all -q -j 2 > " + (dir_ / "run.log").string() + " 2>&1");
  }
  void TearDown() override { keep_ = keep_ || HasFailure(); }
  static void TearDownTestSuite() {
    if (keep_) {
      std::cerr << "kept " << dir_ << " for a look\n";
    } else {
      fs::remove_all(dir_);
    }
  }

  static fs::path dir_;
  static fs::path results_;
  static int run_rc_;
  static bool keep_;
};

fs::path ReplayReportTest::dir_;
fs::path ReplayReportTest::results_;
int ReplayReportTest::run_rc_ = -1;
bool ReplayReportTest::keep_ = false;

bool body_blue(const Rgb& c) { return c[2] - c[0] > 45 && c[2] - c[1] > 25 && c[2] > 60; }

/// Where the robot is in a frame: the centroid of its body-blue pixels, and their count.
struct RobotPixels {
  double x = -1, y = -1;
  int count = 0;
};
RobotPixels robot_pixels(const RgbImage& frame) {
  RobotPixels p{0, 0, 0};
  for (int y = 0; y < frame.height; ++y) {
    for (int x = 0; x < frame.width; ++x) {
      if (body_blue(frame.at(x, y))) {
        p.x += x;
        p.y += y;
        ++p.count;
      }
    }
  }
  if (p.count) {
    p.x /= p.count;
    p.y /= p.count;
  }
  return p;
}

TEST_F(ReplayReportTest, ReplayVideoShowsTheRobotDrivingAlongItsPath) {
  ASSERT_EQ(run_rc_, 0) << read_text(dir_ / "run.log");
  ASSERT_TRUE(fs::exists(results_ / "trajectories" / "climb__0.csv"));
  // Without a trajectory, or for an unknown trial, replay refuses with exit code 2 and says
  // how to record one.
  {
    const fs::path copy = dir_ / "no_trajectories";
    fs::remove_all(copy);
    fs::create_directories(copy);
    for (const char* f : {"trials.jsonl", "run.json", "suite.yaml", "summary.json"}) {
      fs::copy_file(results_ / f, copy / f);
    }
    const fs::path refuse_log = dir_ / "refuse.log";
    EXPECT_EQ(sh(std::string(CRAWLBENCH_BINARY) + " replay " + copy.string() +
                 " --trial 'climb#0' --video " + (dir_ / "x.mp4").string() + " > " +
                 refuse_log.string() + " 2>&1"),
              2);
    EXPECT_NE(read_text(refuse_log).find("--record"), std::string::npos) << read_text(refuse_log);
    EXPECT_EQ(sh(std::string(CRAWLBENCH_BINARY) + " replay " + results_.string() +
                 " --trial 'nope#0' --video " + (dir_ / "x.mp4").string() + " > " +
                 refuse_log.string() + " 2>&1"),
              2);
  }
  if (!fs::exists(kFfmpeg)) {
    if (in_ci()) FAIL() << kFfmpeg << " is missing; CI installs it (scripts/install-deps.sh)";
    GTEST_SKIP() << kFfmpeg << " is missing (apt-get install ffmpeg): replay not tested";
  }
  const fs::path video = dir_ / "climb.mp4";
  const fs::path log = dir_ / "replay.log";
  ASSERT_EQ(sh(std::string(CRAWLBENCH_BINARY) + " replay " + results_.string() +
               " --trial 'climb#0' --video " + video.string() +
               " --camera overview --fps 4 --width 320 --height 180 > " + log.string() + " 2>&1"),
            0)
      << read_text(log);
  ASSERT_TRUE(fs::exists(video));
  EXPECT_GT(fs::file_size(video), 5000u);
  // One frame every 0.25 s of the recorded span (rows from 0.001 s to 9 s): 36 frames.
  const auto rows = read_trajectory_csv(results_ / "trajectories" / "climb__0.csv");
  const int expected =
      static_cast<int>(std::floor((rows.back().time_s - rows.front().time_s) * 4 + 1e-9)) + 1;
  EXPECT_NE(read_text(log).find(" " + std::to_string(expected) + " frames"), std::string::npos)
      << read_text(log);

  const fs::path frames = dir_ / "frames";
  fs::create_directories(frames);
  ASSERT_EQ(sh(std::string(kFfmpeg) + " -hide_banner -loglevel error -i " + video.string() + " " +
               (frames / "f_%03d.png").string()),
            0);
  int decoded = 0;
  for (const auto& entry : fs::directory_iterator(frames))
    decoded += entry.path().extension() == ".png";
  EXPECT_EQ(decoded, expected);
  // Four frames about 3 s apart: at 0.2 m/s the robot moves about 0.6 m between them, towards
  // +x, which the overview camera (from the robot's right) shows as rightwards.
  std::vector<RobotPixels> seen;
  for (int k : {1, 1 + (expected - 1) / 3, 1 + 2 * (expected - 1) / 3, expected}) {
    char name[32];
    std::snprintf(name, sizeof name, "f_%03d.png", k);
    const RgbImage frame = read_png(frames / name);
    ASSERT_EQ(frame.width, 320);
    ASSERT_EQ(frame.height, 180);
    const RobotPixels robot = robot_pixels(frame);
    EXPECT_GT(robot.count, 40) << name << ": too few body-blue pixels, the robot is not there";
    seen.push_back(robot);
    // The rest is terrain and sky: sand-coloured pixels (red well above blue) cover a lot.
    int sand = 0;
    for (int y = 0; y < frame.height; ++y) {
      for (int x = 0; x < frame.width; ++x) {
        const Rgb c = frame.at(x, y);
        sand += c[0] > c[2] + 25;
      }
    }
    EXPECT_GT(sand, frame.width * frame.height / 5) << name << ": no terrain";
  }
  for (size_t i = 1; i < seen.size(); ++i) {
    EXPECT_GT(seen[i].x, seen[i - 1].x + 3.0) << "frame " << i << " did not move right";
  }
  EXPECT_GT(seen.back().x - seen.front().x, 25.0);
  // It climbed onto the step (z from 0.085 to about 0.28 m): drawn higher at the end.
  EXPECT_GT(rows.back().p_WR.z(), 0.25);
  EXPECT_LT(seen.back().y, seen.front().y - 10.0);
  for (const RobotPixels& r : seen) {
    std::cerr << "robot pixels: " << r.count << " at (" << r.x << ", " << r.y << ")\n";
  }

  // A still with the follow camera keeps the robot near the middle of the picture.
  const fs::path still = dir_ / "still.png";
  ASSERT_EQ(sh(std::string(CRAWLBENCH_BINARY) + " replay " + results_.string() +
               " --trial 'climb#0' --png " + still.string() +
               " --at 6 --width 320 --height 180 > " + log.string() + " 2>&1"),
            0)
      << read_text(log);
  const RobotPixels centred = robot_pixels(read_png(still));
  EXPECT_GT(centred.count, 300);
  EXPECT_NEAR(centred.x, 160, 50);
  EXPECT_NEAR(centred.y, 90, 40);
}

TEST_F(ReplayReportTest, ReportRendersInChromiumWithTablesAndPlots) {
  ASSERT_EQ(run_rc_, 0) << read_text(dir_ / "run.log");
  const fs::path log = dir_ / "report.log";
  ASSERT_EQ(sh(std::string(CRAWLBENCH_BINARY) + " report " + results_.string() + " > " +
               log.string() + " 2>&1"),
            0)
      << read_text(log);
  const fs::path html = results_ / "report.html";
  const std::string text = read_text(html);
  ASSERT_FALSE(text.empty());
  // Self-contained: every image inline, nothing fetched.
  size_t images = 0, inline_images = 0;
  for (size_t p = text.find("<img"); p != std::string::npos; p = text.find("<img", p + 1)) ++images;
  for (size_t p = text.find("src=\"data:image/png;base64,"); p != std::string::npos;
       p = text.find("src=\"data:image/png;base64,", p + 1)) {
    ++inline_images;
  }
  EXPECT_EQ(images, inline_images);
  EXPECT_EQ(text.find("<link"), std::string::npos);
  EXPECT_EQ(text.find("<script"), std::string::npos);
  EXPECT_EQ(text.find("http://"), std::string::npos);
  EXPECT_EQ(text.find("https://"), std::string::npos);
  for (const char* needle :
       {"climb#0", "approach", "timeout", "Success rate per scenario", "Failures (1 of 3",
        "Success rate and max tilt against command.v_mps", "Wilson"}) {
    EXPECT_NE(text.find(needle), std::string::npos) << needle;
  }
  const std::string out = read_text(log);
  if (out.find("warning") != std::string::npos) ADD_FAILURE() << out;
  // Plots: success rate, tilt, and two trajectories; pictures: top-down and renders.
  EXPECT_GE(images, 8u) << out;
  EXPECT_TRUE(fs::exists(results_ / "plots" / "success_rate.png"));
  EXPECT_TRUE(fs::exists(results_ / "plots" / "trajectory_climb__0.png"));
  // The one failure group's representative (climb#0) has its replay inline, as an MP4.
  size_t videos = 0;
  for (size_t p = text.find("<video"); p != std::string::npos; p = text.find("<video", p + 1)) {
    ++videos;
  }
  EXPECT_EQ(videos, 1u);
  EXPECT_NE(text.find("src=\"data:video/mp4;base64,"), std::string::npos);
  EXPECT_NE(text.find("Replay of climb#0, one of 1: out of time"), std::string::npos);
  EXPECT_NE(out.find("1 videos"), std::string::npos) << out;
  EXPECT_GT(fs::file_size(results_ / "plots" / "videos" / "climb__0.mp4"), 1000u);

  if (!fs::exists(kChromium)) {
    if (in_ci()) FAIL() << kChromium << " is missing; CI installs it (scripts/install-deps.sh)";
    GTEST_SKIP() << kChromium << " is missing (apt-get install chromium): screenshot not tested";
  }
  const fs::path shot = dir_ / "report.png";
  const fs::path profile = dir_ / "chromium-profile";
  const std::string chromium =
      std::string("timeout 120 ") + kChromium +
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
      " --disable-background-networking --disable-component-update --disable-sync"
      " --disable-dev-shm-usage --hide-scrollbars --user-data-dir=" +
      profile.string() + " --screenshot=" + shot.string() + " --window-size=1280,2000 file://" +
      fs::absolute(html).string() + " > " + (dir_ / "chromium.log").string() + " 2>&1";
  ASSERT_EQ(sh(chromium), 0) << read_text(dir_ / "chromium.log");
  const RgbImage page = read_png(shot);
  ASSERT_EQ(page.width, 1280);
  ASSERT_EQ(page.height, 2000);
  // Bands of the page: not blank, and with the colours of what must be there.
  auto band = [&](int y0, int y1, int& non_white, size_t& distinct, int& plot_blue,
                  int& header_blue) {
    std::set<uint32_t> colours;
    non_white = plot_blue = header_blue = 0;
    for (int y = y0; y < y1; ++y) {
      for (int x = 0; x < page.width; ++x) {
        const Rgb c = page.at(x, y);
        non_white += c[0] < 235 || c[1] < 235 || c[2] < 235;
        colours.insert(c[0] << 16 | c[1] << 8 | c[2]);
        // The success-rate bars (#4a78c2) and the table headers (#e8eef9).
        plot_blue +=
            std::abs(c[0] - 0x4a) < 8 && std::abs(c[1] - 0x78) < 8 && std::abs(c[2] - 0xc2) < 8;
        header_blue +=
            std::abs(c[0] - 0xe8) < 3 && std::abs(c[1] - 0xee) < 3 && std::abs(c[2] - 0xf9) < 3;
      }
    }
    distinct = colours.size();
  };
  int non_white = 0, plot_blue = 0, header_blue = 0;
  size_t distinct = 0;
  band(0, 2000, non_white, distinct, plot_blue, header_blue);
  std::cerr << "screenshot: " << non_white << " non-white pixels, " << distinct << " colours, "
            << plot_blue << " bar-blue, " << header_blue << " header-blue\n";
  // A blank page has none; this report has about 11 % (text, tables, plots, pictures).
  EXPECT_GT(non_white, 1280 * 2000 / 20);
  EXPECT_GT(distinct, 500u);
  EXPECT_GT(plot_blue, 2000) << "no success-rate bars in the screenshot";
  EXPECT_GT(header_blue, 2000) << "no table headers in the screenshot";
  // The top quarter (title, metadata, summary table) has text: dark pixels in many rows.
  int text_rows = 0;
  for (int y = 0; y < 500; ++y) {
    int dark = 0;
    for (int x = 0; x < page.width; ++x) {
      const Rgb c = page.at(x, y);
      dark += c[0] < 100 && c[1] < 100 && c[2] < 100;
    }
    text_rows += dark > 5;
  }
  EXPECT_GT(text_rows, 100);
}

}  // namespace
}  // namespace crawlbench::report
