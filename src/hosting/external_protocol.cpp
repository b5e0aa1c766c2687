#include "hosting/external_protocol.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>

namespace crawlbench::hosting {
namespace {

/// The first 80 characters of a line, for messages.
std::string excerpt(const std::string& line) {
  std::string out = line.size() > 80 ? line.substr(0, 80) + "..." : line;
  for (char& c : out) {
    if (c < 0x20 || c > 0x7e) c = '?';
  }
  return "'" + out + "'";
}

/// The reply's "type" when it is a string; "" when absent or of another kind (json::value()
/// would throw a type_error for a non-string "type", which is a wrong reply, not a crash).
std::string reply_type(const nlohmann::json& reply) {
  const auto type = reply.find("type");
  return type != reply.end() && type->is_string() ? type->get<std::string>() : std::string();
}

}  // namespace

HelloReply parse_hello_reply(const std::string& line) {
  const nlohmann::json reply = nlohmann::json::parse(line, nullptr, false);
  if (!reply.is_object() || reply_type(reply) != "hello") {
    throw ExternalReplyError("answered hello with " + excerpt(line) +
                             ", not {\"type\": \"hello\", \"protocol\": 1, ...}");
  }
  const auto protocol = reply.find("protocol");
  // Compared as a 64-bit integer: get<int>() would wrap 4294967297 to protocol 1.
  if (protocol == reply.end() || !protocol->is_number_integer() ||
      protocol->get<int64_t>() != kExternalProtocolVersion) {
    throw ExternalReplyError(
        "speaks protocol " + (protocol == reply.end() ? std::string("(none)") : protocol->dump()) +
        "; this crawlbench speaks protocol " + std::to_string(kExternalProtocolVersion));
  }
  HelloReply hello;
  if (auto n = reply.find("name"); n != reply.end() && n->is_string()) {
    hello.name = n->get<std::string>();
  }
  if (auto inputs = reply.find("inputs"); inputs != reply.end()) {
    if (!inputs->is_array()) throw ExternalReplyError("hello: 'inputs' must be a list of names");
    for (const auto& input : *inputs) {
      if (input == "cloud") {
        hello.wants_cloud = true;
      } else if (input == "elevation_map") {
        hello.wants_map = true;
      } else {
        throw ExternalReplyError("hello: unknown input " + input.dump() +
                                 " (known: \"cloud\", \"elevation_map\")");
      }
    }
  }
  return hello;
}

void parse_ready_reply(const std::string& line) {
  const nlohmann::json reply = nlohmann::json::parse(line, nullptr, false);
  if (reply.is_discarded()) {
    throw ExternalReplyError("replied to reset with invalid JSON: " + excerpt(line));
  }
  if (reply.is_object() && reply.contains("error") && reply["error"].is_string()) {
    throw ExternalReplyError("refused the reset: " + reply["error"].get<std::string>());
  }
  if (!reply.is_object() || reply_type(reply) != "ready") {
    throw ExternalReplyError("replied to reset with " + excerpt(line) +
                             ", not {\"type\": \"ready\"}");
  }
}

void parse_tick_reply(const std::string& line, const std::string& at, api::TickOutput& out,
                      std::string& mode) {
  nlohmann::json reply;
  try {
    reply = nlohmann::json::parse(line);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number beyond a double's range ("1e999").
    throw ExternalReplyError("replied to " + at + " with invalid JSON " + excerpt(line) + " (" +
                             e.what() + ")");
  }
  if (!reply.is_object()) {
    throw ExternalReplyError("replied to " + at + " with " + excerpt(line) + ", not an object");
  }
  if (auto e = reply.find("error"); e != reply.end()) {
    throw ExternalReplyError("reported an error at " + at + ": " +
                             (e->is_string() ? e->get<std::string>() : e->dump()));
  }
  const auto targets = reply.find("targets_rad");
  if (targets == reply.end() || !targets->is_array() || targets->size() != 4) {
    throw ExternalReplyError("replied to " + at + " with " + excerpt(line) +
                             ": no \"targets_rad\" list of 4 numbers (LF, LB, RF, RB)");
  }
  for (int f = 0; f < 4; ++f) {
    const auto& value = (*targets)[f];
    if (!value.is_number()) {
      throw ExternalReplyError("replied to " + at + ": targets_rad[" + std::to_string(f) + "] is " +
                               value.dump() + ", not a number");
    }
    out.joint_targets_rad[f] = value.get<double>();
  }
  if (auto belt = reply.find("belt_speed_mps"); belt != reply.end() && !belt->is_null()) {
    if (!belt->is_number()) {
      throw ExternalReplyError("replied to " + at + ": belt_speed_mps is not a number or null");
    }
    out.has_belt_speed = true;
    out.belt_speed_mps = belt->get<double>();
  }
  if (auto m = reply.find("mode"); m != reply.end() && !m->is_null()) {
    if (!m->is_string())
      throw ExternalReplyError("replied to " + at + ": mode is not a string or null");
    mode = m->get<std::string>();
    out.mode = mode.c_str();
  }
}

void append_number(std::string& out, double value) {
  if (!std::isfinite(value)) {
    out += "null";
    return;
  }
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

void append_array(std::string& out, const double* values, int n) {
  out += '[';
  for (int i = 0; i < n; ++i) {
    if (i > 0) out += ',';
    append_number(out, values[i]);
  }
  out += ']';
}

void write_tick_request(std::string& out, const api::TickInput& in, bool with_cloud, bool with_map,
                        const api::ElevationMap* map) {
  std::string& m = out;
  m.clear();
  m += "{\"type\":\"tick\",\"time_s\":";
  append_number(m, in.time_s);
  m += ",\"roll_rad\":";
  append_number(m, in.roll_rad);
  m += ",\"pitch_rad\":";
  append_number(m, in.pitch_rad);
  m += ",\"angular_velocity_R\":";
  append_array(m, in.angular_velocity_R, 3);
  m += ",\"joint_angles_rad\":";
  append_array(m, in.joint_angles_rad, 4);
  m += ",\"joint_velocities_radps\":";
  append_array(m, in.joint_velocities_radps, 4);
  m += ",\"command\":{\"v_mps\":";
  append_number(m, in.command_v_mps);
  m += ",\"omega_radps\":";
  append_number(m, in.command_omega_radps);
  const api::Kinematics& k = *in.kinematics;
  m += "},\"kinematics\":{\"body_length_m\":";
  append_number(m, k.body_length_m);
  m += ",\"body_width_m\":";
  append_number(m, k.body_width_m);
  m += ",\"flipper_length_m\":";
  append_number(m, k.flipper_length_m);
  m += ",\"flipper_width_m\":";
  append_number(m, k.flipper_width_m);
  m += ",\"pulley_radius_m\":";
  append_number(m, k.pulley_radius_m);
  m += ",\"joint_centre_R\":";
  append_array(m, k.joint_centre_R, 3);
  m += '}';
  if (with_cloud) {
    m += ",\"cloud\":";
    if (in.cloud_xyz_R == nullptr) {
      m += "null";
    } else {
      m += "{\"stamp_s\":";
      append_number(m, in.cloud_stamp_s);
      m += ",\"points_R\":[";
      for (size_t i = 0; i < in.cloud_size; ++i) {
        if (i > 0) m += ',';
        append_array(m, in.cloud_xyz_R + 3 * i, 3);
      }
      m += "]}";
    }
  }
  if (with_map) {
    m += ",\"elevation_map\":";
    if (map == nullptr) {
      m += "null";
    } else {
      m += "{\"cells_x\":" + std::to_string(map->cells_x) +
           ",\"cells_y\":" + std::to_string(map->cells_y) + ",\"resolution_m\":";
      append_number(m, map->resolution_m);
      m += ",\"x0_m\":";
      append_number(m, map->x0_m);
      m += ",\"y0_m\":";
      append_number(m, map->y0_m);
      m += ",\"heights_m\":[";  // one list per x row, null where no point fell
      for (size_t i = 0; i < map->cells_x; ++i) {
        if (i > 0) m += ',';
        append_array(m, map->heights_m + i * map->cells_y, static_cast<int>(map->cells_y));
      }
      m += "]}";
    }
  }
  m += "}\n";
}

}  // namespace crawlbench::hosting
