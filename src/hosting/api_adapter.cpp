#include "hosting/api_adapter.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/robot_part.hpp"

namespace crawlbench::hosting {

using control::ControlInput;
using control::FlipperController;
using control::Kinematics;
using control::Mode;
using control::mode_name;
namespace {

/// A YAML scalar as JSON: integers and reals as numbers, true/false as booleans, null as
/// null, anything else (or anything quoted) as a string.
nlohmann::ordered_json scalar_to_json(const YAML::Node& node) {
  const std::string& text = node.Scalar();
  if (node.Tag() == "!") return text;  // quoted: a string whatever it looks like
  if (text == "true" || text == "True") return true;
  if (text == "false" || text == "False") return false;
  if (text == "null" || text == "~" || text.empty()) return nullptr;
  char* end = nullptr;
  const long long integer = std::strtoll(text.c_str(), &end, 10);
  if (end != text.c_str() && *end == '\0') return integer;
  const double real = std::strtod(text.c_str(), &end);
  if (end != text.c_str() && *end == '\0' && std::isfinite(real)) return real;
  return text;
}

nlohmann::ordered_json to_json(const YAML::Node& node, const std::string& prefix,
                               std::vector<std::pair<std::string, std::string>>& flat) {
  if (node.IsMap()) {
    nlohmann::ordered_json object = nlohmann::ordered_json::object();
    for (const auto& entry : node) {
      const std::string key = entry.first.as<std::string>();
      object[key] = to_json(entry.second, prefix.empty() ? key : prefix + "." + key, flat);
    }
    return object;
  }
  if (node.IsSequence()) {
    nlohmann::ordered_json array = nlohmann::ordered_json::array();
    for (size_t i = 0; i < node.size(); ++i) {
      array.push_back(to_json(node[i], prefix + "." + std::to_string(i), flat));
    }
    return array;
  }
  if (node.IsScalar()) {
    flat.emplace_back(prefix, node.Scalar());
    return scalar_to_json(node);
  }
  return nullptr;
}

}  // namespace

ControllerParams read_controller_params(const core::ConfigNode& node) {
  ControllerParams params;
  if (!node.exists()) return params;
  node.accept_any();
  if (!node.is_map()) {
    node.error("must be a map of parameters");
    return params;
  }
  params.json = to_json(node.yaml(), "", params.flat).dump();
  return params;
}

api::Kinematics to_api(const Kinematics& k) {
  api::Kinematics a{};
  a.body_length_m = k.body_length_m;
  a.body_width_m = k.body_width_m;
  a.flipper_length_m = k.flipper_length_m;
  a.flipper_width_m = k.flipper_width_m;
  a.pulley_radius_m = k.pulley_radius_m;
  for (int i = 0; i < 3; ++i) a.joint_centre_R[i] = k.joint_centre_R[i];
  return a;
}

Kinematics from_api(const api::Kinematics& a) {
  Kinematics k;
  k.body_length_m = a.body_length_m;
  k.body_width_m = a.body_width_m;
  k.flipper_length_m = a.flipper_length_m;
  k.flipper_width_m = a.flipper_width_m;
  k.pulley_radius_m = a.pulley_radius_m;
  k.joint_centre_R = core::Vec3(a.joint_centre_R[0], a.joint_centre_R[1], a.joint_centre_R[2]);
  return k;
}

void check_output(const api::TickOutput& output, const std::string& who) {
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(output.joint_targets_rad[i])) {
      throw ControllerError(who + " returned a non-finite " + core::kFlipperNames[i] + " target");
    }
  }
  if (output.has_belt_speed && !std::isfinite(output.belt_speed_mps)) {
    throw ControllerError(who + " returned a non-finite belt speed");
  }
  if (output.mode != nullptr) {
    size_t n = 0;
    for (const char* c = output.mode; *c != '\0' && n < 64; ++c, ++n) {
      if (*c < 0x20 || *c > 0x7e) {
        throw ControllerError(who + " returned a mode label with a non-printable character");
      }
    }
    if (n == 0 || n > 63) {
      throw ControllerError(who + " returned a mode label of " +
                            (n == 0 ? std::string("0") : std::string("more than 63")) +
                            " characters (1-63 allowed)");
    }
  }
}

ElevationMapParams read_elevation_map_params(const core::ConfigNode& node) {
  ElevationMapParams p;
  if (!node.exists()) return p;
  node.read("half_length_x_m", p.half_length_x_m, core::Range::left_open(0.0, 10.0));
  node.read("half_width_y_m", p.half_width_y_m, core::Range::left_open(0.0, 10.0));
  node.read("resolution_m", p.resolution_m, core::Range::closed(0.005, 1.0));
  return p;
}

ElevationMapBuilder::ElevationMapBuilder(ElevationMapParams params) : params_(params) {
  const long cx = std::lround(params_.half_length_x_m / params_.resolution_m);
  const long cy = std::lround(params_.half_width_y_m / params_.resolution_m);
  map_.cells_x = static_cast<std::size_t>(2 * cx + 1);
  map_.cells_y = static_cast<std::size_t>(2 * cy + 1);
  map_.resolution_m = params_.resolution_m;
  map_.x0_m = -static_cast<double>(cx) * params_.resolution_m;
  map_.y0_m = -static_cast<double>(cy) * params_.resolution_m;
  heights_.assign(map_.cells_x * map_.cells_y, 0.0);
  map_.heights_m = heights_.data();
}

const api::ElevationMap* ElevationMapBuilder::build(const api::TickInput& in) {
  if (in.cloud_xyz_R == nullptr) return nullptr;
  std::fill(heights_.begin(), heights_.end(), std::numeric_limits<double>::quiet_NaN());
  // R_BR = Ry(pitch)·Rx(roll): B shares R's yaw, only the IMU's tilt is undone, as in
  // perception::to_base_frame (§4.2.1); the origin is the joint centre O.
  const core::Mat3 R_BR = core::rot_y(in.pitch_rad) * core::rot_x(in.roll_rad);
  const double* o = in.kinematics->joint_centre_R;
  const core::Vec3 p_RO_R(o[0], o[1], o[2]);
  const double a = map_.resolution_m;
  const long nx = static_cast<long>(map_.cells_x), ny = static_cast<long>(map_.cells_y);
  for (size_t k = 0; k < in.cloud_size; ++k) {
    const double* p = in.cloud_xyz_R + 3 * k;
    const core::Vec3 p_B = R_BR * (core::Vec3(p[0], p[1], p[2]) - p_RO_R);
    const long i = std::lround((p_B.x() - map_.x0_m) / a);
    const long j = std::lround((p_B.y() - map_.y0_m) / a);
    if (i < 0 || j < 0 || i >= nx || j >= ny) continue;
    double& h = heights_[static_cast<size_t>(i * ny + j)];
    if (!(h >= p_B.z())) h = p_B.z();  // NaN (empty) or lower: take this point
  }
  return &map_;
}

BuiltinController::BuiltinController(std::unique_ptr<FlipperController> inner)
    : inner_(std::move(inner)), name_(inner_->name()) {}

void BuiltinController::tick(const api::TickInput& in, api::TickOutput& out) {
  ControlInput input;
  input.time_s = in.time_s;
  if (in.cloud_xyz_R != nullptr) {
    cloud_.points_R.resize(in.cloud_size);
    for (size_t i = 0; i < in.cloud_size; ++i) {
      const double* p = in.cloud_xyz_R + 3 * i;
      cloud_.points_R[i] = core::Vec3(p[0], p[1], p[2]);
    }
    cloud_.time_s.clear();
    cloud_.stamp_s = in.cloud_stamp_s;
    input.cloud = &cloud_;
  }
  input.roll_rad = in.roll_rad;
  input.pitch_rad = in.pitch_rad;
  for (int f = 0; f < 4; ++f) {
    input.joint_angles_rad[f] = in.joint_angles_rad[f];
    input.joint_velocities_radps[f] = in.joint_velocities_radps[f];
  }
  input.command = {in.command_v_mps, in.command_omega_radps};
  const Kinematics kinematics = from_api(*in.kinematics);
  input.kinematics = &kinematics;
  last_ = inner_->tick(input);
  for (int f = 0; f < 4; ++f) out.joint_targets_rad[f] = last_.joint_targets_rad[f];
  out.has_belt_speed = last_.belt_speed_override_mps.has_value();
  out.belt_speed_mps = last_.belt_speed_override_mps.value_or(0.0);
  // mode_name() returns views of string literals: NUL-terminated, valid forever.
  out.mode = last_.mode == Mode::kNone ? nullptr : mode_name(last_.mode).data();
}

}  // namespace crawlbench::hosting
