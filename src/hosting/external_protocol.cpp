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

namespace {

/// `,"key":value` (the object's opening brace is written by the caller).
void append_field(std::string& out, const char* key, double value) {
  out += ",\"";
  out += key;
  out += "\":";
  append_number(out, value);
}
void append_field(std::string& out, const char* key, const double* values, int n) {
  out += ",\"";
  out += key;
  out += "\":";
  append_array(out, values, n);
}

}  // namespace

void write_tick_request(std::string& out, const api::TickInput& in, bool with_cloud, bool with_map,
                        const api::ElevationMap* map) {
  out = "{\"type\":\"tick\"";
  append_field(out, "time_s", in.time_s);
  append_field(out, "roll_rad", in.roll_rad);
  append_field(out, "pitch_rad", in.pitch_rad);
  append_field(out, "angular_velocity_R", in.angular_velocity_R, 3);
  append_field(out, "joint_angles_rad", in.joint_angles_rad, 4);
  append_field(out, "joint_velocities_radps", in.joint_velocities_radps, 4);
  out += ",\"command\":{\"v_mps\":";
  append_number(out, in.command_v_mps);
  append_field(out, "omega_radps", in.command_omega_radps);
  const api::Kinematics& k = *in.kinematics;
  out += "},\"kinematics\":{\"body_length_m\":";
  append_number(out, k.body_length_m);
  append_field(out, "body_width_m", k.body_width_m);
  append_field(out, "flipper_length_m", k.flipper_length_m);
  append_field(out, "flipper_width_m", k.flipper_width_m);
  append_field(out, "pulley_radius_m", k.pulley_radius_m);
  append_field(out, "joint_centre_R", k.joint_centre_R, 3);
  out += '}';
  if (with_cloud) {
    out += ",\"cloud\":";
    if (in.cloud_xyz_R == nullptr) {
      out += "null";
    } else {
      out += "{\"stamp_s\":";
      append_number(out, in.cloud_stamp_s);
      out += ",\"points_R\":[";
      for (size_t i = 0; i < in.cloud_size; ++i) {
        if (i > 0) out += ',';
        append_array(out, in.cloud_xyz_R + 3 * i, 3);
      }
      out += "]}";
    }
  }
  if (with_map) {
    out += ",\"elevation_map\":";
    if (map == nullptr) {
      out += "null";
    } else {
      out += "{\"cells_x\":" + std::to_string(map->cells_x) +
             ",\"cells_y\":" + std::to_string(map->cells_y);
      append_field(out, "resolution_m", map->resolution_m);
      append_field(out, "x0_m", map->x0_m);
      append_field(out, "y0_m", map->y0_m);
      out += ",\"heights_m\":[";  // one list per x row, null where no point fell
      for (size_t i = 0; i < map->cells_x; ++i) {
        if (i > 0) out += ',';
        append_array(out, map->heights_m + i * map->cells_y, static_cast<int>(map->cells_y));
      }
      out += "]}";
    }
  }
  out += "}\n";
}

}  // namespace crawlbench::hosting
