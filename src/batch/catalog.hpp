#pragma once
/// What batch offers by name, for `crawlbench list`: parameter distributions, outcomes
/// and trajectory recording modes.

#include "core/catalog.hpp"

namespace crawlbench::batch {

core::Catalog catalog();

}  // namespace crawlbench::batch
