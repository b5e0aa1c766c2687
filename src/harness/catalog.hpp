#pragma once
/// What the harness offers by name, for `crawlbench list`: parameter distributions, outcomes
/// and trajectory recording modes.

#include "core/catalog.hpp"

namespace crawlbench::harness {

core::Catalog catalog();

}  // namespace crawlbench::harness
