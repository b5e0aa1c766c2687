#pragma once
/// robot.yaml (`kind: robot`): what a URDF cannot say about a crawler — which links are belts,
/// their side and running direction, the flipper joints, sensor links, the controller's
/// kinematic parameters (Kanazawa et al. 2025, Table 1) and the flipper joint PD.

#include <array>
#include <string>
#include <vector>

#include "core/config_reader.hpp"
#include "core/frames.hpp"

namespace crawlbench::robot {

/// The robot a suite gets without a `robot:` block (data-path rules: core::resolve_data_path).
inline constexpr const char* kDefaultRobotFile = "assets/crawler/robot.yaml";

enum class Side { kLeft, kRight };
enum class BeltKind { kMain, kFlipper };

/// One driven belt: a link (or some of its collision elements) whose surface moves.
struct BeltConfig {
  std::string link;                     ///< URDF link name; must exist
  std::vector<std::string> collisions;  ///< collision element names; empty = all of the link
  Side side = Side::kLeft;              ///< which side's belt speed drives it
  BeltKind kind = BeltKind::kMain;      ///< main (body) belt or flipper belt
  /// Circulation axis in the link frame L for a positive belt speed (unit after reading): the
  /// belt surface at a contact moves along axis_L x n_out (n_out: robot outward normal).
  core::Vec3 axis_L = core::Vec3::UnitY();
};

/// The controller's kinematic parameters, paper Table 1. Metres.
struct KinematicsConfig {
  double l_b_m = 0.45;   ///< body length, > 0
  double w_b_m = 0.45;   ///< body width, > 0
  double l_f_m = 0.29;   ///< flipper length (joint axis to tip axis), > 0
  double w_f_m = 0.091;  ///< flipper width for the map dilation, > 0
  double r_p_m = 0.082;  ///< pulley radius, > 0
};

/// Flipper joint position control, sampled at rate_hz and held between samples:
/// tau = kp e + ki sum(e dt) - kd rate, e = target - angle, clamped to the joint effort. The
/// integral (a real servo's) removes the droop under the robot's weight; it only integrates
/// while the output is not saturated and |e| < integral_band_rad or the joint stalls
/// (|rate| < 0.1 rad/s) short of its target under load (anti-windup).
struct JointPdConfig {
  double rate_hz = 100.0;           ///< sample rate, Hz, in (0, 2000]
  double kp_Nm_per_rad = 600.0;     ///< N m / rad, >= 0
  double ki_Nm_per_rad_s = 3000.0;  ///< N m / (rad s), >= 0
  double kd_Nms_per_rad = 10.0;     ///< N m s / rad, >= 0
  double integral_band_rad = 0.05;  ///< rad, > 0
};

struct RobotConfig {
  std::string urdf = "crawler.urdf";  ///< URDF path, relative to the robot.yaml folder
  std::vector<BeltConfig> belts;      ///< at least one
  double tread_m = 0.34;              ///< left/right belt centre-line distance, m, > 0
  double belt_speed_limit_mps = 1.0;  ///< |belt speed| cap, m/s, > 0
  /// Belt speeds follow commands at most this fast (the drive motors' acceleration), m/s^2, > 0.
  double belt_acceleration_limit_mps2 = 2.0;
  /// Largest force one side's drive pushes its belts with, N, > 0 (its motor's stall torque at
  /// the sprocket): the belt points of a side share it, so a belt jammed between pieces cannot
  /// drive with the friction of an unbounded squeeze.
  double belt_force_limit_N = 2000.0;
  /// Flipper joints LF, LB, RF, RB (positive angle raises the tip).
  std::array<std::string, 4> flipper_joints = {"lf_joint", "lb_joint", "rf_joint", "rb_joint"};
  /// Symmetric flipper joint limit overriding the URDF's, rad; 0 = use the URDF limits.
  double flipper_limit_rad = 0.0;
  std::vector<std::string> sensor_links;  ///< contacts on these are labelled "sensor"
  std::string lidar_link = "lidar_link";  ///< LiDAR mount frame; must exist
  std::string imu_link = "imu_link";      ///< IMU mount frame; must exist
  KinematicsConfig kinematics;
  JointPdConfig joint_pd;
};

/// Reads a robot.yaml document (`kind: robot`). Problems go to the document's diagnostics.
RobotConfig read_robot_config(const core::ConfigNode& node);

}  // namespace crawlbench::robot
