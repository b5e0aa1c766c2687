#pragma once
/// Gathers the catalogs of every layer (terrain types, controllers, sensors, map sources).

#include "core/catalog.hpp"

namespace crawlbench::app {

/// Everything the built layers offer by name, grouped by category.
core::Catalog full_catalog();

}  // namespace crawlbench::app
