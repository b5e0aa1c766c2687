#include "sensors/imu.hpp"

namespace crawlbench::sensors {

using core::Range;

ImuConfig read_imu_config(const core::ConfigNode& node) {
  node.allow("kind");
  ImuConfig c;
  node.read_degrees("angle_noise_stddev_deg", c.angle_noise_stddev_rad, Range::closed(0.0, 11.459));
  node.read_degrees("rate_noise_stddev_deg_s", c.rate_noise_stddev_rad_s,
                    Range::closed(0.0, 57.29));
  node.read_degrees("roll_bias_deg", c.roll_bias_rad, Range::closed(-11.459, 11.459));
  node.read_degrees("pitch_bias_deg", c.pitch_bias_rad, Range::closed(-11.459, 11.459));
  if (node.has("rate_bias_deg_s")) {
    std::vector<double> bias_deg;
    node.read("rate_bias_deg_s", bias_deg, Range::closed(-57.29, 57.29), 3);
    if (bias_deg.size() == 3) {
      c.rate_bias_rad_s = core::Vec3(bias_deg[0], bias_deg[1], bias_deg[2]) * (core::kPi / 180.0);
    }
  }
  node.read_degrees("angle_bias_stddev_deg", c.angle_bias_stddev_rad, Range::closed(0.0, 11.459));
  node.read_degrees("rate_bias_stddev_deg_s", c.rate_bias_stddev_rad_s, Range::closed(0.0, 57.29));
  return c;
}

Imu::Imu(const ImuConfig& config, core::Rng& rng)
    : config_(config),
      roll_bias_rad_(config.roll_bias_rad),
      pitch_bias_rad_(config.pitch_bias_rad),
      rate_bias_rad_s_(config.rate_bias_rad_s) {
  // Always draw, so the noise stream that follows does not depend on which σ are zero.
  const double roll = rng.normal(), pitch = rng.normal();
  const core::Vec3 rate(rng.normal(), rng.normal(), rng.normal());
  roll_bias_rad_ += config.angle_bias_stddev_rad * roll;
  pitch_bias_rad_ += config.angle_bias_stddev_rad * pitch;
  rate_bias_rad_s_ += config.rate_bias_stddev_rad_s * rate;
}

ImuReading Imu::read(const core::Pose& X_WR, const core::Vec3& omega_W, double time_s,
                     core::Rng& rng) const {
  const core::RollPitchYaw rpy = core::rpy_from_rotation(X_WR.linear());
  ImuReading r;
  r.stamp_s = time_s;
  r.roll_rad = rpy.roll + roll_bias_rad_ + config_.angle_noise_stddev_rad * rng.normal();
  r.pitch_rad = rpy.pitch + pitch_bias_rad_ + config_.angle_noise_stddev_rad * rng.normal();
  const core::Vec3 noise(rng.normal(), rng.normal(), rng.normal());
  r.omega_R = X_WR.linear().transpose() * omega_W + rate_bias_rad_s_ +
              config_.rate_noise_stddev_rad_s * noise;
  return r;
}

}  // namespace crawlbench::sensors
