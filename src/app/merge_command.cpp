#include "app/merge_command.hpp"

#include <iostream>
#include <memory>

#include "harness/run.hpp"

namespace crawlbench::app {

void add_merge_command(CLI::App& app, CommandResult& result) {
  CLI::App* command = app.add_subcommand(
      "merge",
      "Merge the results of shards (crawlbench run --shard I/N) into one folder: refuses "
      "shards of different suites or tool versions, drops duplicates, sorts by trial id");
  auto inputs = std::make_shared<std::vector<std::string>>();
  auto output = std::make_shared<std::string>();
  command->add_option("dirs", *inputs, "Results folders of the shards")->required();
  command->add_option("-o,--output", *output, "The merged results folder")->required();
  command->callback([=, &result]() {
    std::vector<std::filesystem::path> dirs(inputs->begin(), inputs->end());
    const size_t n = harness::merge_results(dirs, *output, std::cout, std::cerr);
    std::cerr << "merged " << n << " trials into " << *output << "\n";
    result.exit_code = core::ExitCode::kOk;
  });
}

}  // namespace crawlbench::app
