#include "control/kanazawa_params.hpp"

#include <string>
#include <vector>

namespace crawlbench::control {
namespace {

using core::ConfigNode;
using core::Range;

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
  node.read("traverse_roll_gain", p.traverse_roll_gain, Range::closed(0.0, 1.0));
  node.read_degrees("search_upper_bound_deg", p.search_upper_bound_rad,
                    Range::left_open(0.0, 90.0));
  node.read("search_min_length_m", p.search_min_length_m, Range::non_negative());
  node.read("contact_tolerance_m", p.contact_tolerance_m, Range::closed(0.0, 0.1));
  node.read("gradient_half_span_m", p.gradient_half_span_m, Range::left_open(0.0, 1.0));
  node.read("smooth_in_traversing", p.smooth_in_traversing);
  node.read("mode_min_dwell_s", p.mode_min_dwell_s, Range::non_negative());
  node.read("mode_hysteresis_m", p.mode_hysteresis_m, Range::non_negative());
  static const std::vector<std::string> kPoses = {"target", "measured"};
  std::string pose = p.flipper_pose == FlipperPose::kTarget ? "target" : "measured";
  node.read_choice("flipper_pose", pose, kPoses);
  p.flipper_pose = pose == "measured" ? FlipperPose::kMeasured : FlipperPose::kTarget;
  return p;
}

}  // namespace

Kinematics read_kinematics(const ConfigNode& node) {
  Kinematics k;
  node.read("body_length_m", k.body_length_m, Range::positive());
  node.read("body_width_m", k.body_width_m, Range::positive());
  node.read("flipper_length_m", k.flipper_length_m, Range::positive());
  node.read("flipper_width_m", k.flipper_width_m, Range::positive());
  node.read("pulley_radius_m", k.pulley_radius_m, Range::positive());
  std::vector<double> centre = {k.joint_centre_R.x(), k.joint_centre_R.y(), k.joint_centre_R.z()};
  node.read("joint_centre_R_m", centre, Range::closed(-2.0, 2.0), 3);
  if (centre.size() == 3) k.joint_centre_R = core::Vec3(centre[0], centre[1], centre[2]);
  if (k.pulley_radius_m >= k.flipper_length_m) {
    node.error("pulley_radius_m (" + std::to_string(k.pulley_radius_m) +
               ") must be smaller than flipper_length_m (" + std::to_string(k.flipper_length_m) +
               ")");
  }
  return k;
}

KanazawaParams read_kanazawa_params(const ConfigNode& node) {
  KanazawaParams params;
  node.allow("kind");
  node.allow("type");
  params.kinematics = read_kinematics(node.child("kinematics"));
  params.grid_map = perception::read_grid_map_params(node.child("grid_map"));
  params.pose_control = read_pose_control(node.child("pose_control"));
  if (params.pose_control.mode_hysteresis_m > params.grid_map.traverse_threshold_m) {
    node.child("pose_control")
        .error_at("mode_hysteresis_m", "must not exceed grid_map.traverse_threshold_m");
  }
  return params;
}

}  // namespace crawlbench::control
