#pragma once
/// What the sim layer offers by name: the contact part labels of sim::Contact.

#include "core/catalog.hpp"

namespace crawlbench::sim {

core::Catalog catalog();

}  // namespace crawlbench::sim
