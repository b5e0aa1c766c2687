#pragma once
/// The kinds of YAML config crawlbench reads, each with the reader that checks it. `validate`
/// and `list` use this table; a file says which kind it is with a top-level `kind:` key.

#include <functional>
#include <string>
#include <vector>

#include "core/config_reader.hpp"

namespace crawlbench::app {

struct ConfigKind {
  std::string name;         ///< the value of the top-level `kind:` key
  std::string description;  ///< one line, for `list` and error messages
  std::string example;      ///< a file of this kind in the repository
  std::function<void(const core::ConfigNode& root)> check;  ///< runs the kind's reader
};

/// Every config kind, in the order `list` shows them.
const std::vector<ConfigKind>& config_kinds();

}  // namespace crawlbench::app
