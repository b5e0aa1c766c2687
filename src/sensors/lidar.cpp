#include "sensors/lidar.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace crawlbench::sensors {
namespace {

constexpr int kPacket = 16;  // rays per rtcIntersect16 call

// Low-discrepancy R2 sequence (Roberts 2018): the generalised golden ratio of dimension 2.
constexpr double kPlastic = 1.32471795724474602596;
constexpr double kR2a = 1.0 / kPlastic;
constexpr double kR2b = 1.0 / (kPlastic * kPlastic);

struct PoseF {
  float R[9];  // row-major rotation L -> W
  float o[3];  // origin of L in W
};

PoseF to_float(const core::Pose& X_WL) {
  PoseF p;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p.R[3 * r + c] = static_cast<float>(X_WL.linear()(r, c));
    p.o[r] = static_cast<float>(X_WL.translation()(r));
  }
  return p;
}

}  // namespace

core::Pose interpolate_pose(const core::Pose& a, const core::Pose& b, double s) {
  const Eigen::Quaterniond qa(a.linear());
  const Eigen::Quaterniond qb(b.linear());
  core::Pose X = core::Pose::Identity();
  X.linear() = qa.slerp(s, qb).toRotationMatrix();
  X.translation() = (1.0 - s) * a.translation() + s * b.translation();
  return X;
}

Lidar::Lidar(LidarConfig config, const core::Pose& X_RL) : config_(std::move(config)), X_RL_(X_RL) {
  validate(config_);
  // The mast (mount_offset_m) shifts the sensor along R's axes.
  X_RL_.translation() +=
      core::Vec3(config_.mount_offset_m[0], config_.mount_offset_m[1], config_.mount_offset_m[2]);
  if (config_.pattern == ScanPattern::kSpinning) {
    // Column-major order (all channels of a column, then the next column): a column fires at
    // once, so consecutive rays share a time and a pose, and packets of them are coherent.
    const int columns = config_.columns();
    const auto& elevations = config_.channel_elevations_rad;
    const size_t n = static_cast<size_t>(columns) * elevations.size();
    spinning_.x.resize(n);
    spinning_.y.resize(n);
    spinning_.z.resize(n);
    spinning_.t.resize(n);
    size_t i = 0;
    for (int c = 0; c < columns; ++c) {
      const double azimuth = 2.0 * core::kPi * c / columns;
      const double t = config_.scan_period_s() * c / columns;
      for (double elevation : elevations) {
        spinning_.x[i] = static_cast<float>(std::cos(elevation) * std::cos(azimuth));
        spinning_.y[i] = static_cast<float>(std::cos(elevation) * std::sin(azimuth));
        spinning_.z[i] = static_cast<float>(std::sin(elevation));
        spinning_.t[i] = static_cast<float>(t);
        ++i;
      }
    }
  }
}

void Lidar::fill_non_repetitive(double time_s, Pattern& out) const {
  // Points spread uniformly over the band of the sphere between the elevation limits, in the
  // order of a low-discrepancy sequence that continues from scan to scan, so each scan covers
  // different directions and the coverage grows with integration time, as with a Livox. The
  // sequence index is a function of the scan's start time only (deterministic).
  const int n = config_.rays_per_scan();
  const int64_t scan_index = std::llround(time_s * config_.rotation_rate_hz);
  const double base = static_cast<double>(scan_index) * n;
  const double s_lo = std::sin(config_.min_elevation_rad);
  const double s_hi = std::sin(config_.max_elevation_rad);
  out.x.resize(n);
  out.y.resize(n);
  out.z.resize(n);
  out.t.resize(n);
  for (int i = 0; i < n; ++i) {
    const double k = base + i;
    const double u = std::fmod(0.5 + kR2a * k, 1.0);
    const double v = std::fmod(0.5 + kR2b * k, 1.0);
    const double azimuth = 2.0 * core::kPi * u;
    const double sin_el = s_lo + (s_hi - s_lo) * v;
    const double cos_el = std::sqrt(std::max(0.0, 1.0 - sin_el * sin_el));
    out.x[i] = static_cast<float>(cos_el * std::cos(azimuth));
    out.y[i] = static_cast<float>(cos_el * std::sin(azimuth));
    out.z[i] = static_cast<float>(sin_el);
    out.t[i] = static_cast<float>(config_.scan_period_s() * i / n);
  }
}

void Lidar::pattern(double time_s, std::vector<core::Vec3>& dirs_L,
                    std::vector<double>& times) const {
  Pattern local;
  const Pattern* p = &spinning_;
  if (config_.pattern == ScanPattern::kNonRepetitive) {
    fill_non_repetitive(time_s, local);
    p = &local;
  }
  dirs_L.resize(p->x.size());
  times.resize(p->x.size());
  for (size_t i = 0; i < p->x.size(); ++i) {
    dirs_L[i] = core::Vec3(p->x[i], p->y[i], p->z[i]);
    times[i] = p->t[i];
  }
}

core::PointCloud Lidar::scan(const RayScene& scene, const core::Pose& X_WR, double time_s,
                             core::Rng& rng, ScanCounts* counts) const {
  return scan(scene, X_WR, X_WR, time_s, rng, counts);
}

core::PointCloud Lidar::scan(const RayScene& scene, const core::Pose& X_WR_start,
                             const core::Pose& X_WR_end, double time_s, core::Rng& rng,
                             ScanCounts* counts) const {
  scene.require_committed();
  ScopedFlushDenormals flush_denormals;

  Pattern local;
  const Pattern* pattern = &spinning_;
  if (config_.pattern == ScanPattern::kNonRepetitive) {
    fill_non_repetitive(time_s, local);
    pattern = &local;
  }
  const size_t n = pattern->x.size();
  const double period = config_.scan_period_s();
  const bool rolling = config_.rolling_shutter;

  const LidarConfig& c = config_;
  const float max_range = static_cast<float>(c.max_range_m);
  const double jitter = c.angular_jitter_stddev_rad;
  const double noise = c.range_noise_stddev_m;
  const bool range_dropout =
      c.dropout_at_max_range > 0.0 && c.range_dropout_start_m < c.max_range_m;
  const double dropout_slope = range_dropout ? (c.dropout_at_max_range - c.dropout_probability) /
                                                   (c.max_range_m - c.range_dropout_start_m)
                                             : 0.0;
  const bool any_dropout = c.dropout_probability > 0.0 || range_dropout;
  const Eigen::Matrix3d R_RL = X_RL_.linear();
  const core::Vec3 p_RL = X_RL_.translation();

  core::PointCloud cloud;
  cloud.stamp_s = time_s + period;
  cloud.points_R.reserve(n);
  cloud.time_s.reserve(n);
  ScanCounts local_counts;
  local_counts.rays = static_cast<int>(n);
  // Per ray: the measured range, NaN without a return (the filter needs the whole scan).
  // Reused per thread: 0.5 MB a scan, which malloc would map afresh (page faults) each time.
  thread_local std::vector<double> ranges, filtered;
  ranges.assign(n, std::numeric_limits<double>::quiet_NaN());

  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  // Rays of a packet share an origin and fan out from it: tell Embree they are coherent.
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  RTCRayHit16 packet;
  alignas(64) int valid[kPacket];

  PoseF X = to_float(X_WR_start * X_RL_);
  for (size_t base = 0; base < n; base += kPacket) {
    const int count = static_cast<int>(std::min<size_t>(kPacket, n - base));
    if (rolling) {
      // One pose per packet (rays of a packet fire within one column, or within 80 µs for
      // the non-repetitive pattern: sub-millimetre at crawler speeds).
      const double s = std::clamp(static_cast<double>(pattern->t[base]) / period, 0.0, 1.0);
      X = to_float(interpolate_pose(X_WR_start, X_WR_end, s) * X_RL_);
    }
    for (int j = 0; j < kPacket; ++j) {
      if (j >= count) {
        valid[j] = 0;
        continue;
      }
      const size_t i = base + j;
      float dx = pattern->x[i], dy = pattern->y[i], dz = pattern->z[i];
      if (jitter > 0.0) {
        // Perturb the true beam by small rotations about two axes normal to it.
        const double horizontal = std::sqrt(double(dx) * dx + double(dy) * dy);
        double ax = 0.0, ay = 1.0;  // azimuth tangent
        if (horizontal > 1e-9) {
          ax = -dy / horizontal;
          ay = dx / horizontal;
        }
        // elevation tangent = d × azimuth tangent
        const double ex = -dz * ay, ey = dz * ax, ez = dx * ay - dy * ax;
        const double a = jitter * rng.normal();
        const double e = jitter * rng.normal();
        double jx = dx + a * ax + e * ex, jy = dy + a * ay + e * ey, jz = dz + e * ez;
        const double norm = std::sqrt(jx * jx + jy * jy + jz * jz);
        dx = static_cast<float>(jx / norm);
        dy = static_cast<float>(jy / norm);
        dz = static_cast<float>(jz / norm);
      }
      valid[j] = -1;
      packet.ray.org_x[j] = X.o[0];
      packet.ray.org_y[j] = X.o[1];
      packet.ray.org_z[j] = X.o[2];
      packet.ray.dir_x[j] = X.R[0] * dx + X.R[1] * dy + X.R[2] * dz;
      packet.ray.dir_y[j] = X.R[3] * dx + X.R[4] * dy + X.R[5] * dz;
      packet.ray.dir_z[j] = X.R[6] * dx + X.R[7] * dy + X.R[8] * dz;
      packet.ray.tnear[j] = 0.0f;
      packet.ray.tfar[j] = max_range;
      packet.ray.time[j] = 0.0f;
      packet.ray.mask[j] = std::numeric_limits<unsigned int>::max();
      packet.ray.id[j] = static_cast<unsigned int>(j);
      packet.ray.flags[j] = 0;
      packet.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, scene.handle(), &context, &packet);
    for (int j = 0; j < count; ++j) {
      if (packet.hit.geomID[j] == RTC_INVALID_GEOMETRY_ID) continue;
      ++local_counts.hits;
      const unsigned int inst = packet.hit.instID[0][j];
      if (scene.kind_of_instance(inst) == BodyKind::kRobotLink) {
        ++local_counts.self_hits;
        if (c.drop_self_returns) {
          ++local_counts.dropped;
          continue;
        }
      }
      const double true_range = packet.ray.tfar[j];
      if (any_dropout) {
        double p = c.dropout_probability;
        if (range_dropout && true_range > c.range_dropout_start_m) {
          p += dropout_slope * (true_range - c.range_dropout_start_m);
        }
        if (p > 0.0 && rng.uniform() < p) {
          ++local_counts.dropped;
          continue;
        }
      }
      double range = true_range;
      if (noise > 0.0) range += noise * rng.normal();
      if (range < c.min_range_m || range > c.max_range_m) {
        ++local_counts.dropped;
        continue;
      }
      ranges[base + j] = range;
    }
  }
  if (c.range_median_columns > 1) {
    median_filter_ranges(ranges, static_cast<int>(c.channel_elevations_rad.size()),
                         c.range_median_columns, c.range_median_gate_m, filtered);
    ranges.swap(filtered);
  }
  // Reported along the nominal direction, as an encoder would (jitter moved the beam only).
  for (size_t i = 0; i < n; ++i) {
    const double range = ranges[i];
    if (std::isnan(range)) continue;
    const core::Vec3 p_L(range * pattern->x[i], range * pattern->y[i], range * pattern->z[i]);
    cloud.points_R.push_back(R_RL * p_L + p_RL);
    cloud.time_s.push_back(pattern->t[i]);
  }
  if (counts != nullptr) *counts = local_counts;
  return cloud;
}

namespace {
// Median of values[0, n), already in ascending order; the mean of the middle two for an even n.
double median_of_sorted(const double* values, int n) {
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// Insertion sort: n is at most kMaxRangeMedianColumns.
void sort_small(double* values, int n) {
  for (int i = 1; i < n; ++i) {
    const double v = values[i];
    int k = i;
    for (; k > 0 && values[k - 1] > v; --k) values[k] = values[k - 1];
    values[k] = v;
  }
}
}  // namespace

void median_filter_ranges(const std::vector<double>& ranges, int channels, int columns_window,
                          double gate_m, std::vector<double>& out) {
  out = ranges;
  if (channels < 1 || columns_window <= 1) return;
  const int columns = static_cast<int>(ranges.size()) / channels;
  const int half = std::min(columns_window, kMaxRangeMedianColumns) / 2;
  std::array<double, kMaxRangeMedianColumns> window{};
  for (int column = 0; column < columns; ++column) {
    for (int channel = 0; channel < channels; ++channel) {
      const double own = ranges[static_cast<size_t>(column) * channels + channel];
      if (std::isnan(own)) continue;
      int n = 0;
      for (int d = -half; d <= half; ++d) {
        const int neighbour = (column + d + columns) % columns;  // the azimuth wraps around
        const double r = ranges[static_cast<size_t>(neighbour) * channels + channel];
        if (!std::isnan(r)) window[n++] = r;
      }
      sort_small(window.data(), n);
      const double majority = median_of_sorted(window.data(), n);
      // The surface the ray is on: the window's majority if the ray lies within the gate of
      // it, else the rays within the gate of its own range (the minority side of a depth
      // edge), else — it alone — an outlier, which gets the majority. The rays within the
      // gate of a value are a contiguous run of the sorted window.
      const bool on_majority = std::abs(own - majority) <= gate_m;
      const double centre = on_majority ? majority : own;
      int lo = 0;
      while (lo < n && !(std::abs(window[lo] - centre) <= gate_m)) ++lo;
      int hi = lo;
      while (hi < n && std::abs(window[hi] - centre) <= gate_m) ++hi;
      const int m = hi - lo;
      out[static_cast<size_t>(column) * channels + channel] =
          m > 1 || on_majority ? median_of_sorted(window.data() + lo, m) : majority;
    }
  }
}

}  // namespace crawlbench::sensors
