#include "control/kanazawa_params.hpp"

namespace crawlbench::control {
namespace {

using core::ConfigNode;
using core::Range;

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
  params.grid_map = perception::read_grid_map_params(node.child("grid_map"));
  params.pose_control = read_pose_control(node.child("pose_control"));
  return params;
}

}  // namespace crawlbench::control
