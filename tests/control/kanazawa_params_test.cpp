#include "control/kanazawa_params.hpp"

#include <gtest/gtest.h>

namespace crawlbench::control {
namespace {

KanazawaParams read_text(const std::string& text) {
  return core::read_config_string(text, "test.yaml", read_kanazawa_params);
}

TEST(KanazawaParams, DefaultsAreTable1) {
  const KanazawaParams p;
  EXPECT_EQ(p.kinematics.body_length_m, 0.45);
  EXPECT_EQ(p.kinematics.flipper_width_m, 0.091);
  EXPECT_EQ(p.grid_map.resolution_m, 0.04);
  EXPECT_EQ(p.grid_map.gauss_k2, 7);
  EXPECT_EQ(p.grid_map.dilation_kx, 13);
  EXPECT_EQ(p.pose_control.alpha_pitch, 0.1);
  // Eq. 6 with Table 1's kinematics gives Table 1's k_dx.
  const double k_dx =
      (p.kinematics.body_length_m / 2 + p.kinematics.flipper_length_m) / p.grid_map.resolution_m;
  EXPECT_NEAR(k_dx, 12.9, 0.1);
}

TEST(KanazawaParams, ShippedFileEqualsDefaults) {
  const KanazawaParams p = core::read_config_file(
      std::string(CRAWLBENCH_SOURCE_DIR) + "/configs/controllers/kanazawa2025.yaml",
      read_kanazawa_params);
  const KanazawaParams d;
  EXPECT_EQ(p.kinematics.pulley_radius_m, d.kinematics.pulley_radius_m);
  EXPECT_EQ(p.grid_map.reference_kx, d.grid_map.reference_kx);
  EXPECT_NEAR(p.pose_control.joint_limit_rad, d.pose_control.joint_limit_rad, 1e-12);
}

TEST(KanazawaParams, EvenKernelIsRejected) {
  EXPECT_THROW(read_text("grid_map: {dilation_kx: 12}\n"), core::ConfigError);
}

TEST(KanazawaParams, PulleyMustBeShorterThanFlipper) {
  EXPECT_THROW(read_text("kinematics: {pulley_radius_m: 0.3}\n"), core::ConfigError);
}

TEST(KanazawaParams, OverridesApply) {
  const KanazawaParams p = read_text("pose_control: {alpha_pitch: 0.5, joint_limit_deg: 60}\n");
  EXPECT_EQ(p.pose_control.alpha_pitch, 0.5);
  EXPECT_NEAR(p.pose_control.joint_limit_rad, 60 * 3.14159265358979 / 180, 1e-12);
}

}  // namespace
}  // namespace crawlbench::control
