#pragma once
/// Velocity command sources: what drives the robot's belts, like an operator or a path
/// follower would (§4.1). The physics trial asks one every control tick, giving the time and its
/// odometry estimate X_WR (never ground truth unless it chooses an ideal odometry).

#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "control/controller.hpp"
#include "core/config_reader.hpp"
#include "core/frames.hpp"

namespace crawlbench::control {

/// A source of (v, ω). One instance per trial.
class CommandSource {
 public:
  virtual ~CommandSource() = default;
  virtual std::string_view name() const = 0;
  /// The command at `time_s` given the pose estimate X_WR (W: world, R: robot).
  virtual VelocityCommand command(double time_s, const core::Pose& X_WR) = 0;
  /// True once the source has nothing more to do (schedule over, goal reached).
  virtual bool finished() const { return false; }
  virtual void reset() {}
};

/// `constant`: the same (v, ω) forever (the paper's experiments: 0.2 m/s, ω = 0).
struct ConstantCommandParams {
  double v_mps = 0.2;        ///< m/s, in [−2, 2]
  double omega_radps = 0.0;  ///< rad/s, in [−3, 3]
};

/// `schedule`: piecewise constant segments, one after another from t = 0; (0, 0) afterwards.
struct ScheduleSegment {
  double duration_s = 1.0;   ///< s, > 0
  double v_mps = 0.0;        ///< m/s, in [−2, 2]
  double omega_radps = 0.0;  ///< rad/s, in [−3, 3]
};
struct ScheduleCommandParams {
  std::vector<ScheduleSegment> segments;  ///< at least one
};

/// `pure_pursuit`: follows the polyline from the pose at the first call through the waypoints
/// (in W) at constant speed, steering at the point `lookahead_m` further along the path
/// (curvature 2·y_L/L², y_L the lateral offset of that point in the robot's heading frame).
/// Stops (0, 0) and reports finished once within goal_tolerance_m of the last waypoint. A
/// single waypoint is a goal: the path is the straight line from the start to it, so the
/// robot also holds its heading against disturbances.
struct PurePursuitParams {
  std::vector<core::Vec2> waypoints_W;  ///< x, y in W, m; at least one
  double speed_mps = 0.2;               ///< m/s, in (0, 2]
  double lookahead_m = 0.4;             ///< m, > 0
  double goal_tolerance_m = 0.05;       ///< m, > 0
  double max_omega_radps = 0.5;         ///< |ω| cap, rad/s, > 0
};

using CommandParams = std::variant<ConstantCommandParams, ScheduleCommandParams, PurePursuitParams>;

/// Reads a `command:` block: `type: constant | schedule | pure_pursuit` and its keys
/// (constant: v_mps, omega_radps; schedule: segments: [{duration_s, v_mps, omega_radps}];
/// pure_pursuit: waypoints_m: [[x, y], ...], speed_mps, lookahead_m, goal_tolerance_m,
/// max_omega_radps).
CommandParams read_command_params(const core::ConfigNode& node);

std::unique_ptr<CommandSource> make_command_source(const CommandParams& params);

class ConstantCommand final : public CommandSource {
 public:
  explicit ConstantCommand(ConstantCommandParams p) : p_(p) {}
  std::string_view name() const override { return "constant"; }
  VelocityCommand command(double, const core::Pose&) override { return {p_.v_mps, p_.omega_radps}; }

 private:
  ConstantCommandParams p_;
};

class ScheduleCommand final : public CommandSource {
 public:
  explicit ScheduleCommand(ScheduleCommandParams p);
  std::string_view name() const override { return "schedule"; }
  VelocityCommand command(double time_s, const core::Pose& X_WR) override;
  bool finished() const override { return finished_; }
  void reset() override { finished_ = false; }

 private:
  ScheduleCommandParams p_;
  bool finished_ = false;
};

class PurePursuitCommand final : public CommandSource {
 public:
  explicit PurePursuitCommand(PurePursuitParams p);
  std::string_view name() const override { return "pure_pursuit"; }
  VelocityCommand command(double time_s, const core::Pose& X_WR) override;
  bool finished() const override { return finished_; }
  void reset() override;

 private:
  PurePursuitParams p_;
  std::vector<core::Vec2> path_;  ///< start, then the waypoints; set at the first call
  size_t segment_ = 0;            ///< the segment the robot was last projected on
  bool finished_ = false;
};

}  // namespace crawlbench::control
