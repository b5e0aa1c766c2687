#pragma once
/// Poses, rotations and angle helpers (Eigen, double precision).
///
/// Frames as in Kanazawa et al. 2025 §3.1: W (world, Σ0), R (robot, body-fixed), B (base: at
/// the robot position, yaw only, gravity aligned). Values are named in monogram notation:
/// `p_B` is a point expressed in B, `X_WR` the pose of R in W, `R_BR` the rotation from R to B.
/// Orientation R = Rz(yaw)·Ry(pitch)·Rx(roll) (REP 103: x forward, y left, z up; positive
/// pitch is nose down).

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace crawlbench::core {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Pose = Eigen::Isometry3d;

inline constexpr double kPi = 3.14159265358979323846;

constexpr double deg_to_rad(double degrees) { return degrees * kPi / 180.0; }
constexpr double rad_to_deg(double radians) { return radians * 180.0 / kPi; }

/// Wraps an angle to (-pi, pi].
inline double wrap_angle(double angle_rad) {
  double a = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

inline Mat3 rot_x(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }
inline Mat3 rot_y(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }
inline Mat3 rot_z(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }

/// Rz(yaw)·Ry(pitch)·Rx(roll).
inline Mat3 rotation_from_rpy(double roll, double pitch, double yaw) {
  return rot_z(yaw) * rot_y(pitch) * rot_x(roll);
}

/// Roll, pitch, yaw of a rotation R = Rz(yaw)·Ry(pitch)·Rx(roll); pitch in [-pi/2, pi/2].
struct RollPitchYaw {
  double roll = 0.0;
  double pitch = 0.0;
  double yaw = 0.0;
};

inline RollPitchYaw rpy_from_rotation(const Mat3& R) {
  RollPitchYaw rpy;
  rpy.pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  rpy.roll = std::atan2(R(2, 1), R(2, 2));
  rpy.yaw = std::atan2(R(1, 0), R(0, 0));
  return rpy;
}

/// A pose from a position and roll, pitch, yaw.
inline Pose make_pose(const Vec3& position, double roll, double pitch, double yaw) {
  Pose X = Pose::Identity();
  X.linear() = rotation_from_rpy(roll, pitch, yaw);
  X.translation() = position;
  return X;
}

}  // namespace crawlbench::core
