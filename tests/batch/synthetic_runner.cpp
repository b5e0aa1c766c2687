#include "synthetic_runner.hpp"

#include <chrono>
#include <cmath>
#include <csignal>
#include <limits>
#include <stdexcept>
#include <thread>

#include "core/rng.hpp"

namespace crawlbench::batch::testing {
namespace {

template <typename T>
T value_or(const YAML::Node& block, const char* key, T fallback) {
  if (!block.IsDefined() || !block.IsMap() || !block[key]) return fallback;
  return block[key].as<T>();
}

}  // namespace

std::vector<std::filesystem::path> SyntheticRunner::input_files(const Trial& trial) const {
  const std::string file = value_or<std::string>(trial.resolved["terrain"], "file", "");
  if (file.empty()) return {};
  return {file};
}

TrialResult SyntheticRunner::run(const Trial& trial, const TrialContext& context) const {
  const YAML::Node terrain = trial.resolved["terrain"];
  const YAML::Node command = trial.resolved["command"];
  const YAML::Node physics = trial.resolved["physics"];
  const std::string behaviour = value_or<std::string>(terrain, "behaviour", "normal");
  const double height = value_or(terrain, "height_m", 0.2);
  const double speed = value_or(command, "v_mps", 0.5);
  const double dt = value_or(physics, "dt_s", 0.01);
  const int work = value_or(physics, "work_per_step", 0);
  const int sleep_ms = value_or(physics, "sleep_ms", 0);
  if (sleep_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(sleep_ms));
  if (behaviour == "throw") throw std::runtime_error("synthetic failure on purpose");
  if (behaviour == "segv") {
    // The default action, so that a sanitizer's handler does not turn the crash into exit(1).
    std::signal(SIGSEGV, SIG_DFL);
    std::raise(SIGSEGV);
  }
  if (behaviour == "spin") {  // never polls the context: only --isolate can stop it
    for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }

  core::Rng rng = core::Rng(trial.seed).stream("synthetic");
  const double capability = rng.uniform(0.15, 0.45);  // highest step this "robot" climbs
  const double wobble = rng.normal(0.0, 0.02);
  MetricsObserver observer(trial.success, trial.metrics, context.record_trajectory);
  volatile double sink = 0.0;
  double t = 0.0;
  double x = trial.start.x_m, pitch = 0.0;
  while (!observer.done()) {
    if (context.should_stop()) {
      observer.fail(context.cancelled() ? "cancelled" : "stopped at the wall-clock limit");
      break;
    }
    if (behaviour == "hang") {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    double acc = 0.0;
    for (int k = 0; k < work; ++k) acc += std::sin(acc + k);
    sink = sink + acc;
    const bool on_step = x > 0.9 && x < 1.3;
    if (on_step && height > capability) {
      pitch -= 1.5 * dt;  // nose up and over backwards
    } else {
      const double target = on_step ? -std::atan2(height, 0.4) : 0.0;
      pitch += (target - pitch) * std::min(1.0, 5.0 * dt);
      x += speed * dt;
    }
    StepSample s;
    s.time_s = t;
    s.X_WR =
        core::make_pose(core::Vec3(x, 0.0, 0.1 + (x > 1.1 ? height : 0.0)), wobble * t, pitch, 0.0);
    s.v_WR_W = core::Vec3(speed, 0.0, 0.0);
    s.p_WCm = s.X_WR.translation();
    for (size_t j = 0; j < 4; ++j) {
      s.joint_angle_rad[j] = 0.3 * std::sin(t + j);
      s.joint_target_rad[j] = 0.3 * std::sin(t + j + 0.1);
      s.joint_velocity_radps[j] = 0.3 * std::cos(t + j);
      s.joint_torque_Nm[j] = 5.0;
    }
    s.mode = on_step ? "traversing" : "driving";
    s.contacts.push_back(
        {RobotPart::kMainBelt, -1, core::Vec3(x + 0.2, 0.2, 0.0), core::Vec3(0, 0, 1), 2.0});
    s.contacts.push_back(
        {RobotPart::kMainBelt, -1, core::Vec3(x - 0.2, 0.2, 0.0), core::Vec3(0, 0, 1), 2.0});
    s.contacts.push_back(
        {RobotPart::kMainBelt, -1, core::Vec3(x, -0.2, 0.0), core::Vec3(0, 0, 1), 2.0});
    if (on_step && height > 0.25) {
      s.contacts.push_back(
          {RobotPart::kHull, -1, core::Vec3(x + 0.2, 0, 0.1), core::Vec3(-1, 0, 0), 3.0 * height});
    }
    if (behaviour == "nan" && t > 0.5)
      s.X_WR.translation().z() = std::numeric_limits<double>::quiet_NaN();
    if (behaviour == "diverge" && t > 0.5) s.v_WR_W = core::Vec3(1e4, 0, 0);
    observer.observe(s);
    t += dt;
  }
  return result_from_observer(observer, context.record_trajectory);
}

}  // namespace crawlbench::batch::testing
