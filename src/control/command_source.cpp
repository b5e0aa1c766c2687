#include "control/command_source.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace crawlbench::control {

using core::ConfigNode;
using core::Range;

namespace {

const Range kSpeedRange = Range::closed(-2.0, 2.0);
const Range kOmegaRange = Range::closed(-3.0, 3.0);

}  // namespace

CommandParams read_command_params(const ConfigNode& node) {
  static const std::vector<std::string> kTypes = {"constant", "schedule", "pure_pursuit"};
  std::string type = "constant";
  node.read_choice("type", type, kTypes);
  if (type == "schedule") {
    ScheduleCommandParams p;
    if (node.require("segments")) {
      for (const ConfigNode& element : node.child("segments").elements()) {
        ScheduleSegment s;
        element.require("duration_s");
        element.read("duration_s", s.duration_s, Range::positive());
        element.read("v_mps", s.v_mps, kSpeedRange);
        element.read("omega_radps", s.omega_radps, kOmegaRange);
        p.segments.push_back(s);
      }
      if (p.segments.empty()) node.error_at("segments", "needs at least one segment");
    }
    return p;
  }
  if (type == "pure_pursuit") {
    PurePursuitParams p;
    if (node.require("waypoints_m")) {
      for (const ConfigNode& element : node.child("waypoints_m").elements()) {
        const auto xy = element.elements();
        if (xy.size() != 2) {
          element.error("a waypoint is [x, y] in metres");
          continue;
        }
        const auto x = xy[0].as_double(), y = xy[1].as_double();
        if (x && y) p.waypoints_W.emplace_back(*x, *y);
      }
      if (p.waypoints_W.empty()) node.error_at("waypoints_m", "needs at least one waypoint");
    }
    node.read("speed_mps", p.speed_mps, Range::left_open(0.0, 2.0));
    node.read("lookahead_m", p.lookahead_m, Range::positive());
    node.read("goal_tolerance_m", p.goal_tolerance_m, Range::positive());
    node.read("max_omega_radps", p.max_omega_radps, Range::positive());
    return p;
  }
  ConstantCommandParams p;
  node.read("v_mps", p.v_mps, kSpeedRange);
  node.read("omega_radps", p.omega_radps, kOmegaRange);
  return p;
}

std::unique_ptr<CommandSource> make_command_source(const CommandParams& params) {
  struct Make {
    std::unique_ptr<CommandSource> operator()(const ConstantCommandParams& p) const {
      return std::make_unique<ConstantCommand>(p);
    }
    std::unique_ptr<CommandSource> operator()(const ScheduleCommandParams& p) const {
      return std::make_unique<ScheduleCommand>(p);
    }
    std::unique_ptr<CommandSource> operator()(const PurePursuitParams& p) const {
      return std::make_unique<PurePursuitCommand>(p);
    }
  };
  return std::visit(Make{}, params);
}

ScheduleCommand::ScheduleCommand(ScheduleCommandParams p) : p_(std::move(p)) {}

VelocityCommand ScheduleCommand::command(double time_s, const core::Pose&) {
  double start = 0.0;
  for (const ScheduleSegment& s : p_.segments) {
    if (time_s < start + s.duration_s) return {s.v_mps, s.omega_radps};
    start += s.duration_s;
  }
  finished_ = true;
  return {};
}

PurePursuitCommand::PurePursuitCommand(PurePursuitParams p) : p_(std::move(p)) {}

void PurePursuitCommand::reset() {
  path_.clear();
  segment_ = 0;
  finished_ = false;
}

VelocityCommand PurePursuitCommand::command(double, const core::Pose& X_WR) {
  const core::Vec2 position = X_WR.translation().head<2>();
  if (path_.empty()) {
    path_.push_back(position);
    path_.insert(path_.end(), p_.waypoints_W.begin(), p_.waypoints_W.end());
  }
  if (finished_ || (position - path_.back()).norm() <= p_.goal_tolerance_m) {
    finished_ = true;
    return {};
  }
  // Project the robot on the path from the current segment on (progress never goes back).
  double best_distance = std::numeric_limits<double>::infinity();
  size_t best_segment = segment_;
  double best_t = 0.0;
  for (size_t s = segment_; s + 1 < path_.size(); ++s) {
    const core::Vec2 a = path_[s], b = path_[s + 1];
    const double len2 = (b - a).squaredNorm();
    const double t = len2 > 0 ? std::clamp((position - a).dot(b - a) / len2, 0.0, 1.0) : 0.0;
    const double d = (a + t * (b - a) - position).norm();
    if (d < best_distance) {
      best_distance = d;
      best_segment = s;
      best_t = t;
    }
  }
  segment_ = best_segment;
  // Walk lookahead_m along the path from the projection.
  double remaining = p_.lookahead_m;
  core::Vec2 target = path_.back();
  core::Vec2 from =
      path_.size() > 1
          ? core::Vec2(path_[segment_] + best_t * (path_[segment_ + 1] - path_[segment_]))
          : path_.back();
  for (size_t s = segment_; s + 1 < path_.size(); ++s) {
    const core::Vec2 to = path_[s + 1];
    const double len = (to - from).norm();
    if (len >= remaining) {
      target = from + (to - from) * (remaining / len);
      break;
    }
    remaining -= len;
    from = to;
  }
  // The target in the robot's heading frame (yaw only).
  const double yaw = core::rpy_from_rotation(X_WR.linear()).yaw;
  const core::Vec2 d = target - position;
  const double x_L = std::cos(yaw) * d.x() + std::sin(yaw) * d.y();
  const double y_L = -std::sin(yaw) * d.x() + std::cos(yaw) * d.y();
  const double l2 = x_L * x_L + y_L * y_L;
  const double curvature = l2 > 1e-12 ? 2.0 * y_L / l2 : 0.0;
  VelocityCommand c;
  c.v_mps = p_.speed_mps;
  c.omega_radps = std::clamp(p_.speed_mps * curvature, -p_.max_omega_radps, p_.max_omega_radps);
  return c;
}

}  // namespace crawlbench::control
