#include "batch/records.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/robot_part.hpp"
#include "core/version.hpp"

namespace crawlbench::batch {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }
json number(const std::optional<double>& x) { return x ? number(*x) : json(nullptr); }

json yaml_value(const YAML::Node& node) {
  if (node.IsScalar()) {
    const std::string& text = node.Scalar();
    long long i = 0;
    double d = 0.0;
    if (YAML::convert<long long>::decode(node, i) &&
        text.find_first_of(".eE") == std::string::npos) {
      return json(static_cast<int64_t>(i));
    }
    if (YAML::convert<double>::decode(node, d) && std::isfinite(d)) return json(d);
    return json(text);
  }
  if (!node.IsDefined() || node.IsNull()) return json(nullptr);
  return json(emit_yaml(node));
}

json metrics_json(const TrialMetrics& m) {
  json j = json::object();
  j["sim_time_s"] = number(m.sim_time_s);
  j["time_to_goal_s"] = number(m.time_to_goal_s);
  j["distance_made_good_m"] = number(m.distance_made_good_m);
  j["max_abs_pitch_rad"] = number(m.max_abs_pitch_rad);
  j["p95_abs_pitch_rad"] = number(m.p95_abs_pitch_rad);
  j["rms_pitch_rad"] = number(m.rms_pitch_rad);
  j["max_abs_roll_rad"] = number(m.max_abs_roll_rad);
  j["p95_abs_roll_rad"] = number(m.p95_abs_roll_rad);
  j["rms_roll_rad"] = number(m.rms_roll_rad);
  j["max_tilt_rad"] = number(m.max_tilt_rad);
  j["time_above_tilt_s"] = number(m.time_above_tilt_s);
  j["min_stability_angle_rad"] = number(m.min_stability_angle_rad);
  j["min_force_angle_measure_Nm"] = number(m.min_force_angle_measure_Nm);
  j["hull_collisions"] = m.hull_collisions;
  j["hull_collision_time_s"] = number(m.hull_collision_time_s);
  j["hull_peak_impulse_Ns"] = number(m.hull_peak_impulse_Ns);
  j["sensor_contacts"] = m.sensor_contacts;
  j["chassis_below_axle_time_s"] = number(m.chassis_below_axle_time_s);
  j["flipper_frontal_impacts"] = m.flipper_frontal_impacts;
  j["flipper_peak_impact_Ns"] = number(m.flipper_peak_impact_Ns);
  // Per flipper as an object (LF, LB, RF, RB) plus the sum over the four.
  auto per_flipper = [&](const char* key, const std::array<double, 4>& values) {
    json object = json::object();
    double total = 0.0;
    for (size_t i = 0; i < 4; ++i) {
      object[core::kFlipperNames[i]] = number(values[i]);
      total += values[i];
    }
    j[key] = object;
    return total;
  };
  json rises = json::object();
  for (size_t i = 0; i < 4; ++i) rises[core::kFlipperNames[i]] = number(m.flipper_first_rise_s[i]);
  j["flipper_first_rise_s"] = rises;
  j["flipper_side_contacts"] = m.flipper_side_contacts;
  j["flipper_side_contact_total_s"] =
      number(per_flipper("flipper_side_contact_time_s", m.flipper_side_contact_time_s));
  j["mode_switches"] = m.mode_switches;
  json modes = json::object();
  for (const auto& [mode, t] : m.time_in_mode_s) modes[mode.empty() ? "none" : mode] = number(t);
  j["time_in_mode_s"] = modes;
  j["flipper_travel_total_rad"] = number(per_flipper("flipper_travel_rad", m.flipper_travel_rad));
  j["joint_energy_J"] = number(m.joint_energy_J);
  j["energy_injected_J"] = number(m.energy_injected_J);
  j["nonphysical_events"] = m.nonphysical_events;
  j["map_missing_reads"] = m.map_missing_reads;
  j["map_missing_read_share"] =
      m.map_missing_read_share ? number(*m.map_missing_read_share) : json(nullptr);
  json end_angles = json::object(), end_targets = json::object();
  for (size_t i = 0; i < 4; ++i) {
    end_angles[core::kFlipperNames[i]] = number(m.end.joint_angle_rad[i]);
    end_targets[core::kFlipperNames[i]] = number(m.end.joint_target_rad[i]);
  }
  j["end"] = {{"time_s", number(m.end.time_s)},
              {"x_m", number(m.end.p_WR.x())},
              {"y_m", number(m.end.p_WR.y())},
              {"z_m", number(m.end.p_WR.z())},
              {"roll_rad", number(m.end.roll_rad)},
              {"pitch_rad", number(m.end.pitch_rad)},
              {"mode", m.end.mode},
              {"flipper_angle_rad", end_angles},
              {"flipper_target_rad", end_targets},
              {"recent_contacts", m.end.recent_contacts},
              {"recent_terrain", m.end.recent_terrain}};
  j["steps"] = m.steps;
  return j;
}

json identity(const std::string& suite, const std::string& scenario, uint64_t index,
              uint64_t seed) {
  json j = json::object();
  j["trial_id"] = scenario + "#" + std::to_string(index);
  j["suite"] = suite;
  j["scenario"] = scenario;
  j["trial_index"] = index;
  j["seed"] = seed;
  const core::BuildInfo& info = core::build_info();
  j["version"] = info.version;
  j["revision"] = info.git_revision;
  return j;
}

std::string csv_field(const json& v) {
  std::string text;
  if (v.is_null()) return "";
  if (v.is_string()) {
    text = v.get<std::string>();
  } else {
    text = v.dump();
  }
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

void flatten(const json& v, const std::string& prefix, std::map<std::string, json>& out) {
  if (v.is_object()) {
    for (const auto& [key, value] : v.items()) flatten(value, prefix + "." + key, out);
  } else {
    out[prefix] = v;
  }
}

// What every reader of records (resume, merge, the summary, the report, the gate, the history)
// relies on: an object whose fields, where present, have the types trial_record() writes.
// Fields may be absent (records of older versions lack newer metrics). Returns the problem, or
// "" for a record of the right shape.
// metrics.end (EndState): numbers, the mode, per-flipper numbers, a list of part names and the
// terrain features per part.
std::string end_state_problem(const json& end) {
  if (!end.is_object()) return "not an object";
  const auto strings = [](const json& v) {
    return v.is_array() &&
           std::all_of(v.begin(), v.end(), [](const json& s) { return s.is_string(); });
  };
  for (const auto& [key, value] : end.items()) {
    bool ok = false;
    if (key == "mode") {
      ok = value.is_string();
    } else if (key == "recent_contacts") {
      ok = strings(value);
    } else if (key == "recent_terrain") {
      ok = value.is_object() && std::all_of(value.begin(), value.end(), strings);
    } else if (value.is_object()) {
      ok = std::all_of(value.begin(), value.end(),
                       [](const json& v) { return v.is_number() || v.is_null(); });
    } else {
      ok = value.is_number() || value.is_null();
    }
    if (!ok) return "'" + key + "' has the wrong type";
  }
  return "";
}

std::string record_shape_problem(const json& r) {
  if (!r.is_object()) return "a record must be a JSON object";
  const auto is_number_or_null = [](const json& v) { return v.is_number() || v.is_null(); };
  for (const char* key :
       {"trial_id", "suite", "scenario", "outcome", "message", "version", "revision"}) {
    if (r.contains(key) && !r[key].is_string()) return std::string("'") + key + "' is not a string";
  }
  if (r.contains("scenario_hash") && !r["scenario_hash"].is_string() &&
      !r["scenario_hash"].is_null()) {
    return "'scenario_hash' is not a string or null";
  }
  for (const char* key : {"trial_index", "seed"}) {
    if (r.contains(key) && !r[key].is_number_unsigned()) {
      return std::string("'") + key + "' is not a non-negative integer";
    }
  }
  for (const char* key : {"grid_point", "repetition"}) {
    if (r.contains(key) && !r[key].is_number_unsigned() && !r[key].is_null()) {
      return std::string("'") + key + "' is not a non-negative integer or null";
    }
  }
  for (const std::string& key : wall_time_fields()) {
    if (r.contains(key) && !is_number_or_null(r[key])) return "'" + key + "' is not a number";
  }
  if (r.contains("search")) {
    if (!r["search"].is_object()) return "'search' is not an object";
    for (const auto& [key, value] : r["search"].items()) {
      if (!value.is_number()) return "'search." + key + "' is not a number";
    }
  }
  if (r.contains("parameters") && !r["parameters"].is_object()) {
    return "'parameters' is not an object";
  }
  if (r.contains("compute")) {
    const json& compute = r["compute"];
    if (!compute.is_null() && !compute.is_object()) return "'compute' is not an object or null";
    if (compute.is_object()) {
      for (const auto& [key, value] : compute.items()) {
        // A number, a flag, or an object of numbers (p50, p99, max).
        const bool ok =
            is_number_or_null(value) || value.is_boolean() ||
            (value.is_object() && std::all_of(value.begin(), value.end(), is_number_or_null));
        if (!ok) return "'compute." + key + "' is not a number, a flag or an object of numbers";
      }
    }
  }
  if (r.contains("flags")) {
    const json& flags = r["flags"];
    if (!flags.is_array() ||
        !std::all_of(flags.begin(), flags.end(), [](const json& f) { return f.is_string(); })) {
      return "'flags' is not a list of strings";
    }
  }
  if (r.contains("metrics")) {
    const json& metrics = r["metrics"];
    if (!metrics.is_object()) return "'metrics' is not an object";
    for (const auto& [key, value] : metrics.items()) {
      if (key == "end") {
        if (const std::string problem = end_state_problem(value); !problem.empty()) {
          return "metric 'end': " + problem;
        }
        continue;
      }
      // A number, null, or an object of them (per flipper, per mode).
      const bool ok =
          is_number_or_null(value) ||
          (value.is_object() && std::all_of(value.begin(), value.end(), is_number_or_null));
      if (!ok) return "metric '" + key + "' is not a number, null or an object of numbers";
    }
  }
  return "";
}

}  // namespace

const std::vector<std::string>& wall_time_fields() {
  static const std::vector<std::string> fields = {"wall_time_s", "real_time_factor"};
  return fields;
}

json trial_record(const Trial& trial, const TrialResult& result) {
  json j = identity(trial.suite, trial.scenario, trial.index, trial.seed);
  j["grid_point"] = trial.grid_point;
  j["repetition"] = trial.repetition;
  j["scenario_hash"] = trial.scenario_hash;
  json params = json::object();
  for (const ParameterValue& p : trial.parameters) params[p.key_path] = yaml_value(p.value);
  j["parameters"] = params;
  if (!trial.overrides.empty()) {
    json search = json::object();
    for (const auto& [key, value] : trial.overrides) search[key] = value;
    j["search"] = search;
  }
  j["outcome"] = to_string(result.outcome);
  j["message"] = result.message;
  j["flags"] = result.flags;
  j["metrics"] = metrics_json(result.metrics);
  j["wall_time_s"] = number(result.wall_time_s);
  j["real_time_factor"] =
      result.wall_time_s > 0.0 ? number(result.metrics.sim_time_s / result.wall_time_s) : json();
  j["compute"] = compute_json(result.compute);
  return j;
}

json unresolved_trial_record(const std::string& suite, const std::string& scenario, uint64_t index,
                             uint64_t seed, const std::string& message) {
  json j = identity(suite, scenario, index, seed);
  j["grid_point"] = nullptr;
  j["repetition"] = nullptr;
  j["scenario_hash"] = nullptr;
  j["parameters"] = json::object();
  j["outcome"] = "error";
  j["message"] = message;
  j["flags"] = json::array({"unresolved"});
  j["metrics"] = json::object();
  j["wall_time_s"] = 0.0;
  j["real_time_factor"] = nullptr;
  return j;
}

json without_wall_time(json record) {
  for (const std::string& f : wall_time_fields()) record.erase(f);
  record.erase("compute");
  return record;
}

std::string record_line(const json& record) {
  // dump() writes NaN and infinities as null: a record never holds NaN.
  return record.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
}

bool is_non_negative_integer(const json& value) {
  return value.is_number_unsigned() || (value.is_number_integer() && value.get<int64_t>() >= 0);
}

json read_json_file(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw core::FileError("cannot read " + file.string());
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    // parse_error, and out_of_range for a number beyond a double's range ("1e999").
    throw core::FileError(file.string() + ": not valid JSON: " + e.what());
  }
}

std::vector<json> read_records(const fs::path& file, size_t* dropped) {
  std::vector<json> records;
  if (dropped) *dropped = 0;
  std::ifstream in(file, std::ios::binary);
  if (!in) return records;
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  size_t begin = 0;
  size_t line_number = 0;
  while (begin < text.size()) {
    ++line_number;
    const size_t end = text.find('\n', begin);
    const bool complete = end != std::string::npos;
    const std::string line = text.substr(begin, complete ? end - begin : std::string::npos);
    begin = complete ? end + 1 : text.size();
    if (line.empty()) continue;
    try {
      records.push_back(json::parse(line));
      if (!complete) {
        // Parsed but unterminated: the writer always ends a record with '\n', so the line may
        // have been cut exactly at a closing brace. It is still a whole record; keep it.
      }
    } catch (const json::exception& e) {  // parse_error, or out_of_range for "1e999"
      if (!complete || begin >= text.size()) {
        if (dropped) ++*dropped;  // the last line, cut short by a kill
        continue;
      }
      throw core::FileError(file.string() + ":" + std::to_string(line_number) +
                            ": not a JSON record: " + e.what());
    }
    // Checked here, once, so that no reader meets a field of another type (nlohmann would
    // throw type_error from deep inside it: an internal error instead of this message).
    if (const std::string problem = record_shape_problem(records.back()); !problem.empty()) {
      throw core::FileError(file.string() + ":" + std::to_string(line_number) +
                            ": not a trial record: " + problem);
    }
  }
  return records;
}

void sort_records(std::vector<json>& records, const std::vector<std::string>& scenario_order) {
  std::map<std::string, size_t> rank;
  for (size_t i = 0; i < scenario_order.size(); ++i) rank.emplace(scenario_order[i], i);
  auto key = [&](const json& r) {
    const std::string scenario = r.value("scenario", "");
    const auto it = rank.find(scenario);
    return std::make_tuple(it == rank.end() ? rank.size() : it->second, scenario,
                           r.value("trial_index", uint64_t{0}));
  };
  std::stable_sort(records.begin(), records.end(),
                   [&](const json& a, const json& b) { return key(a) < key(b); });
}

RecordWriter::RecordWriter(const fs::path& file) : file_(file) {
  fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw core::FileError("cannot open " + file.string() +
                          " for appending: " + std::strerror(errno));
  }
}

RecordWriter::~RecordWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void RecordWriter::append(const json& record) {
  const std::string line = record_line(record);
  std::lock_guard<std::mutex> lock(mutex_);
  // The folder's lock makes this the only writer, so the end of the file is where the line
  // starts; a write the system refuses part of (a full disk) is cut back to it, and the file
  // never holds half a record.
  const off_t start = ::lseek(fd_, 0, SEEK_END);
  // One write() of the whole line on an O_APPEND descriptor: the kernel has it once write
  // returns, so SIGKILL of this process cannot lose it (only a machine crash could).
  size_t written = 0;
  while (written < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + written, line.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      const bool cut_back = start >= 0 && ::ftruncate(fd_, start) == 0;
      throw core::FileError("cannot write " + file_.string() + ": " + reason + " (trial " +
                            record.value("trial_id", "?") + " is not recorded" +
                            (cut_back || written == 0 ? ""
                                                      : "; its partial line stays, and " +
                                                            std::string("resume drops it")) +
                            ")");
    }
    written += static_cast<size_t>(n);
  }
}

/// The record's compute block in trials.csv, after the wall-time columns (µs).
constexpr const char* kComputeColumns[] = {"tick_cpu_p50_us",      "tick_cpu_p99_us",
                                           "tick_cpu_max_us",      "tick_wall_p99_us",
                                           "tick_cpu_p50_norm_us", "tick_cpu_p99_norm_us"};

std::string records_csv(const std::vector<json>& records) {
  static const std::vector<std::string> kIdentity = {
      "trial_id", "suite",   "scenario", "trial_index",   "grid_point", "repetition", "seed",
      "outcome",  "message", "flags",    "scenario_hash", "version",    "revision"};
  std::vector<std::map<std::string, json>> flat(records.size());
  std::set<std::string> metric_columns, parameter_columns;
  for (size_t i = 0; i < records.size(); ++i) {
    if (records[i].contains("metrics")) flatten(records[i]["metrics"], "metrics", flat[i]);
    if (records[i].contains("parameters")) {
      for (const auto& [key, value] : records[i]["parameters"].items()) {
        flat[i]["param." + key] = value;
      }
    }
    for (const auto& [key, value] : flat[i]) {
      (key.rfind("param.", 0) == 0 ? parameter_columns : metric_columns).insert(key);
    }
  }
  std::ostringstream out;
  std::vector<std::string> header = kIdentity;
  header.insert(header.end(), parameter_columns.begin(), parameter_columns.end());
  header.insert(header.end(), metric_columns.begin(), metric_columns.end());
  for (const auto& f : wall_time_fields()) header.push_back(f);
  for (const char* f : kComputeColumns) header.push_back(f);
  for (size_t c = 0; c < header.size(); ++c) out << (c ? "," : "") << header[c];
  out << "\n";
  for (size_t i = 0; i < records.size(); ++i) {
    const json& r = records[i];
    bool first = true;
    auto put = [&](const json& v) {
      out << (first ? "" : ",") << csv_field(v);
      first = false;
    };
    for (const auto& key : kIdentity) {
      if (key == "flags" && r.contains("flags")) {
        std::string joined;
        for (const auto& f : r["flags"]) {
          if (!joined.empty()) joined += ';';
          joined += f.get<std::string>();
        }
        put(json(joined));
      } else {
        put(r.contains(key) ? r[key] : json());
      }
    }
    for (const auto& key : parameter_columns) put(flat[i].count(key) ? flat[i][key] : json());
    for (const auto& key : metric_columns) put(flat[i].count(key) ? flat[i][key] : json());
    for (const auto& f : wall_time_fields()) put(r.contains(f) ? r[f] : json());
    const std::optional<TrialCompute> compute = trial_compute(r);
    if (compute) {
      for (double v : {compute->tick_cpu_p50_us, compute->tick_cpu_p99_us, compute->tick_cpu_max_us,
                       compute->tick_wall_p99_us, compute->normalised(compute->tick_cpu_p50_us),
                       compute->normalised(compute->tick_cpu_p99_us)}) {
        put(json(v));
      }
    } else {
      for (size_t c = 0; c < std::size(kComputeColumns); ++c) put(json());
    }
    out << "\n";
  }
  return out.str();
}

std::string trajectory_csv(const std::vector<TrajectoryRow>& rows) {
  std::ostringstream out;
  out.precision(9);
  out << "time_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,"
         "angle_LF_rad,angle_LB_rad,angle_RF_rad,angle_RB_rad,"
         "target_LF_rad,target_LB_rad,target_RF_rad,target_RB_rad,mode\n";
  for (const TrajectoryRow& r : rows) {
    out << r.time_s << ',' << r.p_WR.x() << ',' << r.p_WR.y() << ',' << r.p_WR.z() << ','
        << r.roll_rad << ',' << r.pitch_rad << ',' << r.yaw_rad;
    for (double a : r.joint_angle_rad) out << ',' << a;
    for (double a : r.joint_target_rad) out << ',' << a;
    out << ',' << csv_field(json(r.mode)) << '\n';
  }
  return out.str();
}

std::string debris_track_csv(const std::vector<TrajectoryRow>& rows) {
  std::ostringstream out;
  out.precision(9);
  bool any = false;
  for (const TrajectoryRow& r : rows) {
    for (const DebrisPose& d : r.moved_debris) {
      if (!any) out << "time_s,piece,x_m,y_m,z_m,qw,qx,qy,qz\n";
      any = true;
      const core::Vec3 p = d.X_WP.translation();
      const Eigen::Quaterniond q(d.X_WP.linear());
      out << r.time_s << ',' << d.piece << ',' << p.x() << ',' << p.y() << ',' << p.z() << ','
          << q.w() << ',' << q.x() << ',' << q.y() << ',' << q.z() << '\n';
    }
  }
  return any ? out.str() : std::string();
}

std::string debris_track_file_name(const std::string& trial_id) {
  return std::filesystem::path(trajectory_file_name(trial_id)).stem().string() + ".debris.csv";
}

std::string trajectory_file_name(const std::string& trial_id) {
  std::string name;
  for (char c : trial_id) {
    if (c == '#') {
      name += "__";
    } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') {
      name += c;
    } else {
      name += '_';
    }
  }
  return name + ".csv";
}

}  // namespace crawlbench::batch
