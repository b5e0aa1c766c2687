#include "control/baselines.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace crawlbench::control {

using core::ConfigNode;
using core::Range;

FixedParams read_fixed_params(const ConfigNode& node) {
  FixedParams p;
  node.allow("kind");
  node.allow("type");
  node.read_degrees("joint_limit_deg", p.joint_limit_rad, Range{0.0, 180.0, true, true});
  const double limit_deg = core::rad_to_deg(p.joint_limit_rad);
  std::vector<double> deg(p.angles_rad.size());
  for (size_t i = 0; i < deg.size(); ++i) deg[i] = core::rad_to_deg(p.angles_rad[i]);
  node.read("angles_deg", deg, Range::closed(-limit_deg, limit_deg), 4);
  if (deg.size() == 4) {
    for (size_t i = 0; i < 4; ++i) p.angles_rad[i] = core::deg_to_rad(deg[i]);
  }
  return p;
}

ControlOutput FixedController::tick(const ControlInput&) {
  ControlOutput out;
  for (size_t i = 0; i < 4; ++i) {
    out.joint_targets_rad[i] =
        std::clamp(params_.angles_rad[i], -params_.joint_limit_rad, params_.joint_limit_rad);
  }
  return out;
}

ImuLevelingParams read_imu_leveling_params(const ConfigNode& node) {
  ImuLevelingParams p;
  node.allow("kind");
  node.allow("type");
  node.read("gain_per_s", p.gain_per_s, Range::non_negative());
  node.read("leak_per_s", p.leak_per_s, Range::non_negative());
  node.read_degrees("deadband_deg", p.deadband_rad, Range::closed(0.0, 30.0));
  node.read_degrees("joint_limit_deg", p.joint_limit_rad, Range{0.0, 180.0, true, true});
  node.read_degrees("nominal_deg", p.nominal_rad, Range::closed(-90.0, 90.0));
  if (std::abs(p.nominal_rad) > p.joint_limit_rad) {
    node.error_at("nominal_deg", "must lie within ±joint_limit_deg");
  }
  return p;
}

void ImuLevelingController::reset() {
  started_ = false;
  last_time_s_ = 0.0;
  targets_.fill(params_.nominal_rad);
}

namespace {
double deadband(double x, double band) {
  if (std::abs(x) <= band) return 0.0;
  return x > 0 ? x - band : x + band;
}
}  // namespace

ControlOutput ImuLevelingController::tick(const ControlInput& in) {
  const double dt = started_ ? std::max(0.0, in.time_s - last_time_s_) : 0.0;
  started_ = true;
  last_time_s_ = in.time_s;
  const double pitch = deadband(in.pitch_rad, params_.deadband_rad);
  const double roll = deadband(in.roll_rad, params_.deadband_rad);
  ControlOutput out;
  for (Flipper f : kFlippers) {
    const int i = static_cast<int>(f);
    const double side = is_left(f) ? 1.0 : -1.0;
    const double rate = params_.gain_per_s * (-sigma(f) * pitch + side * roll) -
                        params_.leak_per_s * (targets_[i] - params_.nominal_rad);
    targets_[i] =
        std::clamp(targets_[i] + rate * dt, -params_.joint_limit_rad, params_.joint_limit_rad);
    out.joint_targets_rad[i] = targets_[i];
  }
  return out;
}

}  // namespace crawlbench::control
