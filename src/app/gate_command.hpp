#pragma once
/// `crawlbench gate RESULTS_DIR`: checks a run against its suite's gate rules and a baseline.

#include <CLI/CLI.hpp>

#include "app/commands.hpp"

namespace crawlbench::app {

void add_gate_command(CLI::App& app, CommandResult& result);

}  // namespace crawlbench::app
