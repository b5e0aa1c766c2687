#pragma once
/// Configuration of a synthetic 3D LiDAR: its scan pattern, range limits and noise model.
/// Angles are radians inside (YAML keys in degrees end in _deg). The mount pose X_RL (sensor
/// frame L in the robot frame R) is the URDF's lidar_link pose, handed to sensors::Lidar by
/// whoever loaded the robot; this config can only shift it (mount_offset_m, a mast).
///
/// Sensor frame L: x forward, y left, z up (the rotation axis of a spinning sensor); elevation
/// is measured from the x-y plane (positive up), azimuth about z from x (counter-clockwise).

#include <array>
#include <string>
#include <vector>

#include "core/catalog.hpp"
#include "core/config_reader.hpp"

namespace crawlbench::sensors {

enum class ScanPattern {
  kSpinning,       ///< channels at fixed elevations, swept in azimuth (Velodyne, Ouster)
  kNonRepetitive,  ///< points spread over the field of view, different every scan (Livox-like)
};

/// 64 elevations evenly over [-45°, +45°], rad: the Ouster OS0-64's channels.
std::vector<double> os0_64_channel_elevations_rad();

/// Upper bound of LidarConfig::range_median_columns.
constexpr int kMaxRangeMedianColumns = 31;

/// Member initialisers are the os0-64 preset: the default sensor of crawlbench, chosen because
/// its 90° vertical field of view is the only one of the presets that sees the ground near a
/// small robot.
struct LidarConfig {
  std::string name = "os0-64";  ///< preset it came from ("custom" if none), for reports
  ScanPattern pattern = ScanPattern::kSpinning;

  // ---- spinning pattern ----
  /// (n_channels) elevation of each channel, rad, each in [-π/2, π/2]; non-empty for kSpinning.
  /// Default: 64 channels evenly over [-45°, +45°] (Ouster OS0-64, 90° vertical field of view).
  std::vector<double> channel_elevations_rad = os0_64_channel_elevations_rad();
  /// Horizontal angular step between firings, rad, in (0, π/4]. Columns per revolution are
  /// round(2π / step). Default 360°/1024.
  double horizontal_resolution_rad = 2.0 * 3.14159265358979323846 / 1024.0;
  /// Revolutions per second, Hz, in (0, 100]. One scan is one revolution (or, for
  /// kNonRepetitive, one frame of 1/rate seconds).
  double rotation_rate_hz = 10.0;

  // ---- non-repetitive pattern ----
  double min_elevation_rad = -0.12217304763960307;  ///< lowest elevation, rad, in [-π/2, π/2]
  double max_elevation_rad = 0.9075712110370514;    ///< highest elevation, rad, > min_elevation
  double point_rate_hz = 200000.0;                  ///< points per second, in (0, 1e8]

  // ---- range ----
  double min_range_m = 0.3;   ///< returns closer than this are dropped, m, >= 0
  double max_range_m = 50.0;  ///< nothing is seen farther, m, > min_range_m

  // ---- noise ----
  double range_noise_stddev_m = 0.015;  ///< σ of Gaussian noise added to each range, m, >= 0
  /// σ of Gaussian noise on the true beam direction (azimuth and elevation independently), rad,
  /// >= 0, <= 5°. The point is reported along the nominal direction, as an encoder would.
  double angular_jitter_stddev_rad = 0.0;
  double dropout_probability = 0.0;  ///< chance a return is lost at any range, in [0, 1]
  /// Range-dependent dropout: the loss probability rises linearly from dropout_probability at
  /// range_dropout_start_m to dropout_at_max_range at max_range_m (dark or grazing targets).
  double range_dropout_start_m = 50.0;  ///< m, >= 0
  double dropout_at_max_range = 0.0;    ///< in [0, 1]

  /// True: each column is cast from the robot pose at its own time, interpolated between the
  /// poses at the start and end of the scan (motion distortion, as a real driver delivers).
  bool rolling_shutter = false;
  /// True: returns from the robot's own links are dropped (a driver's self-filter); the links
  /// still occlude what lies behind them. False: they are reported like any other return.
  bool drop_self_returns = true;
  /// Range denoising (spinning pattern; not part of the sensor, a driver-side filter as the
  /// self-filter) over this many neighbouring columns of the same channel, the ray at the
  /// centre: a ray within range_median_gate_m of the window's median gets the median of the
  /// window's rays within the gate of that median; a ray on the minority side of a depth edge
  /// the median of the rays within the gate of its own range; a ray alone on its side (an
  /// outlier) the window's median (median_filter_ranges). Odd, in [1, kMaxRangeMedianColumns];
  /// 1 = off.
  /// Why: Eq. 1 takes the maximum over every point, so it turns zero-mean range noise into a
  /// bias as large as its upper tail (measured: src/sensors/README.md, "Range denoising").
  int range_median_columns = 1;
  /// Ranges differing by more than this belong to different surfaces (a depth edge is kept),
  /// m, > 0. Default 0.06 m: 4 σ of the presets' 0.015 m noise (difference of two ranges: 2.8 σ).
  double range_median_gate_m = 0.06;

  // ---- mount ----
  /// The sensor sits this far from the URDF's lidar_link, along the axes of R, m, each in
  /// [-2, 2]: a mast that neither the physics nor the ray scene models (the housing mesh is
  /// left out of the ray scene anyway). Default 0: the URDF's mount. The crawler's URDF puts
  /// the sensor 0.06 m above the chassis; there the body hides the ground within ~1 m ahead and
  /// ~0.75 m beside it, the whole controller map (src/sensors/README.md, "Mount").
  std::array<double, 3> mount_offset_m{0.0, 0.0, 0.0};

  /// Seconds per scan (1 / rotation_rate_hz).
  double scan_period_s() const { return 1.0 / rotation_rate_hz; }
  /// Rays per scan: columns × channels, or point_rate / rotation_rate.
  int rays_per_scan() const;
  /// Columns per revolution (spinning pattern).
  int columns() const;
};

/// Names of the presets: vlp16, os0-64, os1-64, mid360, custom.
const std::vector<std::string>& lidar_preset_names();

/// A preset by name; throws core::InputError for an unknown name. "custom" is the default
/// config with no channels (its reader requires channels_deg).
LidarConfig lidar_preset(const std::string& name);

/// Reads a `kind: lidar` block: `preset:` (default os0-64) then any field to override:
/// pattern (spinning | non_repetitive), channels_deg (list), horizontal_resolution_deg,
/// rotation_rate_hz, min_elevation_deg, max_elevation_deg, point_rate_hz, min_range_m,
/// max_range_m, range_noise_stddev_m, angular_jitter_stddev_deg, dropout_probability,
/// range_dropout_start_m, dropout_at_max_range, rolling_shutter, drop_self_returns,
/// range_median_columns, range_median_gate_m.
LidarConfig read_lidar_config(const core::ConfigNode& node);

/// Throws core::InputError if a rule between fields is broken (the reader checks these too).
void validate(const LidarConfig& config);

}  // namespace crawlbench::sensors
