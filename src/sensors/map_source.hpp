#pragma once
/// Map sources: where the perception code's point cloud comes from. Every source yields, each
/// control tick, a core::PointCloud in the robot frame R, so the controller cannot tell which
/// one it gets (DESIGN.md, "the paper's gaps"):
///   oracle             the terrain's exact heights on a dense grid around the robot — the
///                      paper's assumption (§3: dense clouds, no occlusion);
///   lidar              the most recent complete LiDAR scan;
///   lidar_accumulated  the scans of the last T seconds, fused with odometry from the
///                      simulation (optionally drifting), re-expressed in R now.

#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/catalog.hpp"
#include "core/config_reader.hpp"
#include "core/point_cloud.hpp"
#include "core/rng.hpp"
#include "sensors/lidar.hpp"
#include "sensors/ray_scene.hpp"

namespace crawlbench::sensors {

/// Terrain height z (m, in W) at (x, y) in W; NaN or ±inf where there is no terrain.
using HeightFunction = std::function<double(double x_W, double y_W)>;

enum class MapSourceType { kOracle, kLidar, kLidarAccumulated };

/// The dense grid of the oracle, in a frame at the robot's position turned by its yaw.
struct OracleConfig {
  double half_length_x_m = 1.2;  ///< grid spans ±this along the robot's heading, m, in (0, 20]
  double half_width_y_m = 1.2;   ///< grid spans ±this across the heading, m, in (0, 20]
  /// Grid spacing, m, in [0.002, 1]. Default 0.02: half the controller's 0.04 m cell, so every
  /// map cell holds points whatever the grid's alignment.
  double resolution_m = 0.02;
};

/// Odometry drift of lidar_accumulated: the odometry integrates the true motion increments of
/// the robot with these errors, per tick.
struct OdometryDriftConfig {
  double scale_error = 0.0;  ///< relative error of the travelled distance, in [-0.5, 0.5]
  /// Random walk of position, m per √(m travelled), >= 0 (σ of each horizontal axis).
  double position_noise_m_per_sqrt_m = 0.0;
  double yaw_noise_rad_per_sqrt_m = 0.0;  ///< random walk of yaw, rad per √(m travelled), >= 0
  double yaw_bias_rad_per_m = 0.0;        ///< systematic yaw drift, rad per m travelled
};

struct AccumulationConfig {
  double horizon_s = 2.0;  ///< scans younger than this are fused, s, in (0, 60]
  /// Points farther than this from the robot (horizontally, in R) are neither stored nor
  /// delivered, m, > 0. Default: the controller's crop radius d_max = 1.2 m plus 0.8 m of
  /// travel, so nothing it could use is lost and the cloud stays small.
  double crop_radius_m = 2.0;
  /// > 0: fuse into voxels of this edge, m, keeping the newest point of each (a voxel expires
  /// with its point); 0: keep every point of every scan. In [0, 1]. Default 0.02 m, half the
  /// controller's cell: a 2 s os0-64 history shrinks from ~490 000 to ~52 000 points with the
  /// same map coverage (coverage_test) at the same cost per tick (sensors_bench).
  double voxel_size_m = 0.02;
  OdometryDriftConfig drift;
};

struct MapSourceConfig {
  MapSourceType type = MapSourceType::kOracle;  ///< the paper's assumption
  OracleConfig oracle;
  AccumulationConfig accumulation;
};

/// Names for the config: oracle, lidar, lidar_accumulated.
const std::vector<std::string>& map_source_names();
std::string map_source_name(MapSourceType type);

/// Reads a `kind: map_source` block: `type:` (oracle | lidar | lidar_accumulated), `oracle:`
/// {half_length_x_m, half_width_y_m, resolution_m}, `accumulation:` {horizon_s, crop_radius_m,
/// drift: {scale_error, position_noise_m_per_sqrt_m, yaw_noise_deg_per_sqrt_m,
/// yaw_bias_deg_per_m}}.
MapSourceConfig read_map_source_config(const core::ConfigNode& node);

/// What every source is given each control tick by the world that owns it.
struct MapSourceInput {
  double time_s = 0.0;                       ///< simulation time of the tick, s
  core::Pose X_WR = core::Pose::Identity();  ///< true pose of the robot frame R in W now
  const RayScene* scene = nullptr;  ///< committed scene of the world (LiDAR sources), not owned
};

/// The interface perception consumes.
class MapSource {
 public:
  virtual ~MapSource() = default;
  /// The cloud for this tick: points in R at input.X_WR, stamp_s = the time of its newest
  /// data. Ticks must come in increasing time.
  virtual core::PointCloud update(const MapSourceInput& input, core::Rng& rng) = 0;
  virtual MapSourceType type() const = 0;
};

/// Exact terrain heights on a grid around the robot, in R.
class OracleMapSource final : public MapSource {
 public:
  OracleMapSource(const OracleConfig& config, HeightFunction height_W);
  core::PointCloud update(const MapSourceInput& input, core::Rng& rng) override;
  MapSourceType type() const override { return MapSourceType::kOracle; }

 private:
  OracleConfig config_;
  HeightFunction height_W_;
};

/// The latest complete scan. A scan completes every 1 / rotation_rate_hz; between scans the
/// previous one is delivered again (as a driver's last message).
class LidarMapSource final : public MapSource {
 public:
  explicit LidarMapSource(Lidar lidar);
  core::PointCloud update(const MapSourceInput& input, core::Rng& rng) override;
  MapSourceType type() const override { return MapSourceType::kLidar; }
  const Lidar& lidar() const { return lidar_; }

 private:
  Lidar lidar_;
  std::optional<double> last_stamp_s_;
  core::Pose X_WR_last_ = core::Pose::Identity();
  core::PointCloud cloud_;
};

/// Voxels of lidar_accumulated: the newest point of each voxel, stored densely (`entries()`)
/// with an open-addressing index (linear probing) from a voxel's key to its entry. A scan
/// re-observes most voxels, so inserting mostly overwrites in place; expiry removes the few
/// stale entries where they stand (the last entry fills each hole, the index deletes by backward
/// shift) instead of rebuilding the table, and readers walk only live entries.
class VoxelTable {
 public:
  struct Entry {
    uint64_t key = 0;  ///< the packed voxel index; never 0 (callers set bit 63)
    core::Vec3 p_O = core::Vec3::Zero();
    double time_s = 0.0;  ///< absolute, s
  };
  /// Stores the point as its voxel's newest. key != 0.
  void insert(uint64_t key, const core::Vec3& p_O, double time_s);
  /// Drops the points older than expiry_s.
  void expire(double expiry_s);
  /// The live voxels, in an order fixed by the sequence of inserts and expiries.
  const std::vector<Entry>& entries() const { return entries_; }
  size_t size() const { return entries_.size(); }

 private:
  struct Slot {
    uint64_t key = 0;  ///< 0: empty
    uint32_t entry = 0;
  };
  /// The slot holding key, or the empty slot that ends its probe chain.
  size_t find(uint64_t key) const;
  void grow();
  void erase_slot(size_t slot);
  std::vector<Entry> entries_;
  std::vector<Slot> index_;
  int log2_capacity_ = 0;
};

/// Scans of the last horizon_s seconds, each placed in an odometry frame O by the odometry pose
/// at its points' times and re-expressed in R with the odometry pose now. With no drift the
/// odometry is the simulation's true motion, so the fused cloud is exact up to sensor noise.
class AccumulatedLidarMapSource final : public MapSource {
 public:
  AccumulatedLidarMapSource(Lidar lidar, const AccumulationConfig& config);
  core::PointCloud update(const MapSourceInput& input, core::Rng& rng) override;
  MapSourceType type() const override { return MapSourceType::kLidarAccumulated; }
  /// The odometry's pose of R in its frame O (equal to X_WR without drift, from the first tick).
  const core::Pose& X_OR() const { return X_OR_; }
  /// Scans currently fused (without voxels).
  size_t scan_count() const { return scans_.size(); }

 private:
  struct StoredScan {
    double start_s;
    std::vector<core::Vec3> points_O;
    std::vector<double> time_s;  // absolute, s
  };
  void advance_odometry(const core::Pose& X_WR, core::Rng& rng);
  void store(StoredScan scan);

  Lidar lidar_;
  AccumulationConfig config_;
  std::optional<double> last_stamp_s_;
  std::optional<core::Pose> X_WR_prev_;  // true pose at the previous tick
  core::Pose X_OR_ = core::Pose::Identity();
  core::Pose X_WR_scan_start_ = core::Pose::Identity();
  core::Pose X_OR_scan_start_ = core::Pose::Identity();
  std::deque<StoredScan> scans_;  // voxel_size_m == 0
  VoxelTable voxels_;             // voxel_size_m > 0
};

/// A source from its config. `lidar` is used by the LiDAR sources, `height_W` by the oracle
/// (it may be empty for the others).
std::unique_ptr<MapSource> make_map_source(const MapSourceConfig& config, const Lidar& lidar,
                                           HeightFunction height_W);

}  // namespace crawlbench::sensors
