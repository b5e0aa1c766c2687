#pragma once
/// Baseline flipper controllers behind the same interface as the paper's: `fixed` (constant
/// angles) and `imu_leveling` (posture from the IMU alone, no map). The third baseline,
/// `synchronized_2d`, is a variant of KanazawaController (kanazawa_controller.hpp).

#include "control/controller.hpp"
#include "core/config_reader.hpp"

namespace crawlbench::control {

/// `fixed`: constant flipper angles.
struct FixedParams {
  FlipperArray angles_rad{};  ///< LF, LB, RF, RB joint angles, rad; YAML angles_deg in [−70, 70]
  double joint_limit_rad = 1.2217304763960306;  ///< ±70°, YAML joint_limit_deg in (0, 180)
};
FixedParams read_fixed_params(const core::ConfigNode& node);

class FixedController final : public FlipperController {
 public:
  explicit FixedController(FixedParams params) : params_(params) {}
  std::string_view name() const override { return "fixed"; }
  ControlOutput tick(const ControlInput& input) override;
  void reset() override {}

 private:
  FixedParams params_;
};

/// `imu_leveling`: drives the body towards level from the IMU alone. Each flipper target
/// integrates  dθ_f/dt = gain·(−σ_f·pitch' + λ_f·roll') − leak·(θ_f − nominal)  with σ_f = +1
/// front / −1 rear, λ_f = +1 left / −1 right, and pitch', roll' the IMU angles with a deadband:
/// nose up (pitch < 0) raises the front flippers and pushes the rear ones down; left side up
/// raises the left flippers and pushes the right ones down. The leak returns the flippers to
/// their nominal angle on level ground. Clamped to the joint limits (no wind-up).
struct ImuLevelingParams {
  double gain_per_s = 1.5;  ///< rad/s of flipper rate per rad of tilt, 1/s, >= 0
  double leak_per_s = 0.2;  ///< pull back to nominal, 1/s, >= 0
  double deadband_rad =
      core::deg_to_rad(2.0);  ///< tilt ignored below this, rad; YAML deadband_deg in [0, 30]
  double nominal_rad = 0.0;   ///< rest angle of every flipper, rad; YAML nominal_deg
  double joint_limit_rad = 1.2217304763960306;  ///< ±70°, YAML joint_limit_deg in (0, 180)
};
ImuLevelingParams read_imu_leveling_params(const core::ConfigNode& node);

class ImuLevelingController final : public FlipperController {
 public:
  explicit ImuLevelingController(ImuLevelingParams params) : params_(params) { reset(); }
  std::string_view name() const override { return "imu_leveling"; }
  ControlOutput tick(const ControlInput& input) override;
  void reset() override;

 private:
  ImuLevelingParams params_;
  bool started_ = false;
  double last_time_s_ = 0.0;
  FlipperArray targets_{};
};

}  // namespace crawlbench::control
