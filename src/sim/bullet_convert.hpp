#pragma once
/// Conversions between core's Eigen types and Bullet's, and the tags sim puts on its collision
/// objects (btCollisionObject::getUserIndex2()). Inside sim only: no other layer sees Bullet.

#include <btBulletDynamicsCommon.h>

#include <cmath>

#include "core/frames.hpp"

namespace crawlbench::sim {

inline btVector3 to_bt(const core::Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
inline core::Vec3 to_eigen(const btVector3& v) { return core::Vec3(v.x(), v.y(), v.z()); }

inline btTransform to_bt(const core::Pose& X) {
  const core::Mat3 R = X.linear();
  btMatrix3x3 basis(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                    R(2, 2));
  return btTransform(basis, to_bt(X.translation()));
}

inline core::Pose to_pose(const btTransform& T) {
  core::Pose X = core::Pose::Identity();
  const btMatrix3x3& b = T.getBasis();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = b[r][c];
  }
  X.translation() = to_eigen(T.getOrigin());
  return X;
}

inline bool finite(const btVector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// Tags in btCollisionObject::getUserIndex2().
constexpr int kTagRobot = 1;
constexpr int kTagTerrain = 2;  // the terrain's triangle mesh
constexpr int kTagLoose = 3;
constexpr int kTagSolid = 4;  // a static convex solid of the terrain (a rubble piece)

}  // namespace crawlbench::sim
