// The energy audit: unit tests on hand-made energy series, then the audit on real physics in
// cases whose answer is known (a drop loses energy, a climb gains at most the actuators' work)
// and on a deliberately broken contact it must catch.
#include "sim/energy_audit.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "sim_fixture.hpp"

namespace crawlbench::sim {
namespace {

using testing::crawler;
using testing::start_pose;

constexpr double kDt = 0.001;

// The crawler's potential energy for a rise of dz, J.
double crawler_weight_drop(double dz) { return crawler().total_mass_kg() * 9.81 * dz; }

// Feeds n steps of per-body energies given by f(step) -> (energies, cumulative work).
template <class F>
EnergyAudit feed(int n, F f, EnergyAuditParams params = {}) {
  EnergyAudit audit(params);
  for (int k = 1; k <= n; ++k) {
    auto [bodies, work] = f(k);
    audit.add(k * kDt, bodies, work);
  }
  return audit;
}

TEST(EnergyAudit, ConstantOrFallingEnergyInjectsNothing) {
  const auto constant = feed(1000, [](int) {
    return std::pair{std::vector<BodyEnergy>{{5.0, 100.0}}, 0.0};
  });
  EXPECT_DOUBLE_EQ(constant.largest_injection_J(), 0.0);
  EXPECT_TRUE(constant.injections().empty());
  const auto falling = feed(1000, [](int k) {
    return std::pair{std::vector<BodyEnergy>{{0.0, 100.0 - 0.05 * k}}, 0.0};
  });
  EXPECT_DOUBLE_EQ(falling.largest_injection_J(), 0.0);
}

TEST(EnergyAudit, AGainPaidForByTheActuatorsIsNoInjection) {
  // Potential energy rises 50 J/s while the actuators do 50 J/s of work.
  const auto audit = feed(2000, [](int k) {
    return std::pair{std::vector<BodyEnergy>{{1.0, 0.05 * k}}, 0.05 * k};
  });
  EXPECT_NEAR(audit.largest_injection_J(), 0.0, 1e-9);
  EXPECT_TRUE(audit.injections().empty());
}

TEST(EnergyAudit, ALaunchIsFoundWithItsTimeSizeAndBody) {
  // Two bodies; body 1 gains 30 J of kinetic energy over 20 ms at t = 0.5 s, unpaid.
  const auto audit = feed(1000, [](int k) {
    const double gain = std::clamp((k - 500) / 20.0, 0.0, 1.0) * 30.0;
    return std::pair{std::vector<BodyEnergy>{{0.0, 10.0}, {gain, 5.0}}, 0.0};
  });
  EXPECT_NEAR(audit.largest_injection_J(), 30.0, 1e-9);
  ASSERT_EQ(audit.injections().size(), 1u);
  const EnergyInjection& e = audit.injections()[0];
  EXPECT_NEAR(e.injection_J, 30.0, 1e-9);
  EXPECT_NEAR(e.start_s, 0.500 + 0.020 * 10.0 / 30.0, 2 * kDt);  // crosses 10 J a third in
  EXPECT_NEAR(e.peak_s, 0.520, 1e-9);
  EXPECT_NEAR(e.reference_s, 0.500, 1e-9);
  ASSERT_EQ(e.bodies.size(), 1u);
  EXPECT_EQ(e.bodies[0], 1);
}

TEST(EnergyAudit, ASlowDriftIsNotALaunchButTwoLaunchesAreTwo) {
  // 5 J/s of unpaid drift: 0.5 J per 0.1 s window, far below the tolerance.
  const auto drift = feed(10000, [](int k) {
    return std::pair{std::vector<BodyEnergy>{{0.0, 0.005 * k}}, 0.0};
  });
  EXPECT_NEAR(drift.largest_injection_J(), 0.5, 0.01);
  EXPECT_TRUE(drift.injections().empty());
  // Two 20 J jumps 1 s apart, each dissipated again within 0.3 s.
  const auto two = feed(3000, [](int k) {
    const double t = k * kDt;
    const auto bump = [t](double t0) {
      return t >= t0 && t < t0 + 0.3 ? 20.0 * (1.0 - (t - t0) / 0.3) : 0.0;
    };
    return std::pair{std::vector<BodyEnergy>{{bump(0.5) + bump(1.5), 0.0}}, 0.0};
  });
  ASSERT_EQ(two.injections().size(), 2u);
  EXPECT_NEAR(two.injections()[0].peak_s, 0.5, 1e-9);
  EXPECT_NEAR(two.injections()[1].peak_s, 1.5, 1e-9);
}

// ---- The audit on real physics (sim::World with the crawler).

struct AuditRun {
  double largest_J = 0;
  int events = 0;
  double energy_change_J = 0;  // end minus the start of the call
  double work_J = 0;           // actuators' work during the call
};

// Steps `world` for `seconds` and reports what its audit saw.
AuditRun audit_run(World& world, double seconds, const char* what) {
  const double e0 = world.energy_audit().energy_J();
  const double w0 = world.energy_audit().actuator_work_J();
  world.advance(seconds);
  AuditRun r;
  r.largest_J = world.energy_audit().largest_injection_J();
  r.events = static_cast<int>(world.energy_audit().injections().size());
  r.energy_change_J = world.energy_audit().energy_J() - e0;
  r.work_J = world.energy_audit().actuator_work_J() - w0;
  std::printf(
      "%s: largest injection %.3f J at %.3f s, events %d, energy change %.2f J, "
      "actuator work %.2f J\n",
      what, r.largest_J, world.energy_audit().largest_injection_time_s(), r.events,
      r.energy_change_J, r.work_J);
  return r;
}

// A box of half-size h as a closed convex solid of a terrain mesh, centred at c.
void add_solid_box(terrain::TerrainMesh& m, const core::Vec3& c, const core::Vec3& h) {
  const auto first = static_cast<uint32_t>(m.triangles.size());
  const auto corner = [&](int i) {
    return core::Vec3(c.x() + ((i & 1) ? h.x() : -h.x()), c.y() + ((i & 2) ? h.y() : -h.y()),
                      c.z() + ((i & 4) ? h.z() : -h.z()));
  };
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces)
    testing::add_quad(m, corner(f[0]), corner(f[1]), corner(f[2]), corner(f[3]));
  m.convex_solids.push_back({first, static_cast<uint32_t>(m.triangles.size()) - first});
}

terrain::LoosePiece loose_box(const core::Vec3& c, double h, double mass) {
  terrain::LoosePiece box;
  for (int i = 0; i < 8; ++i) {
    box.vertices_P.emplace_back((i & 1) ? h : -h, (i & 2) ? h : -h, (i & 4) ? h : -h);
  }
  box.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                   {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  box.X_WP = core::make_pose(c, 0, 0, 0);
  box.mass_kg = mass;
  return box;
}

// Rubble of static convex boxes and loose cubes under a robot dropped on it from 0.3 m.
terrain::TerrainMesh drop_rubble() {
  terrain::TerrainMesh m = testing::flat();
  add_solid_box(m, {0.15, 0.1, 0.03}, {0.08, 0.06, 0.03});
  add_solid_box(m, {-0.2, -0.15, 0.04}, {0.05, 0.1, 0.04});
  add_solid_box(m, {0.3, -0.2, 0.02}, {0.1, 0.1, 0.02});
  m.loose_pieces.push_back(loose_box({-0.05, 0.2, 0.04 + 0.001}, 0.04, 1.0));
  m.loose_pieces.push_back(loose_box({0.35, 0.22, 0.03 + 0.001}, 0.03, 0.5));
  return m;
}

TEST(EnergyAuditPhysics, ADropOnlyLosesEnergy) {
  PhysicsConfig config;
  World flat(crawler(), testing::flat(), config, start_pose(0, 0, 0, 0.3));
  const AuditRun on_flat = audit_run(flat, 2.0, "drop 0.3 m on flat ground");
  EXPECT_LT(on_flat.energy_change_J, -0.9 * crawler_weight_drop(0.3));
  EXPECT_EQ(on_flat.events, 0);
  World rubble(crawler(), drop_rubble(), config, start_pose(0, 0, 0, 0.3));
  const AuditRun on_rubble = audit_run(rubble, 2.0, "drop 0.3 m on rubble (static + loose)");
  EXPECT_LT(on_rubble.energy_change_J, 0.0);
  EXPECT_EQ(on_rubble.events, 0);
}

TEST(EnergyAuditPhysics, FlatDrivingIsSteady) {
  PhysicsConfig config;
  World world(crawler(), testing::flat(), config, start_pose());
  world.advance(0.5);
  world.set_velocity_command(0.3, 0.0);
  const AuditRun r = audit_run(world, 5.0, "drive 5 s at 0.3 m/s on flat ground");
  EXPECT_EQ(r.events, 0);
  EXPECT_GT(r.work_J, 0.0);                                // the belts work against friction losses
  EXPECT_NEAR(r.energy_change_J, 0.5 * 47.0 * 0.09, 1.5);  // kinetic energy at 0.3 m/s
}

TEST(EnergyAuditPhysics, ARampClimbGainsAtMostTheBeltWork) {
  PhysicsConfig config;
  World world(crawler(), testing::ramp(core::deg_to_rad(20.0), 0.6, 0.6), config, start_pose());
  world.advance(0.5);
  world.set_velocity_command(0.3, 0.0);
  const AuditRun r = audit_run(world, 8.0, "climb a 20 deg ramp by 0.6 m");
  EXPECT_GT(world.X_WR().translation().z(), 0.55);  // it climbed
  EXPECT_EQ(r.events, 0);
  EXPECT_GT(r.energy_change_J, 0.9 * crawler_weight_drop(0.6));
  EXPECT_LE(r.energy_change_J, r.work_J + 1.0);
}

TEST(EnergyAuditPhysics, AFlipperLiftGainsAtMostTheJointWork) {
  PhysicsConfig config;
  World world(crawler(), testing::flat(), config, start_pose());
  world.advance(0.3);
  world.set_flipper_targets({-0.5, -0.5, -0.5, -0.5});
  const AuditRun r = audit_run(world, 2.0, "all four flippers lift the body");
  EXPECT_GT(world.X_WR().translation().z(), testing::kRestHeight + 0.1);
  EXPECT_EQ(r.events, 0);
  // The body and tracks rise by l_f sin(0.5); the flippers' centres of mass by less.
  double body_mass = 0.0;
  for (const auto& link : crawler().links) {
    if (link.name.rfind("flipper", 0) != 0) body_mass += link.mass_kg;
  }
  EXPECT_GT(r.energy_change_J, 0.9 * body_mass * 9.81 * 0.29 * std::sin(0.5));
  EXPECT_LE(r.energy_change_J, r.work_J + 1.0);
}

TEST(EnergyAuditPhysics, CatchesABrokenContact) {
  // Started 3 cm inside the ground with Baumgarte correction for every penetration (split
  // impulse off): the solver pushes the robot out at erp * depth / dt = 6 m/s. A launch.
  PhysicsConfig config;
  config.contact_model = ContactModel::kRigid;
  config.split_impulse = false;
  World world(crawler(), testing::flat(), config, start_pose(0, 0, 0, -0.03));
  const AuditRun r = audit_run(world, 1.0, "robot started 3 cm inside the ground, Baumgarte");
  EXPECT_GE(r.events, 1);
  EXPECT_GT(r.largest_J, 100.0);
  const std::string text = world.describe(world.energy_audit().injections().front());
  std::printf("%s\n", text.c_str());
  EXPECT_NE(text.find("base_link"), std::string::npos);
  // The same start with rigid contacts and split impulse for every penetration is pushed out
  // without being thrown: it gains the potential energy of the 3 cm the position correction
  // lifts it (unpaid, so the audit sees it), and no kinetic energy.
  PhysicsConfig rigid;
  rigid.contact_model = ContactModel::kRigid;
  World fixed(crawler(), testing::flat(), rigid, start_pose(0, 0, 0, -0.03));
  const AuditRun pushed = audit_run(fixed, 1.0, "the same with split impulse");
  EXPECT_GT(pushed.largest_J, 0.8 * crawler_weight_drop(0.03));
  EXPECT_LT(pushed.largest_J, 1.05 * crawler_weight_drop(0.03));
  EXPECT_LT(fixed.twist().v_W.norm(), 0.01);
}

}  // namespace
}  // namespace crawlbench::sim
