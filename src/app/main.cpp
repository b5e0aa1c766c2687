// The crawlbench command line: parses options and calls the library. Nothing else lives here.

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "app/bench_command.hpp"
#include "app/commands.hpp"
#include "app/frontier_command.hpp"
#include "app/gate_command.hpp"
#include "app/merge_command.hpp"
#include "app/replay_command.hpp"
#include "app/report_command.hpp"
#include "app/run_command.hpp"
#include "app/terrain_command.hpp"
#include "core/config_reader.hpp"

namespace {

constexpr const char* kExitCodes =
    "Exit codes: 0 ok; 1 a gate rule or success criterion failed; 2 bad usage or bad input "
    "(config, file, option); 3 internal error; 130 interrupted (SIGINT: what finished is "
    "recorded, --resume continues); 143 a --mpi run ended by its launcher (SIGTERM).";

}  // namespace

int main(int argc, char** argv) {
  using crawlbench::core::ExitCode;
  CLI::App app(
      "crawlbench: batch evaluation of flipper controllers for tracked rescue robots. It runs "
      "many Bullet worlds in parallel, each with a crawler on generated terrain, and aggregates "
      "success, collision and tilt statistics.",
      "crawlbench");
  app.footer(std::string(kExitCodes) +
             "\nRun 'crawlbench COMMAND --help' for a command's options.");
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print the help of every command");

  crawlbench::app::CommandResult result;
  crawlbench::app::add_version_command(app, result);
  crawlbench::app::add_list_command(app, result);
  crawlbench::app::add_validate_command(app, result);
  crawlbench::app::add_run_command(app, result);
  crawlbench::app::add_frontier_command(app, result);
  crawlbench::app::add_merge_command(app, result);
  crawlbench::app::add_gate_command(app, result);
  crawlbench::app::add_terrain_command(app, result);
  crawlbench::app::add_report_command(app, result);
  crawlbench::app::add_replay_command(app, result);
  crawlbench::app::add_bench_command(app, result);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the message
    return static_cast<int>(ExitCode::kBadInput);
  } catch (const crawlbench::core::InputError& e) {
    std::cerr << "crawlbench: error: " << e.what() << "\n";
    return static_cast<int>(ExitCode::kBadInput);
  } catch (const std::exception& e) {
    std::cerr << "crawlbench: internal error: " << e.what() << "\n";
    return static_cast<int>(ExitCode::kInternalError);
  }
  return static_cast<int>(result.exit_code);
}
