#include "sim/friction_solver.hpp"

#include <gtest/gtest.h>

namespace crawlbench::sim {
namespace {

// A row as Bullet's setupFrictionConstraint leaves it for a direction of length `scale`, an
// inverse mass `inverse_mass` along it and a velocity error `error` (target minus velocity).
btSolverConstraint bullet_row(double scale, double inverse_mass, double error) {
  btSolverConstraint row;
  row.m_contactNormal1 = btVector3(scale, 0, 0);
  row.m_contactNormal2 = btVector3(-scale, 0, 0);
  row.m_jacDiagABInv = 1.0 / inverse_mass;
  row.m_rhs = error * row.m_jacDiagABInv;
  row.m_cfm = 0.0;
  row.m_appliedImpulse = 0.0;
  return row;
}

// Bullet's update of one row whose bodies nothing else moves: delta = rhs - cfm * impulse -
// m_jacDiagABInv * (the row's velocity change so far), the change being impulse * m_row^-1.
double solve_alone(const btSolverConstraint& row, double inverse_mass, int sweeps) {
  double impulse = 0.0;
  for (int k = 0; k < sweeps; ++k) {
    impulse += row.m_rhs - row.m_cfm * impulse - row.m_jacDiagABInv * impulse * inverse_mass;
  }
  return impulse;
}

TEST(CompliantFrictionRow, OneUpdateSolvesARowAlone) {
  // Unit direction, m_row^-1 = 0.05 /kg, 1 cm/s to take up, c = 0.1 m/s per N s.
  btSolverConstraint row = bullet_row(1.0, 0.05, 0.01);
  make_friction_row_compliant(row, 0.1);
  const double impulse = solve_alone(row, 0.05, 1);
  EXPECT_NEAR(impulse, 0.01 / (0.05 + 0.1), 1e-15);
  // What is left of the error is the slip, c x impulse.
  EXPECT_NEAR(0.01 - 0.05 * impulse, 0.1 * impulse, 1e-15);
  EXPECT_NEAR(solve_alone(row, 0.05, 10), impulse, 1e-15) << "a fixed point";
}

TEST(CompliantFrictionRow, BulletsOwnMixingOverRelaxes) {
  // With Bullet's own friction mixing (m_cfm = c x m_row, m_jacDiagABInv unchanged) a row alone
  // is updated as impulse <- rhs - m_cfm x impulse, which settles only for c x m_row < 1: beyond
  // it the impulse swings wider every sweep (the solver's bounds then cap it), which is what
  // made the crawler jitter.
  btSolverConstraint row = bullet_row(1.0, 0.05, 0.01);
  row.m_cfm = 2.5;  // c = 2.5 m_row^-1
  const double a = solve_alone(row, 0.05, 40), b = solve_alone(row, 0.05, 41);
  EXPECT_GT(std::abs(b - a), 1e-3 * std::abs(a));
  btSolverConstraint compliant = bullet_row(1.0, 0.05, 0.01);
  make_friction_row_compliant(compliant, 2.5 * 0.05);
  EXPECT_NEAR(solve_alone(compliant, 0.05, 41), solve_alone(compliant, 0.05, 40), 1e-15);
}

TEST(CompliantFrictionRow, AShortenedRowHasItsDampingShortenedTwice) {
  // A row of direction s t measures s times the velocity along t and applies s times its
  // impulse: along t its slip per impulse is c / s^2, its damping s^2 times the unit row's.
  const double s = 0.4, inverse_mass_unit = 0.05, c = 0.1, error_t = 0.01;
  btSolverConstraint row = bullet_row(s, s * s * inverse_mass_unit, s * error_t);
  make_friction_row_compliant(row, c);
  const double impulse = solve_alone(row, s * s * inverse_mass_unit, 1);
  const double impulse_t = s * impulse;  // along t
  const double slip_t = error_t - inverse_mass_unit * impulse_t;
  EXPECT_NEAR(slip_t, c / (s * s) * impulse_t, 1e-15);
}

TEST(CompliantFrictionRow, LeavesRigidRowsAlone) {
  btSolverConstraint row = bullet_row(1.0, 0.05, 0.01);
  make_friction_row_compliant(row, 0.0);
  EXPECT_DOUBLE_EQ(row.m_jacDiagABInv, 20.0);
  EXPECT_DOUBLE_EQ(row.m_cfm, 0.0);
}

}  // namespace
}  // namespace crawlbench::sim
