#include "batch/compute.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/statistics.hpp"

namespace crawlbench::batch {

using core::percentile;

namespace {

using nlohmann::json;
using SteadyClock = std::chrono::steady_clock;

// The calibration kernel's fixed input and sizes. Frozen: changing any of them changes what a
// calibration measures, and every normalised tick time with it.
constexpr int kCloudPoints = 6000;
constexpr double kCellM = 0.02;
constexpr int kCellsX = 100;        // 2.0 m
constexpr int kCellsY = 60;         // 1.2 m
constexpr int kDilationRadius = 4;  // a 9 x 9 window
constexpr int kRaySearches = 200;
constexpr int kRayCells = 50;

struct CloudPoint {
  double x, y, z;
};

/// A 6,000-point cloud of a 0.2 m step under a 2.0 x 1.2 m patch, with 5 mm of roughness.
/// Its own generator (a 64-bit LCG, Knuth's MMIX constants), not core::Rng: the yardstick
/// must not move when the project's streams do.
const std::vector<CloudPoint>& calibration_cloud() {
  static const std::vector<CloudPoint> cloud = [] {
    std::vector<CloudPoint> points;
    points.reserve(kCloudPoints);
    uint64_t state = 0x243f6a8885a308d3ULL;
    const auto uniform = [&state] {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      return static_cast<double>(state >> 11) * 0x1.0p-53;
    };
    for (int i = 0; i < kCloudPoints; ++i) {
      const double x = 2.0 * uniform();
      const double y = 1.2 * uniform() - 0.6;
      const double z = (x > 1.0 ? 0.2 : 0.0) + 0.005 * (uniform() - 0.5);
      points.push_back({x, y, z});
    }
    return points;
  }();
  return cloud;
}

/// One repetition of the workload; returns a checksum so that nothing is optimised away.
double calibration_kernel(std::vector<double>& grid, std::vector<double>& dilated) {
  constexpr double kNone = -std::numeric_limits<double>::infinity();
  std::fill(grid.begin(), grid.end(), kNone);
  for (const CloudPoint& p : calibration_cloud()) {
    const int i = static_cast<int>(p.x / kCellM);
    const int j = static_cast<int>((p.y + 0.6) / kCellM);
    if (i < 0 || i >= kCellsX || j < 0 || j >= kCellsY) continue;
    double& cell = grid[static_cast<size_t>(i) * kCellsY + j];
    cell = std::max(cell, p.z);
  }
  for (int i = 0; i < kCellsX; ++i) {
    for (int j = 0; j < kCellsY; ++j) {
      double best = kNone;
      for (int di = -kDilationRadius; di <= kDilationRadius; ++di) {
        const int a = i + di;
        if (a < 0 || a >= kCellsX) continue;
        for (int dj = -kDilationRadius; dj <= kDilationRadius; ++dj) {
          const int b = j + dj;
          if (b < 0 || b >= kCellsY) continue;
          best = std::max(best, grid[static_cast<size_t>(a) * kCellsY + b]);
        }
      }
      dilated[static_cast<size_t>(i) * kCellsY + j] = best;
    }
  }
  double checksum = 0.0;
  for (int k = 0; k < kRaySearches; ++k) {
    const double heading = 2.0 * 3.14159265358979323846 * k / kRaySearches;
    const double c = std::cos(heading), s = std::sin(heading);
    double highest = kNone;
    for (int step = 0; step < kRayCells; ++step) {
      const int i = kCellsX / 2 + static_cast<int>(std::lround(step * c));
      const int j = kCellsY / 2 + static_cast<int>(std::lround(step * s));
      if (i < 0 || i >= kCellsX || j < 0 || j >= kCellsY) break;
      const double h = dilated[static_cast<size_t>(i) * kCellsY + j];
      if (h > kNone) highest = std::max(highest, std::atan2(h, (step + 1) * kCellM));
    }
    if (highest > kNone) checksum += highest;
  }
  return checksum;
}

double median(const std::vector<double>& v) { return percentile(v, 50).value_or(0.0); }

TickTimeStats stats_of(const std::vector<double>& us) {
  return {percentile(us, 50).value_or(0.0), percentile(us, 99).value_or(0.0),
          percentile(us, 100).value_or(0.0)};
}

json stats_json(const TickTimeStats& s) {
  return {{"p50", s.p50_us}, {"p99", s.p99_us}, {"max", s.max_us}};
}

std::optional<double> positive_number(const json& object, const char* key) {
  if (!object.is_object() || !object.contains(key) || !object[key].is_number()) return std::nullopt;
  const double v = object[key].get<double>();
  if (!std::isfinite(v) || v < 0.0) return std::nullopt;
  return v;
}

}  // namespace

double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::optional<double> process_cpu_s(int pid) {
  clockid_t clock{};
  if (pid <= 0 || clock_getcpuclockid(pid, &clock) != 0) return std::nullopt;
  timespec t{};
  if (clock_gettime(clock, &t) != 0) return std::nullopt;
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct CalibrationSampler::Buffers {
  std::vector<double> grid = std::vector<double>(static_cast<size_t>(kCellsX) * kCellsY);
  std::vector<double> dilated = std::vector<double>(grid.size());
  volatile double sink = 0.0;
};

CalibrationSampler::CalibrationSampler(int at_start, int every_ticks)
    : buffers_(std::make_unique<Buffers>()), every_ticks_(std::max(1, every_ticks)) {
  calibration_kernel(buffers_->grid, buffers_->dilated);  // the cloud and the caches, untimed
  for (int r = 0; r < std::max(1, at_start); ++r) sample();
}

CalibrationSampler::~CalibrationSampler() = default;

void CalibrationSampler::sample() {
  const double cpu0 = thread_cpu_s();
  const auto wall0 = SteadyClock::now();
  buffers_->sink = buffers_->sink + calibration_kernel(buffers_->grid, buffers_->dilated);
  wall_us_.push_back(std::chrono::duration<double, std::micro>(SteadyClock::now() - wall0).count());
  cpu_us_.push_back(1e6 * (thread_cpu_s() - cpu0));
}

void CalibrationSampler::after_tick() {
  if (++ticks_ % every_ticks_ == 0) sample();
}

Calibration CalibrationSampler::result() const { return {median(cpu_us_), median(wall_us_)}; }

Calibration measure_calibration(int repetitions) {
  return CalibrationSampler(std::max(1, repetitions)).result();
}

TickTimer::TickTimer(size_t expected_ticks) {
  cpu_us_.reserve(expected_ticks);
  wall_us_.reserve(expected_ticks);
}

void TickTimer::add(double cpu_s, double wall_s) {
  cpu_us_.push_back(1e6 * std::max(0.0, cpu_s));
  wall_us_.push_back(1e6 * std::max(0.0, wall_s));
}

std::optional<ControllerCompute> TickTimer::summary(const Calibration& calibration,
                                                    bool includes_child_cpu,
                                                    double trial_cpu_s) const {
  if (cpu_us_.empty()) return std::nullopt;
  ControllerCompute c;
  c.ticks = cpu_us_.size();
  c.tick_cpu = stats_of(cpu_us_);
  c.tick_wall = stats_of(wall_us_);
  c.includes_child_cpu = includes_child_cpu;
  c.calibration = calibration;
  c.trial_cpu_s = trial_cpu_s;
  return c;
}

json compute_json(const std::optional<ControllerCompute>& compute) {
  if (!compute) return nullptr;
  return {{"ticks", compute->ticks},
          {"tick_cpu_us", stats_json(compute->tick_cpu)},
          {"tick_wall_us", stats_json(compute->tick_wall)},
          {"includes_child_cpu", compute->includes_child_cpu},
          {"calibration_cpu_us", compute->calibration.cpu_us},
          {"calibration_wall_us", compute->calibration.wall_us},
          {"trial_cpu_s", compute->trial_cpu_s}};
}

std::optional<TrialCompute> trial_compute(const json& record) {
  if (!record.is_object() || !record.contains("compute")) return std::nullopt;
  const json& c = record["compute"];
  if (!c.is_object() || !c.contains("tick_cpu_us") || !c.contains("tick_wall_us")) {
    return std::nullopt;
  }
  const auto p50 = positive_number(c["tick_cpu_us"], "p50");
  const auto p99 = positive_number(c["tick_cpu_us"], "p99");
  const auto max = positive_number(c["tick_cpu_us"], "max");
  const auto wall_p99 = positive_number(c["tick_wall_us"], "p99");
  const auto cal_cpu = positive_number(c, "calibration_cpu_us");
  const auto cal_wall = positive_number(c, "calibration_wall_us");
  const auto trial_cpu = positive_number(c, "trial_cpu_s");
  if (!p50 || !p99 || !max || !wall_p99 || !cal_cpu || !cal_wall || !trial_cpu) {
    return std::nullopt;
  }
  if (*cal_cpu <= 0.0 || *cal_wall <= 0.0) return std::nullopt;
  return TrialCompute{*p50, *p99, *max, *wall_p99, *cal_cpu, *cal_wall, *trial_cpu};
}

}  // namespace crawlbench::batch
