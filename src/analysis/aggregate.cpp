#include "analysis/aggregate.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

#include "analysis/failures.hpp"
#include "analysis/success_curve.hpp"
#include "batch/compute.hpp"
#include "core/frames.hpp"
#include "core/robot_part.hpp"
#include "core/statistics.hpp"

namespace crawlbench::analysis {

using batch::kReferenceCalibrationUs;
using batch::StatisticsConfig;
using batch::trial_compute;
using batch::TrialCompute;
using core::Bin;
using core::bin_by_quantile;
using core::bin_categorical;
using core::bin_numeric;
using core::demonstrated_reliability;
using core::Interval;
using core::mean;
using core::percentile;
using core::wilson_interval;

namespace {

using nlohmann::json;

json number(const std::optional<double>& x) {
  return x && std::isfinite(*x) ? json(*x) : json(nullptr);
}

/// The numeric values of metrics[key] (or metrics[key][sub_key], for per-flipper objects)
/// over the records; absent and null values are skipped.
std::vector<double> metric_values(const std::vector<const json*>& records, const char* key,
                                  const char* sub_key = nullptr) {
  std::vector<double> v;
  for (const json* r : records) {
    if (!r->contains("metrics")) continue;
    const json& m = (*r)["metrics"];
    if (!m.contains(key)) continue;
    const json* value = &m[key];
    if (sub_key != nullptr) {
      if (!value->is_object() || !value->contains(sub_key)) continue;
      value = &(*value)[sub_key];
    }
    if (value->is_number()) v.push_back(value->get<double>());
  }
  return v;
}

bool is_success(const json& r) { return r.value("outcome", "") == "success"; }

/// The controller's compute over a group (src/batch/README.md, "Controller compute"): per-
/// trial tick percentiles summarised over the trials, raw and normalised to the reference
/// machine, and the real-time factor per CPU second on the reference machine (each trial's
/// CPU time normalised by its calibration).
json compute_stats(const std::vector<const json*>& group) {
  std::vector<double> p50, p99, max, norm_p50, norm_p99, wall_p99, calibration;
  double sim_time = 0.0, normalised_cpu = 0.0;
  for (const json* r : group) {
    const std::optional<TrialCompute> c = trial_compute(*r);
    if (!c) continue;
    p50.push_back(c->tick_cpu_p50_us);
    p99.push_back(c->tick_cpu_p99_us);
    max.push_back(c->tick_cpu_max_us);
    norm_p50.push_back(c->normalised(c->tick_cpu_p50_us));
    norm_p99.push_back(c->normalised(c->tick_cpu_p99_us));
    wall_p99.push_back(c->tick_wall_p99_us);
    calibration.push_back(c->calibration_cpu_us);
    const json& m = r->contains("metrics") ? (*r)["metrics"] : json::object();
    if (m.contains("sim_time_s") && m["sim_time_s"].is_number() && c->trial_cpu_s > 0.0) {
      sim_time += m["sim_time_s"].get<double>();
      normalised_cpu += c->trial_cpu_s * kReferenceCalibrationUs / c->calibration_cpu_us;
    }
  }
  const auto spread = [](const std::vector<double>& per_trial_p50,
                         const std::vector<double>& per_trial_p99) {
    return json{{"p50", number(percentile(per_trial_p50, 50))},
                {"p99", number(percentile(per_trial_p99, 50))},
                {"p99_max", number(percentile(per_trial_p99, 100))}};
  };
  json c = {{"trials", p50.size()},
            {"sim_time_s", sim_time},
            {"tick_cpu_us", spread(p50, p99)},
            {"tick_cpu_norm_us", spread(norm_p50, norm_p99)},
            {"tick_wall_p99_max_us", number(percentile(wall_p99, 100))},
            {"calibration_cpu_us", number(percentile(calibration, 50))},
            {"real_time_factor_norm",
             normalised_cpu > 0 ? json(sim_time / normalised_cpu) : json(nullptr)}};
  c["tick_cpu_us"]["max"] = number(percentile(max, 100));
  return c;
}

/// The statistics of one group of trials.
json group_stats(const std::vector<const json*>& group, const StatisticsConfig& stats) {
  json g = json::object();
  const size_t n = group.size();
  size_t successes = 0, errors = 0, started_in_goal = 0, with_collision = 0;
  std::map<std::string, size_t> outcomes;
  double sim_time = 0.0, wall_time = 0.0;
  for (const json* r : group) {
    const std::string outcome = r->value("outcome", "error");
    ++outcomes[outcome];
    if (outcome == "success") ++successes;
    if (outcome == "error") ++errors;
    if (r->contains("flags")) {
      for (const auto& f : (*r)["flags"]) started_in_goal += f == "started_in_goal" ? 1 : 0;
    }
    const json& m = r->contains("metrics") ? (*r)["metrics"] : json::object();
    if (m.value("hull_collisions", 0) > 0) ++with_collision;
    if (m.contains("sim_time_s") && m["sim_time_s"].is_number())
      sim_time += m["sim_time_s"].get<double>();
    if (r->contains("wall_time_s") && (*r)["wall_time_s"].is_number()) {
      wall_time += (*r)["wall_time_s"].get<double>();
    }
  }
  g["trials"] = n;
  g["successes"] = successes;
  g["errors"] = errors;
  g["started_in_goal"] = started_in_goal;
  g["outcomes"] = outcomes;
  g["success_rate"] = n ? json(static_cast<double>(successes) / n) : json(nullptr);
  const Interval w = wilson_interval(successes, n, stats.confidence);
  g["success_interval"] = {{"lower", w.lower},
                           {"upper", w.upper},
                           {"confidence", stats.confidence},
                           {"method", "wilson"}};
  g["reliability"] = {
      {"demonstrated", demonstrated_reliability(n, n - successes, stats.reliability_confidence)},
      {"confidence", stats.reliability_confidence},
      {"method", "clopper-pearson lower bound"}};
  const auto collisions = metric_values(group, "hull_collisions");
  g["collision_rate"] = number(mean(collisions));  // hull collisions per trial
  g["trials_with_collision"] = with_collision;
  const auto chassis_low = metric_values(group, "chassis_below_axle_time_s");
  g["trials_with_chassis_below_axle"] = static_cast<int>(
      std::count_if(chassis_low.begin(), chassis_low.end(), [](double v) { return v > 0; }));
  g["flipper_frontal_impacts_per_trial"] =
      number(mean(metric_values(group, "flipper_frontal_impacts")));
  const auto side_contacts = metric_values(group, "flipper_side_contacts");
  g["flipper_side_contacts_per_trial"] = number(mean(side_contacts));
  g["trials_with_flipper_side_contact"] = static_cast<int>(
      std::count_if(side_contacts.begin(), side_contacts.end(), [](double v) { return v > 0; }));
  json rises = json::object();
  for (const char* flipper : core::kFlipperNames) {
    rises[flipper] = metric_values(group, "flipper_first_rise_s", flipper).size();
  }
  g["trials_with_flipper_rise"] = rises;
  json tilt = json::object();
  for (const char* key : {"max_abs_pitch_rad", "max_abs_roll_rad", "max_tilt_rad"}) {
    const auto v = metric_values(group, key);
    tilt[key] = {{"p50", number(percentile(v, 50))},
                 {"p95", number(percentile(v, 95))},
                 {"max", number(percentile(v, 100))}};
  }
  g["tilt"] = tilt;
  std::vector<const json*> successful;
  for (const json* r : group) {
    if (is_success(*r)) successful.push_back(r);
  }
  const auto ttg = metric_values(successful, "time_to_goal_s");
  g["time_to_goal_s"] = {{"mean", number(mean(ttg))},
                         {"p50", number(percentile(ttg, 50))},
                         {"p95", number(percentile(ttg, 95))}};
  g["distance_made_good_m"] = {
      {"mean", number(mean(metric_values(group, "distance_made_good_m")))}};
  g["joint_energy_J"] = {{"mean", number(mean(metric_values(group, "joint_energy_J")))}};
  const auto injected = metric_values(group, "energy_injected_J");
  const auto nonphysical = metric_values(group, "nonphysical_events");
  g["energy_injected_J"] = {{"p50", number(percentile(injected, 50))},
                            {"max", number(percentile(injected, 100))}};
  g["trials_with_nonphysical_events"] = static_cast<int>(
      std::count_if(nonphysical.begin(), nonphysical.end(), [](double v) { return v > 0; }));
  const auto missing = metric_values(group, "map_missing_read_share");
  g["map_missing_read_share"] = {{"mean", number(mean(missing))},
                                 {"max", number(percentile(missing, 100))}};
  g["mode_switches"] = {{"mean", number(mean(metric_values(group, "mode_switches")))}};
  g["min_stability_angle_rad"] = {
      {"p05", number(percentile(metric_values(group, "min_stability_angle_rad"), 5))}};
  g["sim_time_s"] = sim_time;
  g["wall_time_s"] = wall_time;
  g["real_time_factor"] = wall_time > 0 ? json(sim_time / wall_time) : json(nullptr);
  g["compute"] = compute_stats(group);
  return g;
}

constexpr size_t kMinTrialsPerQuantileBin = 5;
constexpr size_t kMinTrialsForFit = 10;
// With fewer successes or failures than this the curve would be the prior's, not the data's.
constexpr size_t kMinOfEachOutcomeForFit = 2;

/// A logistic success curve fitted to the trials' outcomes against one numeric parameter
/// (success_curve.hpp with P = 1/2, so its crossing is the 50 % point), both trends tried and
/// the one with the larger evidence kept. Values are snapped to the posterior's lattice (1/256
/// of their range) and counted there, so a fit of a million trials costs what 257 values do.
/// Null below kMinTrialsForFit non-error trials or three distinct values.
json success_fit(const std::vector<const json*>& with, const std::string& key, double confidence) {
  std::vector<std::pair<double, bool>> observed;
  std::set<double> distinct;
  for (const json* r : with) {
    const std::string outcome = r->value("outcome", "");
    if (outcome == "error") continue;
    const double x = (*r)["parameters"][key].get<double>();
    observed.emplace_back(x, outcome == "success");
    distinct.insert(x);
  }
  const size_t successes = static_cast<size_t>(
      std::count_if(observed.begin(), observed.end(), [](const auto& o) { return o.second; }));
  if (observed.size() < kMinTrialsForFit || distinct.size() < 3 ||
      successes < kMinOfEachOutcomeForFit ||
      observed.size() - successes < kMinOfEachOutcomeForFit) {
    return nullptr;
  }
  ThresholdSearchConfig config;
  config.lower = *distinct.begin();
  config.upper = *distinct.rbegin();
  config.target = 0.5;
  config.confidence = confidence;
  const int steps = LogisticThresholdPosterior::kStepsPerWidth;
  const double step = (config.upper - config.lower) / steps;
  std::vector<std::pair<size_t, size_t>> counts(static_cast<size_t>(steps) + 1);  // ok, all
  for (const auto& [x, success] : observed) {
    const auto node = static_cast<size_t>(
        std::clamp<long>(std::lround((x - config.lower) / step), 0, static_cast<long>(steps)));
    counts[node].first += success;
    ++counts[node].second;
  }
  std::optional<LogisticThresholdPosterior> best;
  double other_log_evidence = 0.0;
  for (const Trend trend : {Trend::kFalling, Trend::kRising}) {
    config.trend = trend;
    LogisticThresholdPosterior posterior(config);
    for (size_t k = 0; k < counts.size(); ++k) {
      posterior.add(config.lower + static_cast<double>(k) * step, counts[k].first,
                    counts[k].second);
    }
    if (!best) {
      best = std::move(posterior);
    } else if (posterior.log_evidence() > best->log_evidence()) {
      other_log_evidence = best->log_evidence();
      best = std::move(posterior);
    } else {
      other_log_evidence = posterior.log_evidence();
    }
  }
  // How much better the trend kept explains the outcomes than the opposite one.
  const double bayes_factor = std::exp(std::min(best->log_evidence() - other_log_evidence, 700.0));
  const ThresholdEstimate half = best->estimate();
  json curve = json::array();
  for (int i = 0; i <= 10; ++i) {
    const double x = config.lower + (config.upper - config.lower) * i / 10.0;
    const auto point = best->success_probability(x, confidence);
    curve.push_back(
        {{"x", x}, {"mean", point.mean}, {"lower", point.lower}, {"upper", point.upper}});
  }
  return {{"model", "logistic"},
          {"trend", best->config().trend == Trend::kFalling ? "falling" : "rising"},
          {"trials", observed.size()},
          {"bayes_factor", bayes_factor},
          {"p50",
           {{"median", half.median},
            {"lower", half.lower},
            {"upper", half.upper},
            {"below_range", half.below_range},
            {"above_range", half.above_range}}},
          {"curve", curve}};
}

/// Bins of every parameter found in the group's records: one per value of a grid, int or
/// choice (values that repeat, or at most kMinTrialsPerQuantileBin of them), quantile bins of
/// at least kMinTrialsPerQuantileBin trials for continuous draws (all values distinct), equal-
/// width ones for many repeated values. With `fit`, numeric parameters get a fitted curve.
json parameter_bins(const std::vector<const json*>& group, const StatisticsConfig& stats,
                    bool fit) {
  std::set<std::string> keys;
  for (const json* r : group) {
    if (!r->contains("parameters")) continue;
    for (const auto& [key, value] : (*r)["parameters"].items()) keys.insert(key);
  }
  json out = json::array();
  for (const std::string& key : keys) {
    std::vector<const json*> with;
    bool numeric = true;
    for (const json* r : group) {
      // operator[] of a const json on a missing key is undefined behaviour: check first.
      if (!r->contains("parameters")) continue;
      const json& p = (*r)["parameters"];
      if (!p.contains(key)) continue;
      with.push_back(r);
      if (!p[key].is_number()) numeric = false;
    }
    std::vector<Bin> bins;
    json fitted = nullptr;
    if (numeric) {
      std::vector<double> values;
      for (const json* r : with) values.push_back((*r)["parameters"][key].get<double>());
      const size_t distinct = std::set<double>(values.begin(), values.end()).size();
      if (distinct == values.size() && distinct > kMinTrialsPerQuantileBin) {
        bins = bin_by_quantile(values, static_cast<size_t>(stats.bins), kMinTrialsPerQuantileBin);
      } else {
        bins = bin_numeric(values, static_cast<size_t>(stats.bins));
      }
      if (fit) fitted = success_fit(with, key, stats.confidence);
    } else {
      std::vector<std::string> values;
      for (const json* r : with) {
        const json& v = (*r)["parameters"][key];
        values.push_back(v.is_string() ? v.get<std::string>() : v.dump());
      }
      bins = bin_categorical(values);
    }
    json p = {{"parameter", key}, {"bins", json::array()}};
    if (!fitted.is_null()) p["fit"] = fitted;
    for (const Bin& b : bins) {
      std::vector<const json*> members;
      for (size_t i : b.members) members.push_back(with[i]);
      json s = group_stats(members, stats);
      json bin = {{"label", b.label},
                  {"lower", number(b.lower)},
                  {"upper", number(b.upper)},
                  {"trials", s["trials"]},
                  {"successes", s["successes"]},
                  {"success_rate", s["success_rate"]},
                  {"success_interval", s["success_interval"]},
                  {"collision_rate", s["collision_rate"]},
                  {"p95_max_abs_pitch_rad", s["tilt"]["max_abs_pitch_rad"]["p95"]},
                  {"p95_max_abs_roll_rad", s["tilt"]["max_abs_roll_rad"]["p95"]},
                  {"time_to_goal_mean_s", s["time_to_goal_s"]["mean"]}};
      p["bins"].push_back(bin);
    }
    out.push_back(p);
  }
  return out;
}

std::string fixed(const json& v, int digits, double scale = 1.0) {
  if (!v.is_number()) return "–";
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << v.get<double>() * scale;
  return out.str();
}

std::string rate_cell(const json& g) {
  if (!g["success_rate"].is_number()) return "–";
  return fixed(g["success_rate"], 2) + " [" + fixed(g["success_interval"]["lower"], 2) + ", " +
         fixed(g["success_interval"]["upper"], 2) + "]";
}

}  // namespace

json summarize(const std::vector<json>& records, const std::vector<std::string>& scenario_order,
               const StatisticsConfig& stats) {
  std::vector<std::string> order = scenario_order;
  std::map<std::string, std::vector<const json*>> by_scenario;
  std::vector<const json*> all;
  for (const json& r : records) {
    const std::string s = r.value("scenario", "");
    if (std::find(order.begin(), order.end(), s) == order.end()) order.push_back(s);
    by_scenario[s].push_back(&r);
    all.push_back(&r);
  }
  json summary = json::object();
  summary["statistics"] = {{"confidence", stats.confidence},
                           {"reliability_confidence", stats.reliability_confidence},
                           {"bins", stats.bins}};
  json overall = group_stats(all, stats);
  // Pooled over scenarios a parameter's curve mixes terrains and controllers: no fit there.
  overall["parameters"] = parameter_bins(all, stats, false);
  overall["failure_clusters"] = failure_clusters_json(cluster_failures(all));
  summary["overall"] = overall;
  summary["scenarios"] = json::array();
  for (const std::string& name : order) {
    if (!by_scenario.count(name)) continue;
    json g = group_stats(by_scenario[name], stats);
    g["scenario"] = name;
    g["parameters"] = parameter_bins(by_scenario[name], stats, true);
    g["failure_clusters"] = failure_clusters_json(cluster_failures(by_scenario[name]));
    summary["scenarios"].push_back(g);
  }
  return summary;
}

std::string summary_markdown(const json& summary) {
  const double deg = 180.0 / core::kPi;
  std::ostringstream out;
  const json& st = summary["statistics"];
  out << "| scenario | trials | success rate [" << fixed(st["confidence"], 0, 100)
      << "% Wilson] | reliability @" << fixed(st["reliability_confidence"], 0, 100)
      << "% | errors | collisions/trial | p95 max pitch (deg) | p95 max roll (deg) | time to "
         "goal (s) | max energy injected (J) |\n";
  out << "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|\n";
  auto row = [&](const std::string& name, const json& g) {
    out << "| " << name << " | " << g["trials"].get<size_t>() << " | " << rate_cell(g) << " | "
        << fixed(g["reliability"]["demonstrated"], 3) << " | " << g["errors"].get<size_t>() << " | "
        << fixed(g["collision_rate"], 2) << " | "
        << fixed(g["tilt"]["max_abs_pitch_rad"]["p95"], 1, deg) << " | "
        << fixed(g["tilt"]["max_abs_roll_rad"]["p95"], 1, deg) << " | "
        << fixed(g["time_to_goal_s"]["mean"], 2) << " | " << fixed(g["energy_injected_J"]["max"], 2)
        << " |\n";
  };
  for (const json& g : summary["scenarios"]) row(g["scenario"].get<std::string>(), g);
  row("**all**", summary["overall"]);
  if (summary["overall"].contains("compute") &&
      summary["overall"]["compute"].value("trials", 0) > 0) {
    out << "\n## Controller compute\n\nCPU time per control tick (µs), the median over trials "
           "of each trial's p50 and p99, the largest p99; normalised: on the reference machine "
           "(tick × reference / calibration).\n\n";
    out << "| scenario | p50 | p99 | max p99 | p50 normalised | p99 normalised | real-time factor "
           "| normalised |\n";
    out << "|---|---:|---:|---:|---:|---:|---:|---:|\n";
    auto compute_row = [&](const std::string& name, const json& g) {
      const json& c = g["compute"];
      out << "| " << name << " | " << fixed(c["tick_cpu_us"]["p50"], 0) << " | "
          << fixed(c["tick_cpu_us"]["p99"], 0) << " | " << fixed(c["tick_cpu_us"]["p99_max"], 0)
          << " | " << fixed(c["tick_cpu_norm_us"]["p50"], 0) << " | "
          << fixed(c["tick_cpu_norm_us"]["p99"], 0) << " | " << fixed(g["real_time_factor"], 1)
          << " | " << fixed(c["real_time_factor_norm"], 1) << " |\n";
    };
    for (const json& g : summary["scenarios"]) compute_row(g["scenario"].get<std::string>(), g);
    compute_row("**all**", summary["overall"]);
  }
  bool any_failures = false;
  for (const json& g : summary["scenarios"]) {
    if (!g.contains("failure_clusters")) continue;
    for (const json& c : g["failure_clusters"]) {
      if (!any_failures) {
        out << "\n## Failures by mechanism\n\nFailed trials grouped by how they ended (tilt, "
               "what touched, mode, flippers short of their targets; src/analysis/README.md, "
               "\"Failure signatures\").\n\n| scenario | trials | share | mechanism | ended at "
               "x (m) | look at |\n|---|---:|---:|---|---|---|\n";
      }
      any_failures = true;
      const json& x = c["end_x_m"];
      out << "| " << g["scenario"].get<std::string>() << " | " << c["trials"].get<size_t>() << " | "
          << fixed(c["share"], 2) << " | " << c["description"].get<std::string>() << " | "
          << fixed(x["min"], 2) << "–" << fixed(x["max"], 2) << " | "
          << c["representative"].get<std::string>() << " |\n";
    }
  }
  bool any_bins = false;
  for (const json& g : summary["scenarios"]) {
    for (const json& p : g["parameters"]) {
      if (!any_bins) out << "\n## By parameter\n";
      any_bins = true;
      out << "\n**" << g["scenario"].get<std::string>() << "** — `"
          << p["parameter"].get<std::string>() << "`\n\n";
      out << "| bin | trials | success rate | collisions/trial | p95 max pitch (deg) |\n";
      out << "|---|---:|---|---:|---:|\n";
      for (const json& b : p["bins"]) {
        out << "| " << b["label"].get<std::string>() << " | " << b["trials"].get<size_t>() << " | "
            << rate_cell(b) << " | " << fixed(b["collision_rate"], 2) << " | "
            << fixed(b["p95_max_abs_pitch_rad"], 1, deg) << " |\n";
      }
      if (p.contains("fit")) {
        const json& f = p["fit"];
        const json& half = f["p50"];
        const auto value = [](const json& v) {
          std::ostringstream text;
          text << std::setprecision(4) << v.get<double>();
          return text.str();
        };
        out << "\nFitted logistic over " << f["trials"].get<size_t>() << " trials: success "
            << (f["trend"] == "falling" ? "falls" : "rises") << " as it grows; 50 % at "
            << value(half["median"]) << " [" << value(half["lower"]) << ", " << value(half["upper"])
            << "]"
            << (half["below_range"].get<bool>() || half["above_range"].get<bool>()
                    ? " (outside the values drawn)"
                    : "")
            << "; Bayes factor " << value(f["bayes_factor"]) << " over the opposite trend"
            << "; P(success) " << fixed(f["curve"].front()["mean"], 2) << " at "
            << value(f["curve"].front()["x"]) << ", " << fixed(f["curve"].back()["mean"], 2)
            << " at " << value(f["curve"].back()["x"]) << ".\n";
      }
    }
  }
  return out.str();
}

}  // namespace crawlbench::analysis
