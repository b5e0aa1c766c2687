#include <iostream>

#include "app/commands.hpp"
#include "core/version.hpp"

namespace crawlbench::app {

void add_version_command(CLI::App& app, CommandResult& result) {
  CLI::App* command = app.add_subcommand(
      "version", "Print the version, git revision, build type and Bullet precision");
  command->callback([&result] {
    const core::BuildInfo& info = core::build_info();
    std::cout << "crawlbench " << info.version << "\n"
              << "git revision: " << info.git_revision << "\n"
              << "build type: " << info.build_type << "\n"
              << "compiler: " << info.compiler << "\n"
              << "bullet precision: " << info.bullet_precision << "\n";
    result.exit_code = core::ExitCode::kOk;
  });
}

}  // namespace crawlbench::app
