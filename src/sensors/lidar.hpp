#pragma once
/// A synthetic 3D LiDAR traced with Embree: it casts its pattern into a RayScene and returns the
/// points as a driver delivers them — in the robot frame R, with a time per point.
///
/// The sensor frame L sits at X_RL in R (the URDF's lidar_link). A scan starts at time_s and
/// lasts one period (1 / rotation_rate_hz); point i is measured at time_s + time_s[i]. Without
/// rolling shutter every ray is cast from one robot pose. With it, each ray is cast from the
/// pose interpolated between the poses at the start and the end of the scan, and is still
/// reported in R at its own time, as a driver that does not de-skew would: the cloud is
/// distorted by the motion, which is the point.

#include <vector>

#include "core/frames.hpp"
#include "core/point_cloud.hpp"
#include "core/rng.hpp"
#include "sensors/lidar_config.hpp"
#include "sensors/ray_scene.hpp"

namespace crawlbench::sensors {

/// Counts of one scan (what happened to the rays), for tests and benchmarks.
struct ScanCounts {
  int rays = 0;       ///< rays cast
  int hits = 0;       ///< rays that hit anything within max_range_m
  int self_hits = 0;  ///< hits on the robot's own links
  int dropped = 0;    ///< hits removed by dropout, min range or the self-filter
};

class Lidar {
 public:
  /// Validates `config` (throws core::InputError) and precomputes the pattern.
  Lidar(LidarConfig config, const core::Pose& X_RL);

  const LidarConfig& config() const { return config_; }
  const core::Pose& X_RL() const { return X_RL_; }

  /// One scan starting at time_s with the robot at X_WR throughout. The scene must be
  /// committed. `rng` draws the noise; the same rng state gives the same cloud.
  core::PointCloud scan(const RayScene& scene, const core::Pose& X_WR, double time_s,
                        core::Rng& rng, ScanCounts* counts = nullptr) const;

  /// One scan starting at time_s; with rolling_shutter the robot moves from X_WR_start (at
  /// time_s) to X_WR_end (at time_s + period), otherwise X_WR_start is used throughout.
  core::PointCloud scan(const RayScene& scene, const core::Pose& X_WR_start,
                        const core::Pose& X_WR_end, double time_s, core::Rng& rng,
                        ScanCounts* counts = nullptr) const;

  /// The nominal ray directions of the scan starting at time_s, unit vectors in L, and their
  /// time offsets (s since the scan start): the pattern without noise. For tests and
  /// benchmarks (the same rays a bare tracer can cast).
  void pattern(double time_s, std::vector<core::Vec3>& dirs_L, std::vector<double>& times) const;

 private:
  // Nominal directions (unit, L) and time offsets of the rays of the scan at time_s, in SoA
  // float form; the spinning pattern is fixed, the non-repetitive one depends on the scan.
  struct Pattern {
    std::vector<float> x, y, z;
    std::vector<float> t;  // s since scan start
  };
  void fill_non_repetitive(double time_s, Pattern& out) const;

  LidarConfig config_;
  core::Pose X_RL_;
  Pattern spinning_;  // (rays_per_scan), set by the constructor for kSpinning
};

/// The range filter of LidarConfig::range_median_columns on one spinning scan: `ranges` in the
/// pattern's column-major order (column × channels + channel), NaN where there is no return
/// (left NaN in `out`).
void median_filter_ranges(const std::vector<double>& ranges, int channels, int columns_window,
                          double gate_m, std::vector<double>& out);

/// Pose at fraction s in [0, 1] between a and b: linear in position, slerp in rotation.
core::Pose interpolate_pose(const core::Pose& a, const core::Pose& b, double s);

}  // namespace crawlbench::sensors
