#pragma once
/// The physics plausibility audit: the mechanical energy of the simulated bodies may only grow
/// by the work the actuators do. Fed once per step with the total energy and the actuators'
/// cumulative work, it finds injections: gains beyond that work within a short window. A
/// correct rigid-body model only loses energy to friction, impacts and damping, so an
/// injection above the tolerance is a defect of the simulation (a solver that did not converge,
/// a contact pushing bodies apart), never a property of the controller.
///
/// The residual R = E - W (energy minus cumulative actuator work) never rises in a physical
/// world; the injection at time t is R(t) - min R over [t - window, t].

#include <deque>
#include <string>
#include <vector>

namespace crawlbench::sim {

/// Settings of the audit (PhysicsConfig's energy_* keys).
struct EnergyAuditParams {
  double window_s = 0.1;  ///< length of the window an injection is measured over, s, > 0
  /// Largest allowed injection, J, > 0. See PhysicsConfig::energy_tolerance_J for why.
  double tolerance_J = 10.0;
};

/// The energy of one body, J (kinetic: translational + rotational; potential: gravity).
struct BodyEnergy {
  double kinetic_J = 0.0;
  double potential_J = 0.0;
  double total() const { return kinetic_J + potential_J; }
};

/// One injection above the tolerance: from when R first rose above its window minimum by more
/// than the tolerance until it came back within it.
struct EnergyInjection {
  double start_s = 0.0;      ///< the first step above the tolerance
  double peak_s = 0.0;       ///< the step of the largest injection
  double injection_J = 0.0;  ///< the largest injection in the episode
  double reference_s = 0.0;  ///< the window's minimum at the peak (where the gain began)
  std::vector<int> bodies;   ///< body indices, largest energy gain (reference -> peak) first
};

class EnergyAudit {
 public:
  explicit EnergyAudit(EnergyAuditParams params = {});

  /// One step: time, every body's energy (the same bodies in the same order every step), and
  /// the actuators' work since the start, J.
  void add(double time_s, const std::vector<BodyEnergy>& bodies, double actuator_work_J);

  /// Largest injection seen (0 if energy never rose beyond the actuators' work), J.
  double largest_injection_J() const { return largest_J_; }
  /// Time of the largest injection, s (0 before any).
  double largest_injection_time_s() const { return largest_time_s_; }
  /// Episodes above the tolerance, in order (the last may still be going on).
  const std::vector<EnergyInjection>& injections() const { return injections_; }
  /// Total mechanical energy at the last step, J.
  double energy_J() const { return energy_J_; }
  /// Cumulative actuator work at the last step, J.
  double actuator_work_J() const { return work_J_; }
  const EnergyAuditParams& params() const { return params_; }

 private:
  struct Sample {
    double time_s;
    double residual_J;
    std::vector<BodyEnergy> bodies;
  };
  EnergyAuditParams params_;
  std::deque<Sample> window_;  // increasing residual from front to back (a monotone queue)
  double largest_J_ = 0.0;
  double largest_time_s_ = 0.0;
  double energy_J_ = 0.0;
  double work_J_ = 0.0;
  std::vector<std::vector<BodyEnergy>> pool_;  // body vectors of dropped samples, for reuse
  bool open_ = false;                          // injections_.back() is still going on
  std::vector<EnergyInjection> injections_;
};

}  // namespace crawlbench::sim
