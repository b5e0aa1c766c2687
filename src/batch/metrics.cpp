#include "batch/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/statistics.hpp"

namespace crawlbench::batch {

using core::percentile;
using core::rms;

namespace {

constexpr double kGravity = 9.81;

bool finite(const core::Vec3& v) { return v.allFinite(); }

template <size_t N>
bool finite(const std::array<double, N>& a) {
  return std::all_of(a.begin(), a.end(), [](double x) { return std::isfinite(x); });
}

std::string non_finite_field(const StepSample& s) {
  if (!std::isfinite(s.time_s)) return "time_s";
  if (!s.X_WR.matrix().allFinite()) return "X_WR";
  if (!finite(s.v_WR_W)) return "v_WR_W";
  if (!finite(s.w_WR_W)) return "w_WR_W";
  if (!finite(s.p_WCm)) return "p_WCm";
  if (!finite(s.joint_angle_rad)) return "joint_angle_rad";
  if (!finite(s.joint_target_rad)) return "joint_target_rad";
  if (!finite(s.joint_torque_Nm)) return "joint_torque_Nm";
  if (!finite(s.joint_velocity_radps)) return "joint_velocity_radps";
  for (const auto& c : s.contacts) {
    if (!finite(c.p_W) || !finite(c.n_W) || !std::isfinite(c.normal_impulse_Ns)) return "contacts";
  }
  return {};
}

std::string format_seconds(double t) {
  std::ostringstream out;
  out.precision(6);
  out << t;
  return out.str();
}

double cross2(const core::Vec3& a, const core::Vec3& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Convex hull of the x-y projection, counter-clockwise (Andrew's monotone chain).
std::vector<core::Vec3> support_hull(std::vector<core::Vec3> points) {
  std::sort(points.begin(), points.end(), [](const core::Vec3& a, const core::Vec3& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (points.size() < 3) return points;
  std::vector<core::Vec3> hull(2 * points.size());
  size_t k = 0;
  auto turn = [](const core::Vec3& o, const core::Vec3& a, const core::Vec3& b) {
    return cross2(a - o, b - o);
  };
  for (const auto& p : points) {
    while (k >= 2 && turn(hull[k - 2], hull[k - 1], p) <= 1e-12) --k;
    hull[k++] = p;
  }
  for (size_t i = points.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && turn(hull[k - 2], hull[k - 1], points[i]) <= 1e-12) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

}  // namespace

const char* to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::kSuccess:
      return "success";
    case Outcome::kTippedOver:
      return "tipped_over";
    case Outcome::kStuck:
      return "stuck";
    case Outcome::kTimeout:
      return "timeout";
    case Outcome::kOutOfBounds:
      return "out_of_bounds";
    case Outcome::kError:
      return "error";
  }
  return "?";
}

std::optional<Outcome> outcome_from_string(const std::string& text) {
  for (Outcome o : {Outcome::kSuccess, Outcome::kTippedOver, Outcome::kStuck, Outcome::kTimeout,
                    Outcome::kOutOfBounds, Outcome::kError}) {
    if (text == to_string(o)) return o;
  }
  return std::nullopt;
}

bool Region::contains(const core::Vec3& p) const {
  auto inside = [](double v, const std::optional<double>& lo, const std::optional<double>& hi) {
    return (!lo || v >= *lo) && (!hi || v <= *hi);
  };
  return inside(p.x(), x_min_m, x_max_m) && inside(p.y(), y_min_m, y_max_m) &&
         inside(p.z(), z_min_m, z_max_m);
}

double Region::horizontal_distance(const core::Vec3& p) const {
  auto gap = [](double v, const std::optional<double>& lo, const std::optional<double>& hi) {
    double g = 0.0;
    if (lo && v < *lo) g = *lo - v;
    if (hi && v > *hi) g = v - *hi;
    return g;
  };
  return std::hypot(gap(p.x(), x_min_m, x_max_m), gap(p.y(), y_min_m, y_max_m));
}

bool Region::bounded() const {
  return x_min_m || x_max_m || y_min_m || y_max_m || z_min_m || z_max_m;
}

Region read_region(const core::ConfigNode& node) {
  Region r;
  auto read_bound = [&](const char* key, std::optional<double>& bound) {
    if (!node.has(key)) return;
    double v = 0.0;
    node.read(key, v);
    bound = v;
  };
  read_bound("x_min_m", r.x_min_m);
  read_bound("x_max_m", r.x_max_m);
  read_bound("y_min_m", r.y_min_m);
  read_bound("y_max_m", r.y_max_m);
  read_bound("z_min_m", r.z_min_m);
  read_bound("z_max_m", r.z_max_m);
  if (node.exists() && !r.bounded()) {
    node.error(
        "a region needs at least one of x_min_m, x_max_m, y_min_m, y_max_m, z_min_m, "
        "z_max_m");
  }
  auto check = [&](const std::optional<double>& lo, const std::optional<double>& hi,
                   const char* axis) {
    if (lo && hi && *lo > *hi)
      node.error(std::string(axis) + "_min_m must be <= " + axis + "_max_m");
  };
  check(r.x_min_m, r.x_max_m, "x");
  check(r.y_min_m, r.y_max_m, "y");
  check(r.z_min_m, r.z_max_m, "z");
  return r;
}

SuccessCriteria read_success_criteria(const core::ConfigNode& node, bool require_all) {
  SuccessCriteria s;
  if (require_all) {
    if (!node.exists()) {
      node.error("missing: a suite needs success criteria (success: goal, time_limit_s)");
      return s;
    }
    node.require("goal");
    node.require("time_limit_s");
  }
  if (node.has("goal")) s.goal = read_region(node.child("goal"));
  node.read("time_limit_s", s.time_limit_s, core::Range::positive());
  node.read_degrees("tilt_limit_deg", s.tilt_limit_rad, core::Range::left_open(0.0, 180.0));
  const core::ConfigNode stuck = node.child("stuck");
  stuck.read("distance_m", s.stuck_distance_m, core::Range::non_negative());
  stuck.read("window_s", s.stuck_window_s, core::Range::non_negative());
  if (node.has("bounds")) s.bounds = read_region(node.child("bounds"));
  return s;
}

MetricsConfig read_metrics_config(const core::ConfigNode& node) {
  MetricsConfig c;
  node.read_degrees("tilt_threshold_deg", c.tilt_threshold_rad, core::Range::closed(0.0, 180.0));
  node.read("collision_gap_s", c.collision_gap_s, core::Range::non_negative());
  node.read("impact_min_impulse_Ns", c.impact_min_impulse_Ns, core::Range::non_negative());
  node.read_degrees("impact_cone_deg", c.impact_cone_rad, core::Range::closed(0.0, 90.0));
  node.read("divergence_speed_mps", c.divergence_speed_mps, core::Range::positive());
  node.read("record_rate_hz", c.record_rate_hz, core::Range::positive());
  node.read_degrees("flipper_rise_deg", c.flipper_rise_rad, core::Range::closed(0.0, 90.0));
  if (node.has("flipper_rise_region")) {
    c.flipper_rise_region = read_region(node.child("flipper_rise_region"));
  }
  return c;
}

std::optional<ForceAngle> force_angle_stability(const std::vector<core::Vec3>& contacts_W,
                                                const core::Vec3& p_WCm, const core::Vec3& f_W) {
  const std::vector<core::Vec3> hull = support_hull(contacts_W);
  if (hull.size() < 3 || f_W.norm() <= 0.0) return std::nullopt;
  const core::Vec3 f_hat = f_W.normalized();
  std::optional<ForceAngle> best;
  for (size_t i = 0; i < hull.size(); ++i) {
    const core::Vec3& p_i = hull[i];
    const core::Vec3& p_j = hull[(i + 1) % hull.size()];
    const core::Vec3 a = (p_j - p_i).normalized();  // tip-over axis
    const core::Mat3 P = core::Mat3::Identity() - a * a.transpose();
    const core::Vec3 l = P * (p_j - p_WCm);  // from the centre of mass to the axis, ⟂ to it
    const core::Vec3 f_i = P * f_W;          // the part of the force that can tip about it
    if (l.norm() < 1e-12 || f_i.norm() < 1e-12) continue;
    const double theta = std::acos(std::clamp(f_i.normalized().dot(l.normalized()), -1.0, 1.0));
    // Sign: + when the line of action of f through the centre of mass meets the support
    // plane (at the axis height) inside the polygon, i.e. left of the CCW edge.
    double side = 0.0;
    if (std::fabs(f_hat.z()) > 1e-9) {
      const double t = (0.5 * (p_i.z() + p_j.z()) - p_WCm.z()) / f_hat.z();
      side = cross2(p_j - p_i, p_WCm + t * f_hat - p_i);
    } else {
      side = -cross2(p_j - p_i, f_hat);
    }
    const double signed_theta = side >= 0.0 ? theta : -theta;
    const core::Vec3 f_i_hat = f_i.normalized();
    const core::Vec3 d = -l + l.dot(f_i_hat) * f_i_hat;  // moment arm of f_i about the axis
    const double beta = signed_theta * d.norm() * f_i.norm();
    if (!best || signed_theta < best->angle_rad) best = ForceAngle{signed_theta, beta};
  }
  return best;
}

MetricsObserver::MetricsObserver(SuccessCriteria success, MetricsConfig config,
                                 bool record_trajectory)
    : success_(std::move(success)), config_(config), record_trajectory_(record_trajectory) {}

void MetricsObserver::end(Outcome outcome, std::string message) {
  if (outcome_) return;
  outcome_ = outcome;
  message_ = std::move(message);
}

void MetricsObserver::fail(const std::string& message) { end(Outcome::kError, message); }

void MetricsObserver::map_reads(int missing, int total) {
  if (total <= 0) return;
  m_.map_missing_reads += missing;
  map_reads_total_ += total;
  m_.map_missing_read_share =
      static_cast<double>(m_.map_missing_reads) / static_cast<double>(map_reads_total_);
}

void MetricsObserver::audit_energy(double largest_injection_J, int events,
                                   const std::string& first_event) {
  m_.energy_injected_J = largest_injection_J;
  m_.nonphysical_events = events;
  if (events == 0) return;
  std::string message = "non-physical motion (" + std::to_string(events) +
                        (events == 1 ? " episode" : " episodes") + "), first at " + first_event;
  if (outcome_ && *outcome_ != Outcome::kError) {
    message += "; the trial would have ended as " + std::string(to_string(*outcome_));
  } else if (outcome_) {
    message += "; then: " + message_;
  }
  outcome_ = Outcome::kError;
  message_ = std::move(message);
}

void MetricsObserver::record(const StepSample& s, const core::RollPitchYaw& rpy) {
  TrajectoryRow row;
  row.time_s = s.time_s;
  row.p_WR = s.X_WR.translation();
  row.roll_rad = rpy.roll;
  row.pitch_rad = rpy.pitch;
  row.yaw_rad = rpy.yaw;
  row.joint_angle_rad = s.joint_angle_rad;
  row.joint_target_rad = s.joint_target_rad;
  row.mode = s.mode;
  if (trajectory_.empty()) {
    recorded_debris_W_ = s.loose_piece_poses_W;  // the first row: where the pieces start
  } else {
    for (size_t i = 0; i < std::min(s.loose_piece_poses_W.size(), recorded_debris_W_.size()); ++i) {
      const core::Pose& X_now = s.loose_piece_poses_W[i];
      core::Pose& X_last = recorded_debris_W_[i];
      const double moved_m = (X_now.translation() - X_last.translation()).norm();
      const double turned_rad =
          Eigen::AngleAxisd(X_last.linear().transpose() * X_now.linear()).angle();
      if (moved_m > kDebrisMoveThreshold_m || turned_rad > kDebrisMoveThreshold_rad) {
        row.moved_debris.push_back({static_cast<int>(i), X_now});
        X_last = X_now;
      }
    }
  }
  trajectory_.push_back(std::move(row));
}

namespace {

// The slot of MetricsObserver::last_touch_s_ for a contact, and its name in recent_contacts.
size_t touch_slot(const ContactSample& c) {
  const bool flipper = c.flipper >= 0 && c.flipper < 4;
  switch (c.part) {
    case RobotPart::kMainBelt:
      return 0;
    case RobotPart::kHull:
      return 1;
    case RobotPart::kSensor:
      return 2;
    case RobotPart::kFlipperBelt:
      return flipper ? 3 + static_cast<size_t>(c.flipper) : 0;
    case RobotPart::kFlipperSide:
      return flipper ? 7 + static_cast<size_t>(c.flipper) : 1;
  }
  return 1;
}

std::string touch_name(size_t slot) {
  static const char* const kFixed[] = {"main_belt", "hull", "sensor"};
  if (slot < 3) return kFixed[slot];
  const std::string part = slot < 7 ? "flipper_belt." : "flipper_side.";
  return part + core::kFlipperNames[(slot - 3) % 4];
}

}  // namespace

std::array<std::array<double, 4>, 11> MetricsObserver::never_touched() {
  std::array<std::array<double, 4>, 11> times{};
  for (auto& part : times) part.fill(-std::numeric_limits<double>::infinity());
  return times;
}

void MetricsObserver::update_contacts(const StepSample& s, double dt) {
  // Direction of travel: the horizontal x axis of R, reversed when driving backwards.
  core::Vec3 heading = s.X_WR.linear().col(0);
  heading.z() = 0.0;
  if (heading.norm() > 1e-9) heading.normalize();
  const double v_forward = s.v_WR_W.dot(heading);
  const core::Vec3 travel = v_forward < -1e-3 ? core::Vec3(-heading) : heading;
  const double cos_cone = std::cos(config_.impact_cone_rad);
  bool hull_active = false, sensor_active = false, impact_active = false, chassis_low = false;
  const core::Pose X_RW = s.X_WR.inverse();
  double impact_peak = 0.0;
  std::array<bool, 4> side_active{};
  for (const ContactSample& c : s.contacts) {
    if (c.normal_impulse_Ns <= 0.0) continue;
    last_touch_s_[touch_slot(c)][static_cast<size_t>(c.feature)] = s.time_s;
    if (c.part == RobotPart::kFlipperSide && c.flipper >= 0 && c.flipper < 4) {
      side_active[static_cast<size_t>(c.flipper)] = true;
    }
    if (c.part == RobotPart::kHull || c.part == RobotPart::kSensor) {
      hull_active = true;
      m_.hull_peak_impulse_Ns = std::max(m_.hull_peak_impulse_Ns, c.normal_impulse_Ns);
      if (c.part == RobotPart::kSensor) sensor_active = true;
      if (c.part == RobotPart::kHull && c.on_root_link && (X_RW * c.p_W).z() < 0.0) {
        chassis_low = true;
      }
    }
    const bool flipper = c.part == RobotPart::kFlipperBelt || c.part == RobotPart::kFlipperSide;
    if (flipper && c.normal_impulse_Ns >= config_.impact_min_impulse_Ns &&
        c.n_W.dot(travel) <= -cos_cone) {
      impact_active = true;
      impact_peak = std::max(impact_peak, c.normal_impulse_Ns);
    }
  }
  if (chassis_low) m_.chassis_below_axle_time_s += dt;
  if (hull_active) {
    if (s.time_s - last_hull_contact_s_ > config_.collision_gap_s) ++m_.hull_collisions;
    m_.hull_collision_time_s += dt;
    last_hull_contact_s_ = s.time_s;
  }
  if (sensor_active) {
    if (s.time_s - last_sensor_contact_s_ > config_.collision_gap_s) ++m_.sensor_contacts;
    last_sensor_contact_s_ = s.time_s;
  }
  bool any_side = false;
  for (size_t i = 0; i < 4; ++i) {
    if (!side_active[i]) continue;
    m_.flipper_side_contact_time_s[i] += dt;
    any_side = true;
  }
  if (any_side) {
    if (s.time_s - last_side_contact_s_ > config_.collision_gap_s) ++m_.flipper_side_contacts;
    last_side_contact_s_ = s.time_s;
  }
  if (impact_active) {
    if (s.time_s - last_impact_s_ > config_.collision_gap_s) ++m_.flipper_frontal_impacts;
    m_.flipper_peak_impact_Ns = std::max(m_.flipper_peak_impact_Ns, impact_peak);
    last_impact_s_ = s.time_s;
  }
}

void MetricsObserver::update_stability(const StepSample& s) {
  std::vector<core::Vec3> support;
  for (const ContactSample& c : s.contacts) {
    if (c.normal_impulse_Ns > 0.0) support.push_back(c.p_W);
  }
  // Quasi-static: the net non-contact force is gravity (inertial terms left out).
  const double mass = config_.robot_mass_kg > 0.0 ? config_.robot_mass_kg : 1.0;
  const auto fa = force_angle_stability(support, s.p_WCm, core::Vec3(0, 0, -kGravity * mass));
  if (!fa) return;
  if (!m_.min_stability_angle_rad || fa->angle_rad < *m_.min_stability_angle_rad) {
    m_.min_stability_angle_rad = fa->angle_rad;
    if (config_.robot_mass_kg > 0.0) m_.min_force_angle_measure_Nm = fa->measure_Nm;
  }
}

std::optional<Outcome> MetricsObserver::observe(const StepSample& s) {
  if (outcome_) return outcome_;
  if (const std::string field = non_finite_field(s); !field.empty()) {
    end(Outcome::kError,
        "non-finite value (" + field + ") in the step at t = " + format_seconds(s.time_s) + " s");
    return outcome_;
  }
  if (s.v_WR_W.norm() > config_.divergence_speed_mps) {
    end(Outcome::kError, "the simulation diverged: speed " + format_seconds(s.v_WR_W.norm()) +
                             " m/s at t = " + format_seconds(s.time_s) + " s");
    return outcome_;
  }
  const core::Vec3 p = s.X_WR.translation();
  const core::RollPitchYaw rpy = core::rpy_from_rotation(s.X_WR.linear());
  const double tilt = std::acos(std::clamp(s.X_WR.linear()(2, 2), -1.0, 1.0));
  const double dt = first_ ? 0.0 : std::max(0.0, s.time_s - last_time_s_);
  const double distance = success_.goal.horizontal_distance(p);

  if (first_) {
    start_distance_m_ = distance;
    last_joint_ = s.joint_angle_rad;
    last_mode_ = s.mode;
    next_record_s_ = s.time_s;
  }
  ++m_.steps;
  m_.sim_time_s = s.time_s;
  abs_pitch_.push_back(std::fabs(rpy.pitch));
  abs_roll_.push_back(std::fabs(rpy.roll));
  m_.max_abs_pitch_rad = std::max(m_.max_abs_pitch_rad, std::fabs(rpy.pitch));
  m_.max_abs_roll_rad = std::max(m_.max_abs_roll_rad, std::fabs(rpy.roll));
  m_.max_tilt_rad = std::max(m_.max_tilt_rad, tilt);
  if (tilt > config_.tilt_threshold_rad) m_.time_above_tilt_s += dt;

  if (!first_ && s.mode != last_mode_) ++m_.mode_switches;
  m_.time_in_mode_s[s.mode] += dt;
  last_mode_ = s.mode;
  const bool rise_counts = !config_.flipper_rise_region || config_.flipper_rise_region->contains(p);
  for (size_t j = 0; j < 4; ++j) {
    if (rise_counts && !m_.flipper_first_rise_s[j] &&
        s.joint_angle_rad[j] > config_.flipper_rise_rad) {
      m_.flipper_first_rise_s[j] = s.time_s;
    }
    m_.flipper_travel_rad[j] += std::fabs(s.joint_angle_rad[j] - last_joint_[j]);
    m_.joint_energy_J += std::fabs(s.joint_torque_Nm[j] * s.joint_velocity_radps[j]) * dt;
  }
  last_joint_ = s.joint_angle_rad;
  update_contacts(s, dt);
  update_stability(s);
  m_.end.time_s = s.time_s;
  m_.end.p_WR = p;
  m_.end.roll_rad = rpy.roll;
  m_.end.pitch_rad = rpy.pitch;
  m_.end.mode = s.mode;
  m_.end.joint_angle_rad = s.joint_angle_rad;
  m_.end.joint_target_rad = s.joint_target_rad;
  m_.distance_made_good_m = start_distance_m_ - distance;
  last_distance_m_ = distance;

  if (record_trajectory_ && s.time_s >= next_record_s_ - 1e-9) {
    record(s, rpy);
    const double period = 1.0 / config_.record_rate_hz;
    while (next_record_s_ <= s.time_s + 1e-9) next_record_s_ += period;
  }

  const bool was_first = first_;
  first_ = false;
  last_time_s_ = s.time_s;

  const bool over_terrain = !config_.terrain_footprint || config_.terrain_footprint->contains(p);
  if (was_first && success_.goal.contains(p)) {
    flags_.push_back("started_in_goal");
    end(Outcome::kError, "the robot starts inside its goal region, so the trial cannot count");
  } else if (was_first && !over_terrain) {
    end(Outcome::kError, "the robot starts with a part beyond the terrain's edge (origin at (" +
                             format_seconds(p.x()) + ", " + format_seconds(p.y()) + ") m)");
  } else if (tilt > success_.tilt_limit_rad) {
    end(Outcome::kTippedOver, "tilt " + format_seconds(core::rad_to_deg(tilt)) +
                                  " deg exceeded the limit at t = " + format_seconds(s.time_s) +
                                  " s");
  } else if (success_.goal.contains(p)) {
    m_.time_to_goal_s = s.time_s;
    end(Outcome::kSuccess, "");
  } else if (success_.bounds && !success_.bounds->contains(p)) {
    end(Outcome::kOutOfBounds, "left the bounds at t = " + format_seconds(s.time_s) + " s");
  } else if (!over_terrain) {
    end(Outcome::kOutOfBounds, "reached the terrain's edge at t = " + format_seconds(s.time_s) +
                                   " s (origin at (" + format_seconds(p.x()) + ", " +
                                   format_seconds(p.y()) + ") m)");
  } else {
    if (success_.stuck_window_s > 0.0) {
      window_.emplace_back(s.time_s, distance);
      const double horizon = s.time_s - success_.stuck_window_s;
      while (window_.size() >= 2 && window_[1].first <= horizon + 1e-9) window_.pop_front();
      if (window_.front().first <= horizon + 1e-9 &&
          window_.front().second - distance < success_.stuck_distance_m) {
        end(Outcome::kStuck, "less than " + format_seconds(success_.stuck_distance_m) +
                                 " m of progress in " + format_seconds(success_.stuck_window_s) +
                                 " s at t = " + format_seconds(s.time_s) + " s");
      }
    }
    if (!outcome_ && s.time_s >= success_.time_limit_s - 1e-9) {
      end(Outcome::kTimeout,
          "time limit of " + format_seconds(success_.time_limit_s) + " s reached");
    }
  }
  if (outcome_ && record_trajectory_ &&
      (trajectory_.empty() || trajectory_.back().time_s < s.time_s)) {
    record(s, rpy);  // the last state is always in the trajectory
  }
  return outcome_;
}

TrialMetrics MetricsObserver::metrics() const {
  TrialMetrics m = m_;
  m.p95_abs_pitch_rad = percentile(abs_pitch_, 95.0).value_or(0.0);
  m.p95_abs_roll_rad = percentile(abs_roll_, 95.0).value_or(0.0);
  m.rms_pitch_rad = rms(abs_pitch_).value_or(0.0);
  m.rms_roll_rad = rms(abs_roll_).value_or(0.0);
  for (size_t slot = 0; slot < last_touch_s_.size(); ++slot) {
    std::vector<std::string> features;
    for (size_t f = 0; f < last_touch_s_[slot].size(); ++f) {
      if (last_touch_s_[slot][f] >= m.end.time_s - kEndContactWindow_s) {
        features.push_back(core::to_string(static_cast<core::TerrainFeature>(f)));
      }
    }
    if (features.empty()) continue;
    m.end.recent_contacts.push_back(touch_name(slot));
    m.end.recent_terrain[touch_name(slot)] = std::move(features);
  }
  return m;
}

}  // namespace crawlbench::batch
