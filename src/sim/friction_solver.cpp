#include "sim/friction_solver.hpp"

namespace crawlbench::sim {

void make_friction_row_compliant(btSolverConstraint& row, double slip_per_impulse_s_per_kg) {
  if (!(row.m_jacDiagABInv > 0) || !(slip_per_impulse_s_per_kg > 0)) return;
  // Bullet set m_jacDiagABInv = 1 / m_row^-1 (relaxation 1) and m_rhs = m_jacDiagABInv x the
  // velocity error. c is in the row's own units, so a row of direction s t has a damping of
  // s^2 b along t.
  const double c = slip_per_impulse_s_per_kg;
  const double regularized = 1.0 / (1.0 / row.m_jacDiagABInv + c);
  row.m_rhs *= regularized / row.m_jacDiagABInv;
  row.m_jacDiagABInv = regularized;
  row.m_cfm = c * regularized;
}

void CompliantFrictionSolver::convertContacts(btPersistentManifold** manifolds, int count,
                                              const btContactSolverInfo& info) {
  btSequentialImpulseConstraintSolver::convertContacts(manifolds, count, info);
  const int rows = (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) ? 2 : 1;
  for (int i = 0; i < m_tmpSolverContactConstraintPool.size(); ++i) {
    const btSolverConstraint& contact = m_tmpSolverContactConstraintPool[i];
    const auto* point = static_cast<const btManifoldPoint*>(contact.m_originalContactPoint);
    if (point == nullptr || !(point->m_frictionCFM > 0)) continue;
    for (int k = 0; k < rows; ++k) {
      make_friction_row_compliant(
          m_tmpSolverContactFrictionConstraintPool[contact.m_frictionIndex + k],
          point->m_frictionCFM);
    }
  }
}

}  // namespace crawlbench::sim
