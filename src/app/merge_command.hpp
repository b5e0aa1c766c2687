#pragma once
/// `crawlbench merge DIR... -o OUT`: merges the results of shards into one.

#include <CLI/CLI.hpp>

#include "app/commands.hpp"

namespace crawlbench::app {

void add_merge_command(CLI::App& app, CommandResult& result);

}  // namespace crawlbench::app
