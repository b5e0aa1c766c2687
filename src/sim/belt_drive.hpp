#pragma once
/// The belt model's bookkeeping on Bullet's contact points: the belt points of one step (their
/// rows, set before the solve by World), the drive force limit of each side, and the work the
/// drive did. The rows themselves are belt_contact.hpp's. Inside sim only.

#include <btBulletDynamicsCommon.h>

#include <vector>

#include "sim/belt_contact.hpp"

namespace crawlbench::sim {

/// A belt contact point of the current step, kept to sum the belt drive's work after the solve.
struct BeltPoint {
  btManifoldPoint* point = nullptr;
  BeltRows rows;
  double speed_mps = 0.0;
  double sign = 1.0;  // +1: the robot is the manifold's body 0
  int side = 0;       // the belt side (0 left, 1 right) whose drive moves it
};

/// A side's drive pushes its belts with at most RobotConfig::belt_force_limit_N. The solver bounds
/// each belt row by mu N of its own point only, so a belt squeezed between two pieces (a squeeze
/// rigid contacts leave undetermined, and warm starting keeps) could drive with any force. The
/// rows along the belt of a side whose friction capacity, from last step's normal impulses,
/// exceeds the limit are shortened by limit / capacity: a row of length s applies s times its
/// impulse, so the side's drive force stays within the limit (the cross rows are passive friction
/// and keep mu N).
/// `limit_Ns`: belt_force_limit_N × dt, the most one side's drive may push in a step;
/// `belt_friction`: the belts' μ.
void limit_belt_drive_force(std::vector<BeltPoint>& belt_points, double limit_Ns,
                            double belt_friction);

/// Adds to `work_J` the work the belt drive did on the robot in the step just solved, J: at
/// every belt point, in order, the friction impulse the solver applied times the belt's speed
/// along it (belt_drive_power). Added point by point to the running sum, as the energy audit
/// has always summed it.
void add_belt_drive_work(const std::vector<BeltPoint>& belt_points, double& work_J);

}  // namespace crawlbench::sim
