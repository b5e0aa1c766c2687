#pragma once
/// Which part of the robot a contact touches: the label the simulator puts on every contact and
/// the metrics count collisions by; and the names of the four flippers. One vocabulary for every
/// layer.

#include <array>

namespace crawlbench::core {

/// The flippers in the order every per-flipper array uses (joint targets, angles, metrics).
inline constexpr std::array<const char*, 4> kFlipperNames = {"LF", "LB", "RF", "RB"};

enum class RobotPart {
  kMainBelt,     ///< the running surface of a body track (incl. the arcs round its pulleys)
  kFlipperBelt,  ///< the running surface of a flipper (its whole length and both arcs)
  kHull,         ///< the chassis: the body hull, or the side face of a body track
  kSensor,       ///< a link listed in robot.yaml sensor_links
  kFlipperSide,  ///< the side face (side plate) of a flipper
};

/// "main_belt", "flipper_belt", "hull", "sensor", "flipper_side".
constexpr const char* to_string(RobotPart part) {
  switch (part) {
    case RobotPart::kMainBelt:
      return "main_belt";
    case RobotPart::kFlipperBelt:
      return "flipper_belt";
    case RobotPart::kHull:
      return "hull";
    case RobotPart::kSensor:
      return "sensor";
    case RobotPart::kFlipperSide:
      return "flipper_side";
  }
  return "?";
}

}  // namespace crawlbench::core
