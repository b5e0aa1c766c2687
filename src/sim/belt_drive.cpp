#include "sim/belt_drive.hpp"

#include <array>

#include "sim/bullet_convert.hpp"

namespace crawlbench::sim {

void limit_belt_drive_force(std::vector<BeltPoint>& belt_points, double limit_Ns,
                            double belt_friction) {
  std::array<double, 2> normal_impulse = {0, 0};
  for (const BeltPoint& b : belt_points) normal_impulse[b.side] += b.point->m_appliedImpulse;
  std::array<double, 2> scale = {1, 1};
  for (int side = 0; side < 2; ++side) {
    const double capacity_Ns = belt_friction * normal_impulse[side];
    if (capacity_Ns > limit_Ns) scale[side] = limit_Ns / capacity_Ns;
  }
  for (const BeltPoint& b : belt_points) {
    const double s = scale[b.side];
    if (s >= 1.0) continue;
    btManifoldPoint& cp = *b.point;
    cp.m_lateralFrictionDir1 *= s;
    cp.m_contactMotion1 *= s;
  }
}

void add_belt_drive_work(const std::vector<BeltPoint>& belt_points, double& work_J) {
  for (const BeltPoint& b : belt_points) {
    const btManifoldPoint& cp = *b.point;
    const btVector3 impulse_on_robot =
        b.sign * (cp.m_appliedImpulseLateral1 * cp.m_lateralFrictionDir1 +
                  cp.m_appliedImpulseLateral2 * cp.m_lateralFrictionDir2);
    work_J += belt_drive_power(b.rows, b.speed_mps, to_eigen(impulse_on_robot));
  }
}

}  // namespace crawlbench::sim
