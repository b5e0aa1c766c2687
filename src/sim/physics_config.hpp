#pragma once
/// Physics settings of a world: time step, gravity, solver, contact and friction parameters,
/// and the limits beyond which a world counts as diverged.

#include "core/config_reader.hpp"

namespace crawlbench::sim {

/// In what order each sweep of the sequential-impulse solver visits the contact rows.
enum class SolverRowOrder {
  kNormalsFirst,  ///< "normals_first": every contact's normal row, then every friction row
  kInterleaved,   ///< "interleaved": each contact's friction rows right after its normal row
};

/// How contacts resist penetration and how belts grip.
enum class ContactModel {
  /// "rigid": penetration is undone by split impulse and a gripping belt row is a velocity
  /// constraint. The model of every record before 2026-12-25. The crawler's support of ~50
  /// points is then statically indeterminate, and the solver's row order and iterations pick
  /// its solution: a skid turn's yaw did not converge with either (src/sim/README.md).
  kRigid,
  /// "compliant" (the default): every contact point is a spring and damper along its normal
  /// (Bullet's implicit contact stiffness; split impulse off, so that k x depth carries the
  /// load), and a gripping belt point slips at its force over belt_slip_damping_N_s_per_m
  /// (CompliantFrictionSolver). The support then has one solution, which the solver converges
  /// to with iterations and the rate (src/sim/README.md, "A compliant contact model").
  kCompliant,
};

struct PhysicsConfig {
  /// Physics time step, s, in (0, 0.02]. 1/500 s, chosen by the convergence study
  /// (tests/sim/convergence_study_test.cpp, label slow), which holds there with either contact
  /// model: poses within 1 cm and 0.01 rad, climb times within 0.1 s, the step verdicts the
  /// same. With compliant contacts the mean yaw of a spin in place is 0.5143, 0.5126, 0.5123,
  /// 0.5119, 0.5121 and 0.5125 rad from 1/200 to 1/4000 s (128 starts), so the rate no longer
  /// moves it (rigid: 0.5208 to 0.5379, with no trend).
  double dt_s = 1.0 / 500.0;
  double gravity_mps2 = 9.81;  ///< magnitude along -z of W, m/s^2, in [0, 50]
  /// Sequential-impulse iterations, in [1, 1000]. Compliant: the skid turn's mean yaw is
  /// 0.5110, 0.5123 and 0.5124 rad at 25, 50 and 100 (128 starts; 1/200 s needs more than 25),
  /// but held belts' creep on a 20 deg slope, a quasi-static slip the Gauss-Seidel sweeps
  /// resolve last, is 0.472, 0.568, 0.605, 0.615 and 0.603 mm/s at 25, 30, 35, 50 and 200
  /// (model 0.584): 25 fail World.CompliantBeltsCreepOnASlopeAtTheirSlipDamping
  /// (src/sim/README.md). Rigid: the yaw kept rising with them (0.522, 0.539, 0.557).
  int solver_iterations = 50;
  /// The row order of each solver sweep. With compliant contacts it does not matter (spin yaw
  /// 0.5123 against 0.5126 rad at 50 iterations). With rigid ones the order decides the
  /// indeterminate support's solution: normals_first does not converge with iterations (spin
  /// yaw 0.520-0.583 rad over 25-200), interleaved does (0.543-0.548 over 25-100), to a value
  /// of its own; the LiDAR stairs' stalls were 3 of 200 with the one and 16 with the other
  /// (src/sim/README.md).
  SolverRowOrder solver_row_order = SolverRowOrder::kNormalsFirst;
  ContactModel contact_model = ContactModel::kCompliant;
  /// compliant: each contact point's normal stiffness, N/m, in (0, 1e8]. The crawler (461 N)
  /// rests on about 40 points of its tracks and flippers, so 1e5 lets it sink about 0.1 mm.
  double contact_stiffness_N_per_m = 1e5;
  /// compliant: each contact point's normal damping, N s/m, in [0, 1e6].
  double contact_damping_N_s_per_m = 1000.0;
  /// compliant: a gripping belt point's force along the belt per m/s of slip (belt surface
  /// against ground), below the Coulomb limit, N s/m, in (0, 1e7]. With the belts held on a
  /// 20 deg slope the crawler creeps at m g sin 20 deg / (points x this): 0.6 mm/s on 54 points.
  /// Much softer grips slip near slip_threshold_mps under traction, where the belt model
  /// switches between grip and slide.
  double belt_slip_damping_N_s_per_m = 5000.0;
  double erp = 0.2;  ///< contact error reduction, in [0, 1]
  /// Position correction without adding energy. rigid only: a compliant contact's spring
  /// does the correction (Bullet's stiffness under split impulse carried 1.3 times the weight).
  bool split_impulse = true;
  /// Contacts penetrating deeper than this are pushed out by split impulse (positions only);
  /// shallower ones by Baumgarte (a velocity of erp * depth / dt, which adds kinetic energy:
  /// 2 m/s for 1 cm at 1 ms). Bullet's default is 0.04 m; 0 puts every penetrating contact on
  /// split impulse, which the energy audit showed is needed (issue 17). m, in [0, 0.1].
  double split_impulse_threshold_m = 0.0;
  double belt_friction = 0.8;         ///< Coulomb mu of belt-terrain contacts, in [0, 5]
  double hull_friction = 0.5;         ///< mu of chassis, side-plate and sensor contacts, [0, 5]
  double restitution = 0.0;           ///< of every robot contact, in [0, 1]
  double collision_margin_m = 0.002;  ///< convex hull margin, m, in (0, 0.05]
  /// A belt contact whose slip (belt-surface velocity minus ground velocity) exceeds this uses
  /// friction aligned with the slip (round Coulomb cone); below it the belt grips. m/s, (0, 1].
  double slip_threshold_mps = 0.005;
  /// While a belt slides, the friction row across the slip is scaled by this (so the box cone
  /// of Bullet's two rows approximates a round one), in [0, 1].
  double cross_slip_friction_scale = 0.2;
  /// false: plain Bullet friction at every contact (no belt drive, no internal-edge fix): the
  /// "bare Bullet" baseline of the benchmark, and for debugging. Not for trials.
  bool belt_model = true;
  double loose_piece_friction = 0.8;  ///< mu of loose debris with terrain, in [0, 5]
  // The energy audit (sim/energy_audit.hpp): robot and debris energy may only grow by the
  // actuators' work. An injection is a gain beyond it within energy_window_s.
  double energy_window_s = 0.1;  ///< s, in (0, 10]
  /// Largest injection that is not a defect, J, > 0. 10 J is the energy to lift the 47 kg
  /// crawler by 2.2 cm. Measured in physical motion: 0.00-0.01 J in the audit's tests (drops,
  /// driving, a ramp climb, a flipper lift), 0.1-1 J in the paper suites, up to 7.4 J on rubble
  /// with loose debris (split-impulse position corrections where flippers press into pieces);
  /// the launches it exists to catch measure 100-800 J (tests/sim/energy_audit_test.cpp,
  /// issue 17).
  double energy_tolerance_J = 10.0;
  // Divergence: any of these ends the world with sim::DivergenceError.
  double max_linear_speed_mps = 20.0;      ///< any robot body, m/s, > 0
  double max_angular_speed_radps = 100.0;  ///< any robot body, rad/s, > 0
  double below_terrain_m = 0.5;            ///< robot origin below the lowest terrain vertex, m, > 0
};

/// Reads a `physics:` block. Problems go to the document's diagnostics.
PhysicsConfig read_physics_config(const core::ConfigNode& node);

}  // namespace crawlbench::sim
