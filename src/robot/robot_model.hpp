#pragma once
/// The immutable description of a robot (model side of the model/data split): links with
/// inertias and collision shapes, joints, sensor mounts and the robot.yaml extras. Built once
/// by load_robot() and shared read-only by every world. Pure geometry: no Bullet, no Embree.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/frames.hpp"
#include "robot/robot_config.hpp"

namespace crawlbench::robot {

enum class ShapeKind { kBox, kCylinder, kSphere, kConvexMesh };

/// One collision element of a link. Physics uses the primitive or the convex hull of the mesh
/// vertices; the triangles (vertices_L) are the surface for ray casting and pictures.
struct CollisionShape {
  std::string name;  ///< URDF collision name (may be empty)
  ShapeKind kind = ShapeKind::kBox;
  core::Pose X_LS = core::Pose::Identity();    ///< shape frame S in the link frame L
  core::Vec3 box_size_m = core::Vec3::Zero();  ///< kBox: full extents along S axes
  double radius_m = 0.0;                       ///< kCylinder (axis z of S), kSphere
  double length_m = 0.0;                       ///< kCylinder: along z of S
  std::vector<core::Vec3> hull_points_S;       ///< kConvexMesh: mesh vertices, scaled, frame S
  std::string source;                          ///< kConvexMesh: resolved mesh file
  /// Triangulated surface in L (primitives tessellated): (n_vertices), (n_triangles),
  /// counter-clockwise seen from outside.
  std::vector<core::Vec3> vertices_L;
  std::vector<std::array<uint32_t, 3>> triangles;
};

/// A rigid link. Inertia is about the centre of mass, in link axes.
struct Link {
  std::string name;
  double mass_kg = 0.0;                       ///< 0 for links without <inertial>
  core::Vec3 com_L = core::Vec3::Zero();      ///< centre of mass in L
  core::Mat3 inertia_L = core::Mat3::Zero();  ///< kg m^2, about the COM, axes of L
  std::vector<CollisionShape> collisions;
  int parent_joint = -1;  ///< index into RobotModel::joints; -1 at the root
  std::vector<int> child_joints;
};

enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic };

/// A joint. The child link frame coincides with the joint frame J at position 0.
struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  core::Pose X_PJ = core::Pose::Identity();  ///< joint frame J in the parent link frame P
  core::Vec3 axis_J = core::Vec3::UnitX();   ///< unit axis in J
  double lower = 0.0;                        ///< rad (or m); revolute/prismatic only
  double upper = 0.0;
  double effort = 0.0;    ///< N m (or N); 0 = unlimited
  double velocity = 0.0;  ///< rad/s (or m/s); 0 = unlimited
};

/// A belt resolved against the links: which link and which of its collision elements.
struct ResolvedBelt {
  BeltConfig config;
  int link = -1;
  std::vector<int> collisions;  ///< indices into links[link].collisions
};

struct RobotModel {
  std::string name;
  std::vector<Link> links;
  std::vector<Joint> joints;
  int root_link = 0;
  std::vector<std::string> warnings;  ///< URDF features ignored (mimic, ...), one per line

  // From robot.yaml (defaults and empty for a bare URDF).
  bool has_robot_config = false;
  RobotConfig config;
  std::array<int, 4> flipper_joints = {-1, -1, -1, -1};  ///< LF, LB, RF, RB
  std::vector<ResolvedBelt> belts;
  std::vector<int> sensor_links;
  int lidar_link = -1;
  int imu_link = -1;

  /// Index of a link by name, or nullopt.
  std::optional<int> find_link(const std::string& name) const;
  std::optional<int> find_joint(const std::string& name) const;
  /// Total mass, kg.
  double total_mass_kg() const;
  /// Pose of every link in the root frame at the given joint positions (one per joint; fixed
  /// joints ignore theirs). Links are listed as in `links`.
  std::vector<core::Pose> link_poses_root(const std::vector<double>& joint_positions) const;
};

/// Loads a URDF file: urdfdom parses it, assimp reads every mesh (package:// and relative
/// paths resolved against the URDF's folder). Throws core::FileError naming a missing or
/// unreadable file, core::InputError for unsupported features (floating/planar joints).
RobotModel load_urdf(const std::filesystem::path& urdf_file);
/// As load_urdf, for URDF text; relative mesh paths resolve against `base_directory`.
RobotModel load_urdf_string(const std::string& urdf_text,
                            const std::filesystem::path& base_directory,
                            const std::string& name_for_messages = "<urdf string>");
/// Loads robot.yaml and the URDF it names, and checks one against the other (every link and
/// joint named exists, flippers are revolute). Throws core::ConfigError / core::InputError.
RobotModel load_robot(const std::filesystem::path& robot_yaml);
/// Applies a robot config to a loaded URDF model (checks names; throws core::InputError).
void attach_robot_config(RobotModel& model, const RobotConfig& config, const std::string& source);

}  // namespace crawlbench::robot
