#pragma once
/// A body-mounted IMU as the controller sees it: roll and pitch of the robot frame R (gravity
/// referenced, as an attitude filter delivers them) and the body rates, with configurable white
/// noise and bias. Kanazawa et al. 2025 §3 use roll and pitch from the IMU.

#include "core/config_reader.hpp"
#include "core/frames.hpp"
#include "core/rng.hpp"

namespace crawlbench::sensors {

struct ImuConfig {
  double angle_noise_stddev_rad = 0.0;   ///< white noise σ on roll and pitch, rad, in [0, 0.2]
  double rate_noise_stddev_rad_s = 0.0;  ///< white noise σ on each body rate, rad/s, in [0, 1]
  double roll_bias_rad = 0.0;            ///< constant roll offset, rad, in [-0.2, 0.2]
  double pitch_bias_rad = 0.0;           ///< constant pitch offset, rad, in [-0.2, 0.2]
  core::Vec3 rate_bias_rad_s = core::Vec3::Zero();  ///< constant rate offsets (R axes), rad/s
  /// σ of a per-trial random angle bias drawn once when the IMU is made, rad, in [0, 0.2]
  /// (mounting error / filter offset; a different one per trial seed).
  double angle_bias_stddev_rad = 0.0;
  double rate_bias_stddev_rad_s = 0.0;  ///< σ of a per-trial random rate bias, rad/s, in [0, 1]
};

/// Reads a `kind: imu` block. Keys (degrees at the boundary): angle_noise_stddev_deg,
/// rate_noise_stddev_deg_s, roll_bias_deg, pitch_bias_deg, rate_bias_deg_s ([x, y, z]),
/// angle_bias_stddev_deg, rate_bias_stddev_deg_s.
ImuConfig read_imu_config(const core::ConfigNode& node);

/// One IMU sample.
struct ImuReading {
  double roll_rad = 0.0;                    ///< roll of R (Rz·Ry·Rx convention), rad
  double pitch_rad = 0.0;                   ///< pitch of R, rad (positive nose down, REP 103)
  core::Vec3 omega_R = core::Vec3::Zero();  ///< angular velocity of R in W, expressed in R, rad/s
  double stamp_s = 0.0;                     ///< simulation time of the sample, s
};

class Imu {
 public:
  /// Draws this trial's random biases from `rng`.
  Imu(const ImuConfig& config, core::Rng& rng);

  /// A sample for the robot at X_WR turning at omega_W (angular velocity, expressed in W,
  /// rad/s). `rng` draws the white noise.
  ImuReading read(const core::Pose& X_WR, const core::Vec3& omega_W, double time_s,
                  core::Rng& rng) const;

  const ImuConfig& config() const { return config_; }
  double roll_bias_rad() const { return roll_bias_rad_; }
  double pitch_bias_rad() const { return pitch_bias_rad_; }
  const core::Vec3& rate_bias_rad_s() const { return rate_bias_rad_s_; }

 private:
  ImuConfig config_;
  double roll_bias_rad_;  // configured + drawn
  double pitch_bias_rad_;
  core::Vec3 rate_bias_rad_s_;
};

}  // namespace crawlbench::sensors
