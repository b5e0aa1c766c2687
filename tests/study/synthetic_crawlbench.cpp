// `crawlbench run`, `frontier` and `merge` with the synthetic test runner instead of the physics
// trial: a program for tests that must start processes (mpirun, Slurm jobs) but not simulate.

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "app/frontier_command.hpp"
#include "app/merge_command.hpp"
#include "app/run_command.hpp"
#include "core/config_reader.hpp"
#include "synthetic_runner.hpp"

int main(int argc, char** argv) {
  using crawlbench::core::ExitCode;
  CLI::App app("crawlbench run/frontier/merge with the synthetic test runner (no physics)",
               "synthetic_crawlbench");
  app.require_subcommand(1);
  crawlbench::app::CommandResult result;
  const crawlbench::batch::RunnerFactory synthetic = [](const crawlbench::batch::SuiteSpec&) {
    return std::make_unique<crawlbench::batch::testing::SyntheticRunner>();
  };
  crawlbench::app::add_run_command(app, result, synthetic);
  crawlbench::app::add_frontier_command(app, result, synthetic);
  crawlbench::app::add_merge_command(app, result);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : static_cast<int>(ExitCode::kBadInput);
  } catch (const crawlbench::core::InputError& e) {
    std::cerr << "synthetic_crawlbench: error: " << e.what() << "\n";
    return static_cast<int>(ExitCode::kBadInput);
  } catch (const std::exception& e) {
    std::cerr << "synthetic_crawlbench: internal error: " << e.what() << "\n";
    return static_cast<int>(ExitCode::kInternalError);
  }
  return static_cast<int>(result.exit_code);
}
