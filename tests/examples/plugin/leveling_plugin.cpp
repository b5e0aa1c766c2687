// An example crawlbench controller plugin: flippers that level the body from the IMU alone.
// It is the rule of the built-in `imu_leveling` baseline (src/control/baselines.hpp), written
// again against the public header only, so that tests/hosting/plugin_example_test.cpp can check
// that this plugin and the built-in give the same trial records:
//   dθ_f/dt = gain·(−σ_f·pitch' + λ_f·roll') − leak·(θ_f − nominal),
// σ_f = +1 front / −1 rear, λ_f = +1 left / −1 right, pitch' and roll' the IMU angles with a
// deadband, θ_f clamped to ±joint_limit.
//
// `burn_iterations` (default 0) adds a fixed amount of arithmetic to every tick without
// changing its output: the tests of the compute gate (issue 22) use it to make a controller
// slower by a chosen factor. Work, not a timed wait, so that its cost scales with the machine
// as a real controller's does.

#include <algorithm>
#include <cmath>
#include <crawlbench/controller.hpp>
#include <cstdint>
#include <stdexcept>

namespace {

constexpr double kPi = 3.14159265358979323846;

class LevelingController final : public crawlbench::api::Controller {
 public:
  // Parameters (YAML `params:`), with the built-in's defaults.
  explicit LevelingController(crawlbench::api::Params& params)
      : gain_per_s_(params.number("gain_per_s", 1.5)),
        leak_per_s_(params.number("leak_per_s", 0.2)),
        deadband_rad_(params.number("deadband_deg", 2.0) * kPi / 180.0),
        nominal_rad_(params.number("nominal_deg", 0.0) * kPi / 180.0),
        joint_limit_rad_(params.has("joint_limit_deg")
                             ? params.number("joint_limit_deg", 70.0) * kPi / 180.0
                             : 1.2217304763960306),
        burn_iterations_(params.number("burn_iterations", 0.0)) {
    if (gain_per_s_ < 0 || leak_per_s_ < 0) throw std::invalid_argument("gains must be >= 0");
    if (!(burn_iterations_ >= 0 && burn_iterations_ <= 1e10)) {
      throw std::invalid_argument("burn_iterations must be in [0, 1e10]");
    }
    reset();
  }

  const char* name() const override { return "leveling_plugin"; }

  void reset() override {
    started_ = false;
    last_time_s_ = 0.0;
    for (double& t : targets_) t = nominal_rad_;
  }

  void tick(const crawlbench::api::TickInput& in, crawlbench::api::TickOutput& out) override {
    const double dt = started_ ? std::max(0.0, in.time_s - last_time_s_) : 0.0;
    started_ = true;
    last_time_s_ = in.time_s;
    const double pitch = deadband(in.pitch_rad);
    const double roll = deadband(in.roll_rad);
    for (int i = 0; i < 4; ++i) {
      const bool front = i == crawlbench::api::kLF || i == crawlbench::api::kRF;
      const bool left = i == crawlbench::api::kLF || i == crawlbench::api::kLB;
      const double sigma = front ? 1.0 : -1.0;
      const double side = left ? 1.0 : -1.0;
      const double rate =
          gain_per_s_ * (-sigma * pitch + side * roll) - leak_per_s_ * (targets_[i] - nominal_rad_);
      targets_[i] = std::clamp(targets_[i] + rate * dt, -joint_limit_rad_, joint_limit_rad_);
      out.joint_targets_rad[i] = targets_[i];
    }
    // No belt override and no mode label: out is zeroed, mode null reads as "none".
    burn();
  }

 private:
  double deadband(double x) const {
    if (std::abs(x) <= deadband_rad_) return 0.0;
    return x > 0 ? x - deadband_rad_ : x + deadband_rad_;
  }

  // xorshift64 steps whose sum is stored where the compiler must assume it is read.
  void burn() {
    uint64_t x = 0x9e3779b97f4a7c15ULL;
    double sum = 0.0;
    for (double i = 0; i < burn_iterations_; i += 1.0) {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
      sum += static_cast<double>(x >> 11);
    }
    sink_ = sum;
  }

  double gain_per_s_, leak_per_s_, deadband_rad_, nominal_rad_, joint_limit_rad_;
  double burn_iterations_;
  volatile double sink_ = 0.0;
  bool started_ = false;
  double last_time_s_ = 0.0;
  double targets_[4] = {0, 0, 0, 0};
};

}  // namespace

CRAWLBENCH_EXPORT_CONTROLLER(LevelingController)
