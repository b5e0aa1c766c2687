#pragma once
/// Bullet's sequential-impulse solver with compliant friction rows (contact_model: compliant).
///
/// A friction row with constraint-force mixing should settle where its slip is proportional to
/// its impulse, v_target - v = c * impulse, and each Gauss-Seidel update should solve the row
/// for that: delta = (v_target - v - c * impulse) / (m_row^-1 + c). Bullet's contact normals do
/// so, but its friction rows divide by m_row^-1 alone, which over-relaxes the update by a factor
/// 1 + c * m_row: beyond about 1 the sweeps no longer converge, and a crawler standing on a
/// compliant grip of 5000 N s/m per point at 1/500 s jittered at 0.6 mm/s (src/sim/README.md,
/// "A compliant contact model"). This solver rescales the friction rows of every contact point
/// whose m_frictionCFM is positive after Bullet has set them up. Inside sim only.

#include <btBulletDynamicsCommon.h>

namespace crawlbench::sim {

/// Turns a friction row Bullet set up without mixing into the exact Gauss-Seidel row of a
/// compliant one: `slip_per_impulse_s_per_kg` = c > 0 is the row's slip per N s of its impulse
/// (1 / (damping x dt) for a unit direction). A row of direction s t (the belt model shortens
/// the cross rows of a sliding belt point and, at the drive limit, the rows along the belt:
/// belt_contact.hpp, belt_drive.hpp) applies s times its impulse along t and measures s times
/// the velocity along it, so its damping along t is s^2 times: the row's bound and its
/// damping shrink together. (Keeping the damping at b instead made the sliding points' cross
/// rows stiff again, and the skid turn converged no better than rigid: 0.552, 0.529, 0.511 rad
/// at 25, 50, 100 iterations.)
void make_friction_row_compliant(btSolverConstraint& row, double slip_per_impulse_s_per_kg);

/// btSequentialImpulseConstraintSolver whose friction rows are compliant at every contact point
/// with m_frictionCFM > 0: there m_frictionCFM holds the slip per impulse c of
/// make_friction_row_compliant (m/s per N s), not Bullet's own mixing term. Points with 0 are
/// solved as by Bullet.
class CompliantFrictionSolver final : public btSequentialImpulseConstraintSolver {
 protected:
  void convertContacts(btPersistentManifold** manifolds, int count,
                       const btContactSolverInfo& info) override;
};

}  // namespace crawlbench::sim
