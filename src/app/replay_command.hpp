#pragma once
/// `crawlbench replay RESULTS_DIR --trial ID --video OUT.mp4`: renders a recorded trial with
/// Embree frame by frame and encodes it with ffmpeg; `--png OUT --at T` writes one picture.

#include <CLI/CLI.hpp>

#include "app/commands.hpp"

namespace crawlbench::app {

void add_replay_command(CLI::App& app, CommandResult& result);

}  // namespace crawlbench::app
