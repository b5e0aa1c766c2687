#include "analysis/gate_run.hpp"

#include <cmath>

#include "analysis/aggregate.hpp"
#include "batch/records.hpp"
#include "batch/run_context.hpp"
#include "core/error.hpp"

namespace crawlbench::analysis {

using batch::check_run_context;
using batch::is_non_negative_integer;
using batch::read_json_file;
using batch::read_records;
using batch::scenario_order_of_context;
using batch::statistics_of_context;
using batch::StatisticsConfig;
using batch::trial_compute;
using batch::trial_id;
using batch::TrialCompute;
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kBaselineKind = "crawlbench-baseline";

json number_or_null(const std::optional<double>& x) {
  return x && std::isfinite(*x) ? json(*x) : json(nullptr);
}

std::optional<double> optional_number(const json& j) {
  if (j.is_number()) return j.get<double>();
  return std::nullopt;
}

/// A scenario object of summary.json (or of a baseline file) as the gate sees it.
GateScenario scenario_from_summary(const json& s, const std::string& where) {
  GateScenario g;
  try {
    g.name = s.at("scenario").get<std::string>();
    g.trials = s.at("trials").get<size_t>();
    g.successes = s.at("successes").get<size_t>();
    g.errors = s.value("errors", size_t{0});
    const json& interval = s.at("success_interval");
    g.success_interval = {interval.at("lower").get<double>(), interval.at("upper").get<double>()};
    g.interval_confidence = interval.value("confidence", 0.95);
    if (s.contains("tilt") && s["tilt"].contains("max_tilt_rad")) {
      g.p95_max_tilt_rad = optional_number(s["tilt"]["max_tilt_rad"].value("p95", json()));
    }
    g.collision_rate = optional_number(s.value("collision_rate", json()));
    g.wall_time_s = s.value("wall_time_s", 0.0);
    g.sim_time_s = s.value("sim_time_s", 0.0);
    if (s.contains("compute") && s["compute"].is_object()) {
      const json& c = s["compute"];
      if (c.contains("tick_cpu_us") && c["tick_cpu_us"].is_object()) {
        g.tick_cpu_p99_max_us = optional_number(c["tick_cpu_us"].value("p99_max", json()));
      }
      if (c.contains("tick_cpu_norm_us") && c["tick_cpu_norm_us"].is_object()) {
        g.tick_cpu_p50_norm_us = optional_number(c["tick_cpu_norm_us"].value("p50", json()));
      }
      g.real_time_factor_norm = optional_number(c.value("real_time_factor_norm", json()));
      g.compute_sim_time_s = c.value("sim_time_s", 0.0);
    }
    if (s.contains("failure_clusters") && s["failure_clusters"].is_array()) {
      for (const json& cluster : s["failure_clusters"]) {
        g.failure_mechanisms[cluster.at("mechanism").get<std::string>()] +=
            cluster.at("trials").get<size_t>();
      }
    }
  } catch (const json::exception& e) {
    throw core::InputError(where + ": a scenario lacks a field the gate needs: " + e.what());
  }
  if (g.successes > g.trials) throw core::InputError(where + ": successes > trials in " + g.name);
  return g;
}

json scenario_json(const GateScenario& g) {
  json mechanisms = json::array();
  for (const auto& [mechanism, trials] : g.failure_mechanisms) {
    mechanisms.push_back({{"mechanism", mechanism}, {"trials", trials}});
  }
  return {{"scenario", g.name},
          {"trials", g.trials},
          {"successes", g.successes},
          {"errors", g.errors},
          {"success_rate", g.trials ? json(g.success_rate()) : json(nullptr)},
          {"success_interval",
           {{"lower", g.success_interval.lower},
            {"upper", g.success_interval.upper},
            {"confidence", g.interval_confidence},
            {"method", "wilson"}}},
          {"tilt", {{"max_tilt_rad", {{"p95", number_or_null(g.p95_max_tilt_rad)}}}}},
          {"collision_rate", number_or_null(g.collision_rate)},
          {"wall_time_s", g.wall_time_s},
          {"sim_time_s", g.sim_time_s},
          {"compute",
           {{"tick_cpu_us", {{"p99_max", number_or_null(g.tick_cpu_p99_max_us)}}},
            {"tick_cpu_norm_us", {{"p50", number_or_null(g.tick_cpu_p50_norm_us)}}},
            {"real_time_factor_norm", number_or_null(g.real_time_factor_norm)},
            {"sim_time_s", g.compute_sim_time_s}}},
          {"failure_clusters", mechanisms}};
}

GateTrial trial_from_json(const json& r, const std::string& where) {
  GateTrial t;
  try {
    t.trial_id = r.at("trial_id").get<std::string>();
    const json& seed = r.at("seed");
    if (!is_non_negative_integer(seed)) {
      throw core::FileError(where + ": trial '" + t.trial_id +
                            "': \"seed\" must be an integer in [0, 2^64), got " +
                            seed.dump(-1, ' ', false, json::error_handler_t::replace));
    }
    t.seed = seed.get<uint64_t>();
    t.parameters = r.value("parameters", json::object());
    t.outcome = r.value("outcome", "");
    t.success = t.outcome == "success";
    if (const std::optional<TrialCompute> c = trial_compute(r)) {
      t.tick_cpu_p50_norm_us = c->normalised(c->tick_cpu_p50_us);  // a record
    } else if (r.contains("tick_cpu_p50_norm_us")) {
      t.tick_cpu_p50_norm_us = optional_number(r["tick_cpu_p50_norm_us"]);  // a baseline file
    }
  } catch (const json::exception& e) {
    throw core::InputError(where + ": a trial lacks a field the gate needs: " + e.what());
  }
  return t;
}

/// Attaches trials (records or a baseline file's compact trials) to their scenarios.
void attach_trials(GateRun& run, const json& trials, const std::string& where) {
  std::map<std::string, GateScenario*> by_name;
  for (GateScenario& s : run.scenarios) by_name[s.name] = &s;
  if (!trials.is_array()) throw core::FileError(where + ": \"trials\" must be a list");
  for (const json& r : trials) {
    if (!r.is_object() || (r.contains("scenario") && !r["scenario"].is_string())) {
      throw core::FileError(where + ": a trial must be an object with a \"scenario\" name, got " +
                            r.dump(-1, ' ', false, json::error_handler_t::replace));
    }
    const std::string scenario = r.value("scenario", "");
    auto it = by_name.find(scenario);
    if (it == by_name.end()) {
      throw core::InputError(where + ": trial of unknown scenario '" + scenario + "'");
    }
    it->second->trial_list.push_back(trial_from_json(r, where));
  }
  run.has_trials = true;
}

}  // namespace

const GateScenario* GateRun::find(const std::string& name) const {
  for (const GateScenario& s : scenarios) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

GateRun gate_run_from_records(const json& context, const std::vector<json>& records) {
  check_run_context(context, "run.json");
  const StatisticsConfig stats = statistics_of_context(context);
  const auto order = scenario_order_of_context(context);
  const json summary = summarize(records, order, stats);
  GateRun run;
  run.context = context;
  for (const json& s : summary["scenarios"]) {
    run.scenarios.push_back(scenario_from_summary(s, "records"));
  }
  attach_trials(run, json(records), "records");
  return run;
}

GateRun read_gate_run(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    for (const char* name : {"run.json", "trials.jsonl"}) {
      if (!fs::exists(path / name, ec)) {
        throw core::InputError(path.string() + " is not a results folder: no " + name);
      }
    }
    GateRun run = gate_run_from_records(read_json_file(path / "run.json"),
                                        read_records(path / "trials.jsonl"));
    run.source = path.string();
    return run;
  }
  if (!fs::exists(path, ec))
    throw core::InputError("no such baseline or results: " + path.string());
  const json j = read_json_file(path);
  if (!j.is_object() || !j.contains("scenarios") || !j["scenarios"].is_array()) {
    throw core::InputError(path.string() +
                           " is neither a summary.json nor a baseline file (no \"scenarios\")");
  }
  if (j.contains("kind") && !j["kind"].is_string()) {
    throw core::FileError(path.string() + ": \"kind\" must be a string, got " + j["kind"].dump());
  }
  GateRun run;
  run.source = path.string();
  run.context = j.value("context", json::object());
  check_run_context(run.context, path.string() + ": context");
  for (const json& s : j["scenarios"]) {
    run.scenarios.push_back(scenario_from_summary(s, path.string()));
  }
  if (j.value("kind", "") == kBaselineKind && j.contains("trials")) {
    attach_trials(run, j["trials"], path.string());
  }
  return run;
}

json baseline_json(const GateRun& run) {
  json scenarios = json::array();
  json trials = json::array();
  for (const GateScenario& s : run.scenarios) {
    scenarios.push_back(scenario_json(s));
    for (const GateTrial& t : s.trial_list) {
      trials.push_back({{"trial_id", t.trial_id},
                        {"scenario", s.name},
                        {"seed", t.seed},
                        {"parameters", t.parameters},
                        {"outcome", t.outcome},
                        {"tick_cpu_p50_norm_us", number_or_null(t.tick_cpu_p50_norm_us)}});
    }
  }
  json j = {{"kind", kBaselineKind},
            {"format_version", 1},
            {"context", run.context},
            {"scenarios", scenarios}};
  if (run.has_trials) j["trials"] = trials;
  return j;
}
}  // namespace crawlbench::analysis
