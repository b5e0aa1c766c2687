#include "app/merge_command.hpp"

#include <iostream>
#include <memory>

#include "analysis/history.hpp"
#include "study/run.hpp"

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
  auto db = std::make_shared<std::string>();
  command->add_option("--db", *db,
                      "Append the merged run to this SQLite history (created if needed), as "
                      "run --db does for a run in one piece");
  command->callback([=, &result]() {
    std::vector<std::filesystem::path> dirs(inputs->begin(), inputs->end());
    const size_t n = study::merge_results(dirs, *output, std::cout, std::cerr);
    std::cerr << "merged " << n << " trials into " << *output << "\n";
    if (!db->empty()) {
      analysis::History history(*db);
      const int64_t run_id = history.append_run(*output);
      std::cerr << "history: run " << run_id << " in " << *db << "\n";
    }
    result.exit_code = core::ExitCode::kOk;
  });
}

}  // namespace crawlbench::app
