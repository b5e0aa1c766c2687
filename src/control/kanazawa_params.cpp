#include "control/kanazawa_params.hpp"

namespace crawlbench::control {
namespace {

using core::ConfigNode;
using core::Range;

void check_odd(const ConfigNode& node, std::string_view key, int value) {
  if (node.has(key) && value % 2 == 0) {
    node.error_at(key, "expected an odd number of cells (a kernel has a centre), found " +
                           std::to_string(value));
  }
}

Kinematics read_kinematics(const ConfigNode& node) {
  Kinematics k;
  node.read("body_length_m", k.body_length_m, Range::positive());
  node.read("body_width_m", k.body_width_m, Range::positive());
  node.read("flipper_length_m", k.flipper_length_m, Range::positive());
  node.read("flipper_width_m", k.flipper_width_m, Range::positive());
  node.read("pulley_radius_m", k.pulley_radius_m, Range::positive());
  if (k.pulley_radius_m >= k.flipper_length_m) {
    node.error("pulley_radius_m (" + std::to_string(k.pulley_radius_m) +
               ") must be smaller than flipper_length_m (" + std::to_string(k.flipper_length_m) +
               ")");
  }
  return k;
}

GridMapParams read_grid_map(const ConfigNode& node) {
  GridMapParams g;
  node.read("half_length_x_m", g.half_length_x_m, Range::positive());
  node.read("half_width_y_m", g.half_width_y_m, Range::positive());
  node.read("resolution_m", g.resolution_m, Range::left_open(0.0, 1.0));
  node.read("crop_radius_m", g.crop_radius_m, Range::positive());
  node.read("gauss_k2", g.gauss_k2, Range::at_least(1));
  node.read("gauss_sigma1_cells", g.gauss_sigma1_cells, Range::positive());
  node.read("gauss_sigma2_cells", g.gauss_sigma2_cells, Range::positive());
  node.read("mask_threshold_m", g.mask_threshold_m, Range::non_negative());
  node.read("dilation_kx", g.dilation_kx, Range::at_least(1));
  node.read("dilation_ky", g.dilation_ky, Range::at_least(1));
  node.read("reference_kx", g.reference_kx, Range::at_least(1));
  node.read("reference_ky", g.reference_ky, Range::at_least(1));
  node.read("reference_sigma_cells", g.reference_sigma_cells, Range::positive());
  node.read("traverse_threshold_m", g.traverse_threshold_m, Range::non_negative());
  check_odd(node, "gauss_k2", g.gauss_k2);
  check_odd(node, "dilation_kx", g.dilation_kx);
  check_odd(node, "dilation_ky", g.dilation_ky);
  check_odd(node, "reference_kx", g.reference_kx);
  check_odd(node, "reference_ky", g.reference_ky);
  return g;
}

PoseControlParams read_pose_control(const ConfigNode& node) {
  PoseControlParams p;
  node.read("k_z_pitch", p.k_z_pitch, Range::non_negative());
  node.read("k_z_roll", p.k_z_roll, Range::non_negative());
  node.read("lookahead_s", p.lookahead_s, Range::non_negative());
  node.read("alpha_pitch", p.alpha_pitch, Range::closed(0.0, 1.0));
  node.read("alpha_roll", p.alpha_roll, Range::closed(0.0, 1.0));
  node.read("control_rate_hz", p.control_rate_hz, Range::left_open(0.0, 1000.0));
  node.read_degrees("joint_limit_deg", p.joint_limit_rad, Range{0.0, 180.0, true, true});
  node.read_degrees("search_angle_step_deg", p.search_angle_step_rad, Range::left_open(0.0, 45.0));
  node.read("search_length_step_m", p.search_length_step_m, Range::positive());
  return p;
}

}  // namespace

KanazawaParams read_kanazawa_params(const ConfigNode& node) {
  KanazawaParams params;
  node.allow("kind");
  node.allow("type");
  params.kinematics = read_kinematics(node.child("kinematics"));
  params.grid_map = read_grid_map(node.child("grid_map"));
  params.pose_control = read_pose_control(node.child("pose_control"));
  return params;
}

}  // namespace crawlbench::control
