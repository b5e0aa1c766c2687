#include "app/registry.hpp"

namespace crawlbench::app {

core::Catalog full_catalog() {
  core::Catalog catalog;
  // Each layer appends its own catalog here as it is built (terrain, sensors, control, ...).
  return catalog;
}

}  // namespace crawlbench::app
