#pragma once
/// The kinds of YAML config crawlbench reads, each with the reader that checks it. `validate`
/// and `list` use this table; a file says which kind it is with a top-level `kind:` key.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/config_reader.hpp"

namespace crawlbench::app {

struct ConfigKind {
  std::string name;         ///< the value of the top-level `kind:` key
  std::string description;  ///< one line, for `list` and error messages
  std::string example;      ///< a file of this kind in the repository
  /// Runs the kind's reader on the document's root (problems go to its diagnostics).
  std::function<void(const core::ConfigNode& root)> check;
  /// For kinds that read more than one file (a suite's includes, a robot's URDF): reads the
  /// file itself and throws core::ConfigError / core::InputError. Runs after `check`.
  std::function<void(const std::filesystem::path& file)> check_file;
};

/// Every config kind, in the order `list` shows them.
const std::vector<ConfigKind>& config_kinds();

}  // namespace crawlbench::app
