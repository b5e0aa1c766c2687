#pragma once
/// Video files from rendered frames: raw RGB frames piped into Debian's ffmpeg, encoded with
/// libx264 when this ffmpeg has it, else with its own mpeg4 encoder.

#include <sys/types.h>

#include <filesystem>
#include <string>

#include "report/image.hpp"

namespace crawlbench::report {

inline constexpr const char* kDefaultFfmpeg = "/usr/bin/ffmpeg";

/// The encoder to use with this ffmpeg: "libx264" if `ffmpeg -encoders` lists it, else
/// "mpeg4". Throws core::InputError if ffmpeg is missing or does not run.
std::string choose_video_encoder(const std::filesystem::path& ffmpeg = kDefaultFfmpeg);

/// One video being written. Frames must all be width x height (both even: H.264 with 4:2:0
/// chroma needs it).
class VideoEncoder {
 public:
  /// Starts ffmpeg writing `output` (its container from the extension, e.g. .mp4) at `fps`
  /// frames per second. Throws core::InputError if ffmpeg is missing (with how to install it)
  /// or the size is odd.
  VideoEncoder(const std::filesystem::path& output, int width, int height, double fps,
               const std::filesystem::path& ffmpeg = kDefaultFfmpeg);
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  /// Sends one frame. Throws std::runtime_error if ffmpeg has gone (with its messages).
  void write(const RgbImage& frame);
  /// Closes the stream and waits for ffmpeg; throws std::runtime_error with its messages if
  /// it failed. Called by the destructor if not called before (errors then ignored).
  void finish();

  const std::string& encoder() const { return encoder_; }
  int frames() const { return frames_; }

 private:
  std::string ffmpeg_messages() const;

  std::filesystem::path output_;
  std::filesystem::path log_;
  std::string encoder_;
  int width_ = 0;
  int height_ = 0;
  int frames_ = 0;
  int fd_ = -1;
  pid_t pid_ = -1;
  void (*saved_sigpipe_)(int) = nullptr;
};

}  // namespace crawlbench::report
