#pragma once
/// What the sensors layer offers by name, for `crawlbench list`.

#include "core/catalog.hpp"

namespace crawlbench::sensors {

/// LiDAR presets (category "sensor"), the IMU (category "sensor") and the map sources
/// (category "map source").
core::Catalog catalog();

}  // namespace crawlbench::sensors
