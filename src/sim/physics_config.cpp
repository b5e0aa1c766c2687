#include "sim/physics_config.hpp"

#include <string>
#include <vector>

namespace crawlbench::sim {

PhysicsConfig read_physics_config(const core::ConfigNode& node) {
  using core::Range;
  PhysicsConfig c;
  node.read("dt_s", c.dt_s, Range::left_open(0.0, 0.02));
  node.read("gravity_mps2", c.gravity_mps2, Range::closed(0.0, 50.0));
  node.read("solver_iterations", c.solver_iterations, Range::closed(1, 1000));
  static const std::vector<std::string> kOrders = {"normals_first", "interleaved"};
  std::string order =
      c.solver_row_order == SolverRowOrder::kInterleaved ? "interleaved" : "normals_first";
  node.read_choice("solver_row_order", order, kOrders);
  c.solver_row_order =
      order == "interleaved" ? SolverRowOrder::kInterleaved : SolverRowOrder::kNormalsFirst;
  static const std::vector<std::string> kModels = {"rigid", "compliant"};
  std::string model = c.contact_model == ContactModel::kCompliant ? "compliant" : "rigid";
  node.read_choice("contact_model", model, kModels);
  c.contact_model = model == "compliant" ? ContactModel::kCompliant : ContactModel::kRigid;
  const bool compliant = c.contact_model == ContactModel::kCompliant;
  for (const char* key :
       {"contact_stiffness_N_per_m", "contact_damping_N_s_per_m", "belt_slip_damping_N_s_per_m"}) {
    if (!compliant && node.has(key)) {
      node.error_at(key, std::string(key) + " applies to contact_model: compliant only");
    }
  }
  node.read("contact_stiffness_N_per_m", c.contact_stiffness_N_per_m, Range::left_open(0.0, 1e8));
  node.read("contact_damping_N_s_per_m", c.contact_damping_N_s_per_m, Range::closed(0.0, 1e6));
  node.read("belt_slip_damping_N_s_per_m", c.belt_slip_damping_N_s_per_m,
            Range::left_open(0.0, 1e7));
  node.read("erp", c.erp, Range::closed(0.0, 1.0));
  node.read("split_impulse", c.split_impulse);
  if (compliant && node.has("split_impulse") && c.split_impulse) {
    node.error_at("split_impulse",
                  "split_impulse: true does not go with contact_model: compliant (the contact "
                  "springs correct penetration)");
  }
  if (compliant) c.split_impulse = false;
  node.read("split_impulse_threshold_m", c.split_impulse_threshold_m, Range::closed(0.0, 0.1));
  node.read("belt_friction", c.belt_friction, Range::closed(0.0, 5.0));
  node.read("hull_friction", c.hull_friction, Range::closed(0.0, 5.0));
  node.read("restitution", c.restitution, Range::closed(0.0, 1.0));
  node.read("collision_margin_m", c.collision_margin_m, Range::left_open(0.0, 0.05));
  node.read("slip_threshold_mps", c.slip_threshold_mps, Range::left_open(0.0, 1.0));
  node.read("cross_slip_friction_scale", c.cross_slip_friction_scale, Range::closed(0.0, 1.0));
  node.read("belt_model", c.belt_model);
  node.read("loose_piece_friction", c.loose_piece_friction, Range::closed(0.0, 5.0));
  node.read("energy_window_s", c.energy_window_s, Range::left_open(0.0, 10.0));
  node.read("energy_tolerance_J", c.energy_tolerance_J, Range::positive());
  node.read("max_linear_speed_mps", c.max_linear_speed_mps, Range::positive());
  node.read("max_angular_speed_radps", c.max_angular_speed_radps, Range::positive());
  node.read("below_terrain_m", c.below_terrain_m, Range::positive());
  return c;
}

}  // namespace crawlbench::sim
