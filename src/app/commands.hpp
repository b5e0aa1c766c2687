#pragma once
/// The subcommands of the crawlbench command line. Each adds itself to the CLI11 app and sets
/// the process exit code through the shared `CommandResult`.

#include <CLI/CLI.hpp>

#include "core/error.hpp"

namespace crawlbench::app {

/// What the subcommand that ran asks the process to exit with.
struct CommandResult {
  core::ExitCode exit_code = core::ExitCode::kOk;
};

void add_version_command(CLI::App& app, CommandResult& result);
void add_list_command(CLI::App& app, CommandResult& result);
void add_validate_command(CLI::App& app, CommandResult& result);

}  // namespace crawlbench::app
