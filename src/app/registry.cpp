#include "app/registry.hpp"

#include "hosting/controller_factory.hpp"
#include "sensors/catalog.hpp"
#include "sim/catalog.hpp"
#include "terrain/terrain_spec.hpp"

namespace crawlbench::app {

core::Catalog full_catalog() {
  core::Catalog catalog;
  for (const core::Catalog& layer :
       {terrain::catalog(), sim::catalog(), sensors::catalog(), hosting::catalog()}) {
    catalog.insert(catalog.end(), layer.begin(), layer.end());
  }
  return catalog;
}

}  // namespace crawlbench::app
