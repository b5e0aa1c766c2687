#include "sim/catalog.hpp"

#include "sim/world.hpp"

namespace crawlbench::sim {

core::Catalog catalog() {
  return {
      {"contact part", to_string(RobotPart::kMainBelt),
       "running surface of a body track, including the arcs round its pulleys"},
      {"contact part", to_string(RobotPart::kFlipperBelt),
       "running surface of a flipper, its whole length and both arcs"},
      {"contact part", to_string(RobotPart::kHull), "body hull or the side face of a body track"},
      {"contact part", to_string(RobotPart::kSensor), "a link listed in robot.yaml sensor_links"},
      {"contact part", to_string(RobotPart::kFlipperSide), "side face (side plate) of a flipper"},
  };
}

}  // namespace crawlbench::sim
