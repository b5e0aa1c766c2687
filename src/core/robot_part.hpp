#pragma once
/// Which part of the robot a contact touches and what of the terrain it touches there: the labels
/// the simulator puts on every contact and the metrics count collisions by; and the names of the
/// four flippers. One vocabulary for every layer.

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

/// What of the terrain a contact touches.
enum class TerrainFeature {
  kFace,        ///< a face of the terrain mesh, away from its creases (ground, a tread, a slope)
  kEdge,        ///< within kEdgeReach_m of a convex crease of the mesh (a step's edge, a nosing)
  kPiece,       ///< a static rubble piece (a convex solid of the terrain)
  kLoosePiece,  ///< a loose piece of debris
};

/// How near a crease a contact point counts as on the edge, m: about the reach of a belt's
/// chamfer, so a track or flipper lying over an edge counts, one lying on a tread does not.
inline constexpr double kEdgeReach_m = 0.015;

/// "face", "edge", "piece", "loose_piece".
constexpr const char* to_string(TerrainFeature feature) {
  switch (feature) {
    case TerrainFeature::kFace:
      return "face";
    case TerrainFeature::kEdge:
      return "edge";
    case TerrainFeature::kPiece:
      return "piece";
    case TerrainFeature::kLoosePiece:
      return "loose_piece";
  }
  return "?";
}

}  // namespace crawlbench::core
