#pragma once
/// `crawlbench report RESULTS_DIR`: writes a self-contained report.html of a results folder.

#include <CLI/CLI.hpp>

#include "app/commands.hpp"

namespace crawlbench::app {

void add_report_command(CLI::App& app, CommandResult& result);

}  // namespace crawlbench::app
