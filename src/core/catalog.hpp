#pragma once
/// What a layer offers to users by name (terrain types, controllers, sensors, map sources),
/// for `crawlbench list` and for "did you mean" suggestions.

#include <string>
#include <vector>

namespace crawlbench::core {

struct CatalogEntry {
  std::string category;     ///< "terrain", "controller", "sensor", "map source", "command source"
  std::string name;         ///< the name a config uses
  std::string description;  ///< one line
};

using Catalog = std::vector<CatalogEntry>;

}  // namespace crawlbench::core
