#include "robot/robot_config.hpp"

#include <array>
#include <cmath>

namespace crawlbench::robot {

namespace {

BeltConfig read_belt(const core::ConfigNode& node) {
  BeltConfig belt;
  if (node.require("link")) node.read("link", belt.link);
  node.read("collisions", belt.collisions);
  static const std::array<std::string, 2> kSides = {"left", "right"};
  static const std::array<std::string, 2> kKinds = {"main", "flipper"};
  std::string side = "left";
  std::string kind = "main";
  if (node.require("side")) node.read_choice("side", side, kSides);
  if (node.require("kind")) node.read_choice("kind", kind, kKinds);
  belt.side = side == "left" ? Side::kLeft : Side::kRight;
  belt.kind = kind == "main" ? BeltKind::kMain : BeltKind::kFlipper;
  std::vector<double> axis;
  node.read("axis", axis, core::Range::closed(-1.0, 1.0), 3);
  if (axis.size() == 3) {
    core::Vec3 a(axis[0], axis[1], axis[2]);
    if (a.norm() < 1e-6) {
      node.error_at("axis", "must not be the zero vector");
    } else {
      belt.axis_L = a.normalized();
    }
  }
  return belt;
}

}  // namespace

RobotConfig read_robot_config(const core::ConfigNode& node) {
  RobotConfig config;
  static const std::array<std::string, 1> kKind = {"robot"};
  std::string kind;
  if (node.require("kind")) node.read_choice("kind", kind, kKind);
  node.read("urdf", config.urdf);
  if (node.require("belts")) {
    for (const auto& element : node.child("belts").elements()) {
      config.belts.push_back(read_belt(element));
    }
    if (config.belts.empty()) node.error_at("belts", "needs at least one belt");
  }
  node.read("tread_m", config.tread_m, core::Range::positive());
  node.read("belt_speed_limit_mps", config.belt_speed_limit_mps, core::Range::positive());
  node.read("belt_acceleration_limit_mps2", config.belt_acceleration_limit_mps2,
            core::Range::positive());
  node.read("belt_force_limit_N", config.belt_force_limit_N, core::Range::positive());
  std::vector<std::string> joints;
  node.read("flipper_joints", joints);
  if (node.has("flipper_joints")) {
    if (joints.size() != 4) {
      node.error_at("flipper_joints", "needs exactly 4 joint names (LF, LB, RF, RB), got " +
                                          std::to_string(joints.size()));
    } else {
      for (size_t i = 0; i < 4; ++i) config.flipper_joints[i] = joints[i];
    }
  }
  node.read_degrees("flipper_limit_deg", config.flipper_limit_rad,
                    core::Range::left_open(0.0, 180.0));
  node.read("sensor_links", config.sensor_links);
  node.read("lidar_link", config.lidar_link);
  node.read("imu_link", config.imu_link);
  if (node.has("kinematics")) {
    auto k = node.child("kinematics");
    k.read("l_b_m", config.kinematics.l_b_m, core::Range::positive());
    k.read("w_b_m", config.kinematics.w_b_m, core::Range::positive());
    k.read("l_f_m", config.kinematics.l_f_m, core::Range::positive());
    k.read("w_f_m", config.kinematics.w_f_m, core::Range::positive());
    k.read("r_p_m", config.kinematics.r_p_m, core::Range::positive());
  }
  if (node.has("joint_pd")) {
    auto pd = node.child("joint_pd");
    pd.read("rate_hz", config.joint_pd.rate_hz, core::Range::left_open(0.0, 2000.0));
    pd.read("kp_Nm_per_rad", config.joint_pd.kp_Nm_per_rad, core::Range::non_negative());
    pd.read("ki_Nm_per_rad_s", config.joint_pd.ki_Nm_per_rad_s, core::Range::non_negative());
    pd.read("kd_Nms_per_rad", config.joint_pd.kd_Nms_per_rad, core::Range::non_negative());
    pd.read("integral_band_rad", config.joint_pd.integral_band_rad, core::Range::positive());
  }
  return config;
}

}  // namespace crawlbench::robot
