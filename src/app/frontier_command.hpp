#pragma once
/// `crawlbench frontier SUITE --scenario S --param KEY[=LO:HI] [--param KEY2[=LO:HI]]`: where a
/// controller's success probability crosses a target, searched adaptively (study/frontier.hpp).

#include <CLI/CLI.hpp>

#include "app/commands.hpp"
#include "batch/trial.hpp"

namespace crawlbench::app {

void add_frontier_command(CLI::App& app, CommandResult& result);
/// As above with another runner (tests use a synthetic one).
void add_frontier_command(CLI::App& app, CommandResult& result, batch::RunnerFactory factory);

}  // namespace crawlbench::app
