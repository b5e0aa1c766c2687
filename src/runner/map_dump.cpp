#include "runner/map_dump.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "batch/records.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/robot_part.hpp"
#include "perception/layer_export.hpp"

namespace crawlbench::runner {

using batch::ContactSample;
using batch::to_string;
using batch::trajectory_file_name;

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<double> parse_dump_times(const std::string& text) {
  std::vector<double> times;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    size_t used = 0;
    double t = 0.0;
    try {
      t = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(t) || t < 0.0) {
      throw core::InputError("--dump-maps: '" + item +
                             "' is not a simulated time in seconds (a number >= 0); expected "
                             "a comma-separated list such as 2.5,6,9.75");
    }
    times.push_back(t);
  }
  if (times.empty()) throw core::InputError("--dump-maps: no time given (e.g. 2.5,6)");
  return times;
}

MapDumper::MapDumper(fs::path output_dir, std::vector<double> times_s)
    : output_dir_(std::move(output_dir)), times_s_(std::move(times_s)) {
  std::sort(times_s_.begin(), times_s_.end());
  times_s_.erase(std::unique(times_s_.begin(), times_s_.end()), times_s_.end());
}

size_t MapDumper::written() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return written_;
}

void MapDumper::on_tick(const TickView& view) {
  double requested = 0.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    size_t& next = next_[view.trial.id];
    if (view.time_s <= 0.0) next = 0;  // the first tick: a trial (re)starts
    if (next >= times_s_.size() || view.time_s + 1e-9 < times_s_[next]) return;
    requested = times_s_[next];
    // Ticks are coarser than the requested times may be: one dump for all that have passed.
    while (next < times_s_.size() && view.time_s + 1e-9 >= times_s_[next]) ++next;
  }
  write(view, requested);
  std::lock_guard<std::mutex> lock(mutex_);
  ++written_;
}

namespace {

json vec3(const core::Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }
json vec2(const core::Vec2& v) { return json::array({v.x(), v.y()}); }

json array4(const double* values) {
  return json::array({values[0], values[1], values[2], values[3]});
}

}  // namespace

void MapDumper::write(const TickView& view, double requested_s) const {
  char stem[32];
  std::snprintf(stem, sizeof stem, "t%.2f", requested_s);
  // The trajectory file's name without ".csv": the same shell-safe spelling of the trial id.
  const fs::path trial_dir = fs::path(trajectory_file_name(view.trial.id)).stem();
  const fs::path dir = output_dir_ / "maps" / trial_dir / stem;
  fs::create_directories(dir);

  const core::RollPitchYaw rpy = core::rpy_from_rotation(view.X_WR.linear());
  json tick;
  tick["trial_id"] = view.trial.id;
  tick["requested_time_s"] = requested_s;
  tick["time_s"] = view.time_s;
  tick["p_WR_m"] = vec3(view.X_WR.translation());
  tick["rpy_WR_rad"] = json::array({rpy.roll, rpy.pitch, rpy.yaw});
  const api::TickInput& in = view.input;
  tick["imu"] = {{"roll_rad", in.roll_rad}, {"pitch_rad", in.pitch_rad}};
  tick["command"] = {{"v_mps", in.command_v_mps}, {"omega_radps", in.command_omega_radps}};
  tick["flipper_order"] = core::kFlipperNames;
  tick["joint_angles_rad"] = array4(in.joint_angles_rad);
  tick["joint_targets_rad"] = array4(view.output.joint_targets_rad);
  tick["mode"] = view.output.mode != nullptr ? view.output.mode : "none";
  tick["cloud_points"] = in.cloud_size;
  json contacts = json::array();
  for (const ContactSample& c : view.last_step.contacts) {
    contacts.push_back({{"part", core::to_string(c.part)},
                        {"flipper", c.flipper},
                        {"p_W_m", vec3(c.p_W)},
                        {"n_W", vec3(c.n_W)},
                        {"normal_impulse_Ns", c.normal_impulse_Ns}});
  }
  tick["contacts"] = contacts;

  if (view.builtin == nullptr) {
    tick["note"] = "a plugin or external controller: its map and internals are not visible";
  } else {
    const control::Introspection& i = view.builtin->introspection;
    const control::BodyPoseTarget& t = i.target;
    tick["pose_target_B"] = {{"p_B_m", vec3(t.p_B)},           {"roll_rad", t.roll_rad},
                             {"pitch_rad", t.pitch_rad},       {"yaw_rad", t.yaw_rad},
                             {"raw_roll_rad", t.raw_roll_rad}, {"raw_pitch_rad", t.raw_pitch_rad}};
    const control::ReferencePoints& r = i.reference;
    tick["reference_points_B"] = {
        {"center_m", vec3(r.center_B)},     {"front_m", vec2(r.front_B)},
        {"back_m", vec2(r.back_B)},         {"left_m", vec2(r.left_B)},
        {"right_m", vec2(r.right_B)},       {"h_ref_front_m", r.h_ref_front},
        {"h_ref_back_m", r.h_ref_back},     {"h_ref_left_m", r.h_ref_left},
        {"h_ref_right_m", r.h_ref_right},   {"h_gau2_front_m", r.h_gau2_front},
        {"h_gau2_back_m", r.h_gau2_back},   {"h_gau2_left_m", r.h_gau2_left},
        {"h_gau2_right_m", r.h_gau2_right}, {"missing_reads", r.missing_reads}};
    json flippers = json::array();
    for (const control::FlipperSearchResult& f : i.flippers) {
      flippers.push_back({{"joint_angle_rad", f.joint_angle_rad},
                          {"angle_B_rad", f.angle_B_rad},
                          {"contact_length_m", f.contact_length_m},
                          {"contact", f.contact},
                          {"unknown", f.unknown}});
    }
    tick["algorithm1"] = flippers;
    if (i.map) perception::write_map_debug(*i.map, dir, "map");
  }
  core::write_file_atomically(dir / "tick.json",
                              tick.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
}

TickObserver map_dump_observer(std::shared_ptr<MapDumper> dumper) {
  return [dumper](const TickView& view) { dumper->on_tick(view); };
}

}  // namespace crawlbench::runner
