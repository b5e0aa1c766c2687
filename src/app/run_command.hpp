#pragma once
/// `crawlbench run SUITE`: runs a suite's trials in parallel and writes its results.

#include <CLI/CLI.hpp>

#include "app/commands.hpp"
#include "batch/trial.hpp"

namespace crawlbench::app {

/// The runner of real trials (sim + sensors + control): runner::SimulationRunner.
batch::RunnerFactory default_runner_factory();

void add_run_command(CLI::App& app, CommandResult& result);
/// As above with another runner (tests use a synthetic one).
void add_run_command(CLI::App& app, CommandResult& result, batch::RunnerFactory factory);

}  // namespace crawlbench::app
