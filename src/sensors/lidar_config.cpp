#include "sensors/lidar_config.hpp"

#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "core/frames.hpp"

namespace crawlbench::sensors {
namespace {

using core::deg_to_rad;
using core::Range;

std::vector<double> evenly_spaced_deg(double low_deg, double high_deg, int count) {
  std::vector<double> rad(count);
  for (int i = 0; i < count; ++i) {
    rad[i] = deg_to_rad(low_deg + (high_deg - low_deg) * i / (count - 1));
  }
  return rad;
}

// Rules between fields, as messages ("" when fine).
std::vector<std::string> rule_violations(const LidarConfig& c) {
  std::vector<std::string> problems;
  auto fmt = [](double x) {
    std::ostringstream s;
    s << x;
    return s.str();
  };
  if (c.pattern == ScanPattern::kSpinning && c.channel_elevations_rad.empty()) {
    problems.push_back("a spinning LiDAR needs at least one channel (channels_deg)");
  }
  if (c.max_range_m <= c.min_range_m) {
    problems.push_back("max_range_m (" + fmt(c.max_range_m) + ") must be > min_range_m (" +
                       fmt(c.min_range_m) + ")");
  }
  if (c.pattern == ScanPattern::kNonRepetitive && c.max_elevation_rad <= c.min_elevation_rad) {
    problems.push_back("max_elevation_deg must be > min_elevation_deg");
  }
  if (c.range_median_columns < 1 || c.range_median_columns > kMaxRangeMedianColumns ||
      c.range_median_columns % 2 == 0) {
    problems.push_back("range_median_columns must be odd and in [1, " +
                       std::to_string(kMaxRangeMedianColumns) + "] (got " +
                       std::to_string(c.range_median_columns) + ")");
  }
  if (c.range_median_columns > 1 && c.pattern != ScanPattern::kSpinning) {
    problems.push_back("range_median_columns needs a spinning pattern (neighbouring columns)");
  }
  if (!(c.range_median_gate_m > 0.0)) {
    problems.push_back("range_median_gate_m must be > 0 (got " + fmt(c.range_median_gate_m) + ")");
  }
  if (c.rays_per_scan() < 1) problems.push_back("the scan pattern gives no rays");
  for (double offset : c.mount_offset_m) {
    if (!(std::abs(offset) <= 2.0)) {
      problems.push_back("mount_offset_m components must be in [-2, 2] m (got " + fmt(offset) +
                         ")");
    }
  }
  return problems;
}

}  // namespace

int LidarConfig::columns() const {
  return std::max(1, static_cast<int>(std::lround(2.0 * core::kPi / horizontal_resolution_rad)));
}

int LidarConfig::rays_per_scan() const {
  if (pattern == ScanPattern::kSpinning) {
    return columns() * static_cast<int>(channel_elevations_rad.size());
  }
  return static_cast<int>(std::lround(point_rate_hz / rotation_rate_hz));
}

std::vector<double> os0_64_channel_elevations_rad() { return evenly_spaced_deg(-45.0, 45.0, 64); }

const std::vector<std::string>& lidar_preset_names() {
  static const std::vector<std::string> names = {"vlp16", "os0-64", "os1-64", "mid360", "custom"};
  return names;
}

LidarConfig lidar_preset(const std::string& name) {
  LidarConfig c;
  c.name = name;
  if (name == "vlp16") {
    // Velodyne VLP-16: 16 channels every 2° over ±15°, 0.2° at 10 Hz, 100 m, ±3 cm.
    c.channel_elevations_rad = evenly_spaced_deg(-15.0, 15.0, 16);
    c.horizontal_resolution_rad = deg_to_rad(0.2);
    c.min_range_m = 0.5;
    c.max_range_m = 100.0;
    c.range_noise_stddev_m = 0.015;
    c.range_dropout_start_m = c.max_range_m;
  } else if (name == "os0-64") {
    // Ouster OS0-64: 64 channels over 90° (±45°), 1024 columns at 10 Hz, 50 m.
    c.channel_elevations_rad = os0_64_channel_elevations_rad();
    c.horizontal_resolution_rad = 2.0 * core::kPi / 1024.0;
    c.min_range_m = 0.3;
    c.max_range_m = 50.0;
    c.range_noise_stddev_m = 0.015;
  } else if (name == "os1-64") {
    // Ouster OS1-64: 64 channels over 45° (±22.5°), 1024 columns at 10 Hz, 120 m.
    c.channel_elevations_rad = evenly_spaced_deg(-22.5, 22.5, 64);
    c.horizontal_resolution_rad = 2.0 * core::kPi / 1024.0;
    c.min_range_m = 0.5;
    c.max_range_m = 120.0;
    c.range_noise_stddev_m = 0.01;
    c.range_dropout_start_m = c.max_range_m;
  } else if (name == "mid360") {
    // Livox Mid-360-like: non-repetitive, 360° × [-7°, 52°], 200 000 points/s, 10 Hz frames.
    c.pattern = ScanPattern::kNonRepetitive;
    c.min_elevation_rad = deg_to_rad(-7.0);
    c.max_elevation_rad = deg_to_rad(52.0);
    c.point_rate_hz = 200000.0;
    c.min_range_m = 0.1;
    c.max_range_m = 40.0;
    c.range_noise_stddev_m = 0.02;
    c.range_dropout_start_m = c.max_range_m;
  } else if (name == "custom") {
    c.channel_elevations_rad.clear();
    c.range_noise_stddev_m = 0.0;
  } else {
    throw core::InputError("unknown LiDAR preset '" + name + "'");
  }
  return c;
}

LidarConfig read_lidar_config(const core::ConfigNode& node) {
  node.allow("kind");
  std::string preset = "os0-64";
  node.read_choice("preset", preset, lidar_preset_names());
  LidarConfig c = lidar_preset(preset);

  static const std::vector<std::string> kPatterns = {"spinning", "non_repetitive"};
  std::string pattern = c.pattern == ScanPattern::kSpinning ? "spinning" : "non_repetitive";
  node.read_choice("pattern", pattern, kPatterns);
  c.pattern = pattern == "spinning" ? ScanPattern::kSpinning : ScanPattern::kNonRepetitive;

  if (node.has("channels_deg")) {
    std::vector<double> channels_deg;
    node.read("channels_deg", channels_deg, Range::closed(-90.0, 90.0));
    c.channel_elevations_rad.clear();
    for (double d : channels_deg) c.channel_elevations_rad.push_back(deg_to_rad(d));
  } else if (preset == "custom" && c.pattern == ScanPattern::kSpinning) {
    node.require("channels_deg");
  }
  node.read_degrees("horizontal_resolution_deg", c.horizontal_resolution_rad,
                    Range::left_open(0.0, 45.0));
  node.read("rotation_rate_hz", c.rotation_rate_hz, Range::left_open(0.0, 100.0));
  node.read_degrees("min_elevation_deg", c.min_elevation_rad, Range::closed(-90.0, 90.0));
  node.read_degrees("max_elevation_deg", c.max_elevation_rad, Range::closed(-90.0, 90.0));
  node.read("point_rate_hz", c.point_rate_hz, Range::left_open(0.0, 1e8));
  node.read("min_range_m", c.min_range_m, Range::non_negative());
  node.read("max_range_m", c.max_range_m, Range::positive());
  node.read("range_noise_stddev_m", c.range_noise_stddev_m, Range::non_negative());
  node.read_degrees("angular_jitter_stddev_deg", c.angular_jitter_stddev_rad,
                    Range::closed(0.0, 5.0));
  node.read("dropout_probability", c.dropout_probability, Range::closed(0.0, 1.0));
  node.read("range_dropout_start_m", c.range_dropout_start_m, Range::non_negative());
  node.read("dropout_at_max_range", c.dropout_at_max_range, Range::closed(0.0, 1.0));
  node.read("rolling_shutter", c.rolling_shutter);
  node.read("drop_self_returns", c.drop_self_returns);
  node.read("range_median_columns", c.range_median_columns,
            Range::closed(1, kMaxRangeMedianColumns));
  node.read("range_median_gate_m", c.range_median_gate_m, Range::positive());
  if (node.has("mount_offset_m")) {
    std::vector<double> offset;
    node.read("mount_offset_m", offset, Range::closed(-2.0, 2.0));
    if (offset.size() != 3) node.error_at("mount_offset_m", "expected three numbers [x, y, z]");
    for (size_t k = 0; k < 3 && k < offset.size(); ++k) c.mount_offset_m[k] = offset[k];
  }
  for (const std::string& problem : rule_violations(c)) node.error(problem);
  return c;
}

void validate(const LidarConfig& config) {
  const auto problems = rule_violations(config);
  if (problems.empty()) return;
  std::string message = "LiDAR '" + config.name + "': " + std::to_string(problems.size()) +
                        (problems.size() == 1 ? " problem" : " problems");
  for (const std::string& problem : problems) message += "\n  " + problem;
  throw core::InputError(message);
}

}  // namespace crawlbench::sensors
