#include "sensors/imu.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace crawlbench::sensors {
namespace {

using core::Vec3;

TEST(Imu, NoiselessReadsRollPitchAndBodyRates) {
  core::Rng rng(1);
  Imu imu(ImuConfig{}, rng);
  const core::Pose X_WR = core::make_pose(Vec3(1, 2, 3), 0.2, -0.3, 1.1);
  const Vec3 omega_W(0.1, -0.2, 0.5);
  const ImuReading r = imu.read(X_WR, omega_W, 4.5, rng);
  EXPECT_NEAR(r.roll_rad, 0.2, 1e-12);
  EXPECT_NEAR(r.pitch_rad, -0.3, 1e-12);
  EXPECT_TRUE(r.omega_R.isApprox(X_WR.linear().transpose() * omega_W, 1e-12));
  EXPECT_DOUBLE_EQ(r.stamp_s, 4.5);
}

TEST(Imu, WhiteNoiseHasTheConfiguredStandardDeviation) {
  ImuConfig c;
  c.angle_noise_stddev_rad = 0.01;
  c.rate_noise_stddev_rad_s = 0.05;
  core::Rng rng(2);
  Imu imu(c, rng);
  const core::Pose X_WR = core::make_pose(Vec3::Zero(), 0.1, 0.2, 0.0);
  const int n = 20000;
  double s_roll = 0, s2_roll = 0, s2_rate = 0;
  for (int i = 0; i < n; ++i) {
    const ImuReading r = imu.read(X_WR, Vec3::Zero(), 0.0, rng);
    s_roll += r.roll_rad - 0.1;
    s2_roll += (r.roll_rad - 0.1) * (r.roll_rad - 0.1);
    s2_rate += r.omega_R.z() * r.omega_R.z();
  }
  EXPECT_NEAR(std::sqrt(s2_roll / n - (s_roll / n) * (s_roll / n)), 0.01, 0.001);
  EXPECT_NEAR(std::sqrt(s2_rate / n), 0.05, 0.005);
}

TEST(Imu, ConstantAndPerTrialBiases) {
  ImuConfig c;
  c.pitch_bias_rad = 0.02;
  c.rate_bias_rad_s = Vec3(0.0, 0.0, 0.01);
  core::Rng rng(3);
  const ImuReading r = Imu(c, rng).read(core::Pose::Identity(), Vec3::Zero(), 0.0, rng);
  EXPECT_NEAR(r.pitch_rad, 0.02, 1e-12);
  EXPECT_NEAR(r.omega_R.z(), 0.01, 1e-12);

  c.angle_bias_stddev_rad = 0.01;
  core::Rng a(10), b(10), other(11);
  const Imu ia(c, a), ib(c, b), io(c, other);
  EXPECT_DOUBLE_EQ(ia.roll_bias_rad(), ib.roll_bias_rad());  // same trial, same bias
  EXPECT_NE(ia.roll_bias_rad(), io.roll_bias_rad());         // another trial, another bias
  EXPECT_NE(ia.pitch_bias_rad(), 0.02);
}

TEST(Imu, ReadsConfigInDegrees) {
  const ImuConfig c = core::read_config_string(R"(
kind: imu
angle_noise_stddev_deg: 0.5
rate_noise_stddev_deg_s: 1.0
roll_bias_deg: 1.0
rate_bias_deg_s: [0, 0, 2]
)",
                                               "imu.yaml", read_imu_config);
  EXPECT_NEAR(c.angle_noise_stddev_rad, core::deg_to_rad(0.5), 1e-15);
  EXPECT_NEAR(c.roll_bias_rad, core::deg_to_rad(1.0), 1e-15);
  EXPECT_NEAR(c.rate_bias_rad_s.z(), core::deg_to_rad(2.0), 1e-15);
  EXPECT_THROW(
      core::read_config_string("angle_noise_stddev_deg: -1\n", "imu.yaml", read_imu_config),
      core::ConfigError);
  EXPECT_THROW(core::read_config_string("rate_bias_deg_s: [1, 2]\n", "imu.yaml", read_imu_config),
               core::ConfigError);
}

TEST(Imu, ShippedConfigIsValid) {
  const ImuConfig c = core::read_config_file(
      std::string(CRAWLBENCH_SOURCE_DIR) + "/configs/sensors/imu.yaml", read_imu_config);
  EXPECT_GT(c.angle_noise_stddev_rad, 0.0);
}

}  // namespace
}  // namespace crawlbench::sensors
