#include <iostream>

#include "app/commands.hpp"
#include "app/config_kinds.hpp"
#include "core/text.hpp"

namespace crawlbench::app {

namespace {

// Checks one file; prints its problems to stderr. Returns whether it is valid.
bool validate_file(const std::string& path, const std::string& forced_kind) {
  auto document = core::ConfigDocument::load_file(path);
  if (document->parsed()) {
    core::ConfigNode root = document->root();
    std::string kind_name = forced_kind;
    if (kind_name.empty()) {
      root.read("kind", kind_name);
    } else {
      root.allow("kind");
    }
    std::vector<std::string> names;
    for (const ConfigKind& kind : config_kinds()) names.push_back(kind.name);
    const ConfigKind* chosen = nullptr;
    for (const ConfigKind& kind : config_kinds()) {
      if (kind.name == kind_name) chosen = &kind;
    }
    if (chosen) {
      chosen->check(root);
      document->check_unknown_keys();
      if (chosen->check_file && document->diagnostics().empty()) {
        try {
          chosen->check_file(path);
        } catch (const core::ConfigError& e) {
          for (const core::Diagnostic& d : e.diagnostics().kept()) document->diagnostics().add(d);
        } catch (const core::InputError& e) {
          core::Diagnostic d;
          d.where.file = path;
          d.message = e.what();
          document->diagnostics().add(d);
        }
      }
    } else if (kind_name.empty()) {
      root.error(
          "cannot tell what kind of config this is: add a top-level 'kind:' key or pass "
          "--kind (one of " +
          core::join_or(names) + ")");
    } else {
      std::string message = "unknown kind '" + kind_name + "'; expected " + core::join_or(names);
      if (auto suggestion = core::closest_match(kind_name, names)) {
        message += " (did you mean '" + *suggestion + "'?)";
      }
      root.error_at("kind", message);
    }
  }
  if (document->diagnostics().empty()) {
    std::cout << path << ": ok\n";
    return true;
  }
  std::cerr << document->diagnostics().format();
  std::cerr << path << ": " << document->diagnostics().total() << " problem"
            << (document->diagnostics().total() == 1 ? "" : "s") << "\n";
  return false;
}

}  // namespace

void add_validate_command(CLI::App& app, CommandResult& result) {
  CLI::App* command = app.add_subcommand(
      "validate",
      "Check YAML config files (suites, terrains, robots, controllers, sensors) and report every "
      "problem with file:line:column and key path. Exit 0 if all are valid, 2 otherwise");
  auto files = std::make_shared<std::vector<std::string>>();
  auto kind = std::make_shared<std::string>();
  command->add_option("FILE", *files, "YAML files to check; each says its kind with 'kind:'")
      ->required();
  std::vector<std::string> kind_names;
  for (const ConfigKind& k : config_kinds()) kind_names.push_back(k.name);
  command
      ->add_option("--kind", *kind,
                   "Check every FILE as this kind, whatever its 'kind:' key says (one of " +
                       core::join_or(kind_names) + ")")
      ->check(CLI::IsMember(kind_names));
  command->callback([&result, files, kind] {
    bool all_valid = true;
    for (const std::string& file : *files) all_valid = validate_file(file, *kind) && all_valid;
    result.exit_code = all_valid ? core::ExitCode::kOk : core::ExitCode::kBadInput;
  });
}

}  // namespace crawlbench::app
