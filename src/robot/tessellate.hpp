#pragma once
/// Triangulated surfaces of collision primitives (for ray casting and pictures).

#include "robot/robot_model.hpp"

namespace crawlbench::robot {

/// Fills shape.vertices_L / shape.triangles from its primitive (box, cylinder with 32 sides,
/// sphere with 16 x 8 facets), placed by shape.X_LS. Outward, counter-clockwise triangles.
void tessellate(CollisionShape& shape);

}  // namespace crawlbench::robot
