#include "report/video.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/error.hpp"
#include "report/process.hpp"

extern char** environ;

namespace crawlbench::report {
namespace {

namespace fs = std::filesystem;

void require_ffmpeg(const fs::path& ffmpeg) {
  if (!is_executable(ffmpeg.string())) {
    throw core::InputError(ffmpeg.string() +
                           " not found: replays need Debian's ffmpeg (apt-get install ffmpeg, "
                           "or bash scripts/install-deps.sh)");
  }
}

fs::path temp_log(const char* stem) {
  return fs::temp_directory_path() /
         (std::string("crawlbench_") + stem + "_" + std::to_string(getpid()) + ".log");
}

std::string format_fps(double fps) {
  std::ostringstream out;
  out.precision(10);
  out << fps;
  return out.str();
}

}  // namespace

std::string choose_video_encoder(const fs::path& ffmpeg) {
  require_ffmpeg(ffmpeg);
  const ProcessResult result = run_process({ffmpeg.string(), "-hide_banner", "-encoders"});
  if (result.exit_code != 0) {
    throw core::InputError(ffmpeg.string() + " -encoders failed: " + result.output);
  }
  std::istringstream text(result.output);
  std::string line;
  while (std::getline(text, line)) {
    std::istringstream words(line);
    std::string flags, name;
    words >> flags >> name;
    if (name == "libx264") return "libx264";
  }
  return "mpeg4";
}

VideoEncoder::VideoEncoder(const fs::path& output, int width, int height, double fps,
                           const fs::path& ffmpeg)
    : output_(output), log_(temp_log("ffmpeg")), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0) {
    throw core::InputError("video size must be positive and even (got " + std::to_string(width) +
                           " x " + std::to_string(height) + ")");
  }
  if (!(fps > 0)) throw core::InputError("video frame rate must be > 0");
  encoder_ = choose_video_encoder(ffmpeg);
  std::vector<std::string> args = {ffmpeg.string(),
                                   "-hide_banner",
                                   "-loglevel",
                                   "error",
                                   "-y",
                                   "-f",
                                   "rawvideo",
                                   "-pix_fmt",
                                   "rgb24",
                                   "-s",
                                   std::to_string(width) + "x" + std::to_string(height),
                                   "-r",
                                   format_fps(fps),
                                   "-i",
                                   "-",
                                   "-an",
                                   "-c:v",
                                   encoder_};
  if (encoder_ == "libx264") {
    args.insert(args.end(), {"-preset", "veryfast", "-crf", "20"});
  } else {
    args.insert(args.end(), {"-q:v", "3"});
  }
  args.insert(args.end(), {"-pix_fmt", "yuv420p", output.string()});

  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) throw std::runtime_error("cannot create a pipe to ffmpeg");
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[0], 0);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[1]);
  posix_spawn_file_actions_addopen(&actions, 1, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  const int rc = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(pipe_fds[0]);
  if (rc != 0) {
    close(pipe_fds[1]);
    pid_ = -1;
    throw core::InputError("cannot start " + ffmpeg.string() + ": " + std::strerror(rc));
  }
  fd_ = pipe_fds[1];
  fcntl(fd_, F_SETFD, FD_CLOEXEC);
  // A dead ffmpeg must give EPIPE here, not kill this process; restored in finish().
  saved_sigpipe_ = std::signal(SIGPIPE, SIG_IGN);
}

VideoEncoder::~VideoEncoder() {
  try {
    finish();
  } catch (const std::exception&) {
    // finish() was not called by the owner: the error has nowhere to go.
  }
}

std::string VideoEncoder::ffmpeg_messages() const {
  std::ifstream in(log_);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  if (s.size() > 2000) s = "..." + s.substr(s.size() - 2000);
  return s;
}

void VideoEncoder::write(const RgbImage& frame) {
  if (fd_ < 0) throw std::logic_error("VideoEncoder: write after finish");
  if (frame.width != width_ || frame.height != height_) {
    throw std::invalid_argument("VideoEncoder: frame of " + std::to_string(frame.width) + " x " +
                                std::to_string(frame.height) + ", the video is " +
                                std::to_string(width_) + " x " + std::to_string(height_));
  }
  const uint8_t* data = frame.pixels.data();
  size_t left = frame.pixels.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("ffmpeg stopped reading frames: " + ffmpeg_messages());
    }
    data += n;
    left -= static_cast<size_t>(n);
  }
  ++frames_;
}

void VideoEncoder::finish() {
  if (pid_ < 0) return;
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  std::signal(SIGPIPE, saved_sigpipe_ ? saved_sigpipe_ : SIG_DFL);
  const std::string messages = ffmpeg_messages();
  std::error_code ec;
  fs::remove(log_, ec);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error("ffmpeg failed writing " + output_.string() + ": " + messages);
  }
}

}  // namespace crawlbench::report
