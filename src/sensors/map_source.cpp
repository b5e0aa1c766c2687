#include "sensors/map_source.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace crawlbench::sensors {
namespace {

using core::Pose;
using core::Range;
using core::Vec3;

constexpr double kTimeEpsilon = 1e-9;  // s: ticks at multiples of a period meet scan stamps

}  // namespace

const std::vector<std::string>& map_source_names() {
  static const std::vector<std::string> names = {"oracle", "lidar", "lidar_accumulated"};
  return names;
}

std::string map_source_name(MapSourceType type) {
  return map_source_names()[static_cast<size_t>(type)];
}

MapSourceConfig read_map_source_config(const core::ConfigNode& node) {
  node.allow("kind");
  MapSourceConfig c;
  std::string type = map_source_name(c.type);
  node.read_choice("type", type, map_source_names());
  for (size_t i = 0; i < map_source_names().size(); ++i) {
    if (map_source_names()[i] == type) c.type = static_cast<MapSourceType>(i);
  }
  const core::ConfigNode oracle = node.child("oracle");
  oracle.read("half_length_x_m", c.oracle.half_length_x_m, Range::left_open(0.0, 20.0));
  oracle.read("half_width_y_m", c.oracle.half_width_y_m, Range::left_open(0.0, 20.0));
  oracle.read("resolution_m", c.oracle.resolution_m, Range::closed(0.002, 1.0));
  const core::ConfigNode acc = node.child("accumulation");
  acc.read("horizon_s", c.accumulation.horizon_s, Range::left_open(0.0, 60.0));
  acc.read("crop_radius_m", c.accumulation.crop_radius_m, Range::positive());
  acc.read("voxel_size_m", c.accumulation.voxel_size_m, Range::closed(0.0, 1.0));
  const core::ConfigNode drift = acc.child("drift");
  OdometryDriftConfig& d = c.accumulation.drift;
  drift.read("scale_error", d.scale_error, Range::closed(-0.5, 0.5));
  drift.read("position_noise_m_per_sqrt_m", d.position_noise_m_per_sqrt_m, Range::non_negative());
  drift.read_degrees("yaw_noise_deg_per_sqrt_m", d.yaw_noise_rad_per_sqrt_m, Range::non_negative());
  drift.read_degrees("yaw_bias_deg_per_m", d.yaw_bias_rad_per_m, Range::closed(-90.0, 90.0));
  return c;
}

// ---- oracle --------------------------------------------------------------------------------

OracleMapSource::OracleMapSource(const OracleConfig& config, HeightFunction height_W)
    : config_(config), height_W_(std::move(height_W)) {
  if (!height_W_) throw std::invalid_argument("OracleMapSource: no height function");
}

core::PointCloud OracleMapSource::update(const MapSourceInput& input, core::Rng& /*rng*/) {
  // The grid lies in a frame at the robot's position turned by its yaw (frame B of the paper),
  // so its rows line up with the controller's map whatever the heading.
  const double yaw = core::rpy_from_rotation(input.X_WR.linear()).yaw;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Vec3 p_WR = input.X_WR.translation();
  const Pose X_RW = input.X_WR.inverse();
  const int nx = static_cast<int>(std::floor(config_.half_length_x_m / config_.resolution_m));
  const int ny = static_cast<int>(std::floor(config_.half_width_y_m / config_.resolution_m));
  core::PointCloud cloud;
  cloud.stamp_s = input.time_s;
  cloud.points_R.reserve(static_cast<size_t>(2 * nx + 1) * (2 * ny + 1));
  for (int i = -nx; i <= nx; ++i) {
    for (int j = -ny; j <= ny; ++j) {
      const double x_B = i * config_.resolution_m, y_B = j * config_.resolution_m;
      const double x_W = p_WR.x() + c * x_B - s * y_B;
      const double y_W = p_WR.y() + s * x_B + c * y_B;
      const double z_W = height_W_(x_W, y_W);
      if (!std::isfinite(z_W)) continue;
      cloud.points_R.push_back(X_RW * Vec3(x_W, y_W, z_W));
    }
  }
  cloud.time_s.assign(cloud.points_R.size(), 0.0);
  return cloud;
}

// ---- lidar ---------------------------------------------------------------------------------

LidarMapSource::LidarMapSource(Lidar lidar) : lidar_(std::move(lidar)) {}

core::PointCloud LidarMapSource::update(const MapSourceInput& input, core::Rng& rng) {
  if (input.scene == nullptr) throw std::invalid_argument("LidarMapSource: no scene");
  const double period = lidar_.config().scan_period_s();
  if (!last_stamp_s_ || input.time_s + kTimeEpsilon >= *last_stamp_s_ + period) {
    // A scan covering (time - period, time]: started at the previous stamp (or one period ago
    // at the first tick, when the robot is taken to have been still).
    const double start = last_stamp_s_ ? *last_stamp_s_ : input.time_s - period;
    const Pose& X_start = last_stamp_s_ ? X_WR_last_ : input.X_WR;
    cloud_ = lidar_.config().rolling_shutter
                 ? lidar_.scan(*input.scene, X_start, input.X_WR, start, rng)
                 : lidar_.scan(*input.scene, input.X_WR, start, rng);
    last_stamp_s_ = cloud_.stamp_s;
    X_WR_last_ = input.X_WR;
  }
  return cloud_;
}

// ---- lidar_accumulated ---------------------------------------------------------------------

AccumulatedLidarMapSource::AccumulatedLidarMapSource(Lidar lidar, const AccumulationConfig& config)
    : lidar_(std::move(lidar)), config_(config) {}

void AccumulatedLidarMapSource::advance_odometry(const Pose& X_WR, core::Rng& rng) {
  if (!X_WR_prev_) {
    X_OR_ = X_WR;  // the odometry frame O starts coincident with W
    X_WR_prev_ = X_WR;
    return;
  }
  // The true increment in the previous R frame, corrupted as wheel/track odometry would be.
  Pose delta = X_WR_prev_->inverse() * X_WR;
  const OdometryDriftConfig& d = config_.drift;
  const double distance = delta.translation().head<2>().norm();
  const double root = std::sqrt(distance);
  // Draw every time so the stream does not depend on which terms are zero.
  const double nx = rng.normal(), ny = rng.normal(), nyaw = rng.normal();
  delta.translation() *= 1.0 + d.scale_error;
  delta.translation().x() += d.position_noise_m_per_sqrt_m * root * nx;
  delta.translation().y() += d.position_noise_m_per_sqrt_m * root * ny;
  const double yaw_error =
      d.yaw_bias_rad_per_m * distance + d.yaw_noise_rad_per_sqrt_m * root * nyaw;
  delta.linear() = core::rot_z(yaw_error) * delta.linear();
  X_OR_ = X_OR_ * delta;
  X_WR_prev_ = X_WR;
}

core::PointCloud AccumulatedLidarMapSource::update(const MapSourceInput& input, core::Rng& rng) {
  if (input.scene == nullptr) throw std::invalid_argument("AccumulatedLidarMapSource: no scene");
  advance_odometry(input.X_WR, rng);
  const double period = lidar_.config().scan_period_s();
  const bool rolling = lidar_.config().rolling_shutter;
  if (!last_stamp_s_ || input.time_s + kTimeEpsilon >= *last_stamp_s_ + period) {
    const bool first = !last_stamp_s_;
    const double start = first ? input.time_s - period : *last_stamp_s_;
    const Pose X_WR_start = first ? input.X_WR : X_WR_scan_start_;
    const Pose X_OR_start = first ? X_OR_ : X_OR_scan_start_;
    core::PointCloud scan = rolling ? lidar_.scan(*input.scene, X_WR_start, input.X_WR, start, rng)
                                    : lidar_.scan(*input.scene, input.X_WR, start, rng);
    // Place each point in O with the odometry pose at its time (de-skewing a rolling-shutter
    // scan the way a real accumulator does, with odometry, not ground truth).
    StoredScan stored;
    stored.start_s = start;
    stored.points_O.reserve(scan.points_R.size());
    stored.time_s.reserve(scan.points_R.size());
    const double crop2 = config_.crop_radius_m * config_.crop_radius_m;
    // The points of one firing share a time: interpolate once per firing, not per point.
    Pose X_OR_t = X_OR_;
    double pose_time_s = std::numeric_limits<double>::quiet_NaN();
    for (size_t i = 0; i < scan.points_R.size(); ++i) {
      if (scan.points_R[i].head<2>().squaredNorm() > crop2) continue;
      if (rolling && !(scan.time_s[i] == pose_time_s)) {
        pose_time_s = scan.time_s[i];
        X_OR_t = interpolate_pose(X_OR_start, X_OR_, pose_time_s / period);
      }
      stored.points_O.push_back(X_OR_t * scan.points_R[i]);
      stored.time_s.push_back(start + scan.time_s[i]);
    }
    if (config_.voxel_size_m > 0.0) {
      voxels_.expire(input.time_s - config_.horizon_s - kTimeEpsilon);  // once per scan
    }
    store(std::move(stored));
    last_stamp_s_ = scan.stamp_s;
    X_WR_scan_start_ = input.X_WR;
    X_OR_scan_start_ = X_OR_;
  }
  const double expiry_s = input.time_s - config_.horizon_s - kTimeEpsilon;
  core::PointCloud cloud;
  cloud.stamp_s = last_stamp_s_.value_or(input.time_s);
  const Pose X_RO = X_OR_.inverse();
  const double crop2 = config_.crop_radius_m * config_.crop_radius_m;
  if (config_.voxel_size_m > 0.0) {
    // Voxels older than the horizon are skipped here and dropped when the next scan is stored.
    double oldest = input.time_s;
    cloud.points_R.reserve(voxels_.size());
    cloud.time_s.reserve(voxels_.size());
    for (const VoxelTable::Entry& voxel : voxels_.entries()) {
      if (voxel.time_s < expiry_s) continue;
      oldest = std::min(oldest, voxel.time_s);
      const Vec3 p_R = X_RO * voxel.p_O;
      if (p_R.head<2>().squaredNorm() > crop2) continue;
      cloud.points_R.push_back(p_R);
      cloud.time_s.push_back(voxel.time_s);
    }
    for (double& t : cloud.time_s) t -= oldest;
    return cloud;
  }
  // Forget scans whose newest point is older than the horizon.
  while (!scans_.empty() && scans_.front().start_s + period < expiry_s) scans_.pop_front();
  size_t total = 0;
  for (const StoredScan& s : scans_) total += s.points_O.size();
  cloud.points_R.reserve(total);
  cloud.time_s.reserve(total);
  const double oldest = scans_.empty() ? input.time_s : scans_.front().start_s;
  for (const StoredScan& s : scans_) {
    for (size_t i = 0; i < s.points_O.size(); ++i) {
      const Vec3 p_R = X_RO * s.points_O[i];
      if (p_R.head<2>().squaredNorm() > crop2) continue;
      cloud.points_R.push_back(p_R);
      cloud.time_s.push_back(s.time_s[i] - oldest);
    }
  }
  return cloud;
}

void AccumulatedLidarMapSource::store(StoredScan scan) {
  if (config_.voxel_size_m <= 0.0) {
    scans_.push_back(std::move(scan));
    return;
  }
  // 21 bits per axis (±1 048 576 voxels: ±21 km at 0.02 m), offset to be non-negative.
  const double inverse = 1.0 / config_.voxel_size_m;
  constexpr int64_t kOffset = int64_t{1} << 20;
  constexpr int64_t kMask = (int64_t{1} << 21) - 1;
  for (size_t i = 0; i < scan.points_O.size(); ++i) {
    const Vec3& p = scan.points_O[i];
    // A point beyond the key's range (or not finite) is dropped before any integer cast.
    if (!((p * inverse).cwiseAbs().maxCoeff() < static_cast<double>(kOffset))) continue;
    uint64_t key = 0;
    for (int k = 0; k < 3; ++k) {
      const int64_t index = static_cast<int64_t>(std::floor(p(k) * inverse)) + kOffset;
      key = (key << 21) | static_cast<uint64_t>(index & kMask);
    }
    voxels_.insert(key | (uint64_t{1} << 63), p, scan.time_s[i]);  // the newest point wins
  }
}

// ---- voxel table ---------------------------------------------------------------------------

namespace {
size_t home_slot(uint64_t key, int log2_capacity) {
  return static_cast<size_t>((key * 0x9E3779B97F4A7C15ull) >> (64 - log2_capacity));
}
}  // namespace

size_t VoxelTable::find(uint64_t key) const {
  const size_t mask = index_.size() - 1;
  size_t i = home_slot(key, log2_capacity_);
  while (index_[i].key != 0 && index_[i].key != key) i = (i + 1) & mask;
  return i;
}

void VoxelTable::grow() {
  log2_capacity_ = std::max(16, log2_capacity_ + 1);
  index_.assign(size_t{1} << log2_capacity_, Slot{});
  for (size_t e = 0; e < entries_.size(); ++e) {
    index_[find(entries_[e].key)] = Slot{entries_[e].key, static_cast<uint32_t>(e)};
  }
}

void VoxelTable::insert(uint64_t key, const core::Vec3& p_O, double time_s) {
  if (2 * (entries_.size() + 1) > index_.size()) grow();  // keep the load under 1/2
  Slot& slot = index_[find(key)];
  if (slot.key == key) {
    entries_[slot.entry].p_O = p_O;
    entries_[slot.entry].time_s = time_s;
    return;
  }
  slot = Slot{key, static_cast<uint32_t>(entries_.size())};
  entries_.push_back(Entry{key, p_O, time_s});
}

void VoxelTable::erase_slot(size_t hole) {
  // Backward-shift deletion: a later slot of the chain moves into the hole when the hole lies
  // on its probe path (between its home slot and itself), so every chain stays unbroken.
  const size_t mask = index_.size() - 1;
  for (size_t j = (hole + 1) & mask; index_[j].key != 0; j = (j + 1) & mask) {
    const size_t home = home_slot(index_[j].key, log2_capacity_);
    if (((j - home) & mask) >= ((j - hole) & mask)) {
      index_[hole] = index_[j];
      hole = j;
    }
  }
  index_[hole] = Slot{};
}

void VoxelTable::expire(double expiry_s) {
  size_t e = 0;
  while (e < entries_.size()) {
    if (entries_[e].time_s >= expiry_s) {
      ++e;
      continue;
    }
    erase_slot(find(entries_[e].key));
    if (e + 1 < entries_.size()) {
      entries_[e] = entries_.back();
      index_[find(entries_[e].key)].entry = static_cast<uint32_t>(e);
    }
    entries_.pop_back();  // entry e is now the moved one, checked next
  }
}

std::unique_ptr<MapSource> make_map_source(const MapSourceConfig& config, const Lidar& lidar,
                                           HeightFunction height_W) {
  switch (config.type) {
    case MapSourceType::kOracle:
      return std::make_unique<OracleMapSource>(config.oracle, std::move(height_W));
    case MapSourceType::kLidar:
      return std::make_unique<LidarMapSource>(lidar);
    case MapSourceType::kLidarAccumulated:
      return std::make_unique<AccumulatedLidarMapSource>(lidar, config.accumulation);
  }
  throw std::logic_error("make_map_source: unknown type");
}

}  // namespace crawlbench::sensors
