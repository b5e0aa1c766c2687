#include <iostream>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/config_kinds.hpp"
#include "app/registry.hpp"

namespace crawlbench::app {

void add_list_command(CLI::App& app, CommandResult& result) {
  CLI::App* command = app.add_subcommand(
      "list",
      "List what crawlbench offers by name: terrain types, controllers, sensors, map "
      "sources, command sources and config kinds");
  auto json = std::make_shared<bool>(false);
  command->add_flag("--json", *json, "Print one JSON array of {category, name, description}");
  command->callback([&result, json] {
    core::Catalog catalog = full_catalog();
    for (const ConfigKind& kind : config_kinds()) {
      catalog.push_back(
          {"config kind", kind.name, kind.description + " (e.g. " + kind.example + ")"});
    }
    if (*json) {
      nlohmann::json out = nlohmann::json::array();
      for (const core::CatalogEntry& e : catalog) {
        out.push_back({{"category", e.category}, {"name", e.name}, {"description", e.description}});
      }
      std::cout << out.dump(2) << "\n";
    } else {
      std::string category;
      for (const core::CatalogEntry& e : catalog) {
        if (e.category != category) {
          std::cout << (category.empty() ? "" : "\n") << e.category << ":\n";
          category = e.category;
        }
        std::cout << "  " << e.name << std::string(e.name.size() < 22 ? 22 - e.name.size() : 1, ' ')
                  << e.description << "\n";
      }
    }
    result.exit_code = core::ExitCode::kOk;
  });
}

}  // namespace crawlbench::app
