#include "analysis/gate.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "analysis/significance.hpp"
#include "batch/inputs.hpp"
#include "batch/selection.hpp"
#include "core/frames.hpp"

namespace crawlbench::analysis {

using batch::GateConfig;
using batch::GateRule;
using batch::glob_match;
using batch::input_differences;
using batch::inputs_from_json;
using core::percentile;

namespace {

using nlohmann::json;

constexpr double kDegPerRad = 180.0 / core::kPi;
/// Slack of the threshold comparisons: 9/10 >= 0.9 must hold although both are rounded.
constexpr double kSlack = 1e-12;

std::string fixed(double x, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << x;
  return out.str();
}

/// A p-value: 3 significant digits, in scientific notation when small.
std::string p_text(double p) {
  std::ostringstream out;
  if (p != 0.0 && p < 1e-3) {
    out << std::scientific << std::setprecision(2) << p;
  } else {
    out << std::setprecision(3) << p;
  }
  return out.str();
}

std::string count_text(size_t k, size_t n) { return std::to_string(k) + "/" + std::to_string(n); }
/// Why the trials of two scenarios cannot be paired; nullopt when they can: the same trial
/// ids with the same seeds and the same drawn parameters (the same perturbations).
std::optional<std::string> unpaired_reason(const GateRun& candidate, const GateScenario& c,
                                           const GateRun& baseline, const GateScenario& b) {
  if (!baseline.has_trials) return "the baseline has no per-trial outcomes";
  if (!candidate.has_trials) return "this run has no per-trial outcomes";
  if (c.trial_list.size() != b.trial_list.size()) {
    return "different trial counts (" + std::to_string(c.trial_list.size()) + " vs " +
           std::to_string(b.trial_list.size()) + ")";
  }
  std::map<std::string, const GateTrial*> base;
  for (const GateTrial& t : b.trial_list) base[t.trial_id] = &t;
  for (const GateTrial& t : c.trial_list) {
    auto it = base.find(t.trial_id);
    if (it == base.end()) return "trial " + t.trial_id + " is not in the baseline";
    if (it->second->seed != t.seed) {
      return "trial " + t.trial_id + " has seed " + std::to_string(t.seed) + ", the baseline's " +
             std::to_string(it->second->seed);
    }
    if (it->second->parameters != t.parameters) {
      return "trial " + t.trial_id + " drew other parameters than the baseline's";
    }
  }
  return std::nullopt;
}

GateCheck success_regression(const GateRun& candidate, const GateScenario& c,
                             const GateRun& baseline, const GateScenario& b, double alpha,
                             std::vector<std::string>& notes) {
  GateCheck check{c.name, "regression.success", true, "", json::object()};
  const std::string counts = "success " + count_text(c.successes, c.trials) + " vs baseline " +
                             count_text(b.successes, b.trials);
  check.numbers = {{"successes", c.successes},
                   {"trials", c.trials},
                   {"baseline_successes", b.successes},
                   {"baseline_trials", b.trials},
                   {"alpha", alpha}};
  double p = 1.0;
  std::string test;
  const auto reason = unpaired_reason(candidate, c, baseline, b);
  if (!reason) {
    std::map<std::string, bool> base;
    for (const GateTrial& t : b.trial_list) base[t.trial_id] = t.success;
    size_t regressed = 0, improved = 0;
    for (const GateTrial& t : c.trial_list) {
      const bool before = base[t.trial_id];
      regressed += before && !t.success ? 1 : 0;
      improved += !before && t.success ? 1 : 0;
    }
    const McNemarResult m = mcnemar_regression(regressed, improved);
    p = m.p_exact;
    test = "paired on " + std::to_string(c.trial_list.size()) +
           " trials (same seeds): " + std::to_string(regressed) + " regressed, " +
           std::to_string(improved) + " improved; McNemar exact one-sided p = " + p_text(p) +
           " (mid-p " + p_text(m.p_mid) + ")";
    check.numbers["test"] = "mcnemar_exact";
    check.numbers["pairs"] = c.trial_list.size();
    check.numbers["regressed"] = regressed;
    check.numbers["improved"] = improved;
    check.numbers["p_mid"] = m.p_mid;
  } else {
    p = fisher_exact_regression(b.successes, b.trials, c.successes, c.trials);
    const TwoProportionZ z =
        two_proportion_z_regression(b.successes, b.trials, c.successes, c.trials);
    test = "unpaired (" + *reason + "): Fisher exact one-sided p = " + p_text(p) +
           " (two-proportion z = " + fixed(z.z, 2) + ", p = " + p_text(z.p_value) + ")";
    check.numbers["test"] = "fisher_exact";
    check.numbers["unpaired_reason"] = *reason;
    check.numbers["z"] = z.z;
    check.numbers["p_z"] = z.p_value;
    notes.push_back(c.name + ": compared unpaired: " + *reason);
  }
  check.numbers["p_value"] = p;
  check.passed = !(p < alpha);
  check.detail = counts + "; " + test + (check.passed ? " >= " : " < ") + p_text(alpha) +
                 (check.passed ? ": no significant regression" : ": significant regression");
  // Which ways of failing grew (analysis/failures.hpp): what to look at first.
  json grown = json::array();
  std::string grown_text;
  for (const auto& [mechanism, trials] : c.failure_mechanisms) {
    const auto before = b.failure_mechanisms.find(mechanism);
    const size_t baseline_trials = before == b.failure_mechanisms.end() ? 0 : before->second;
    if (trials <= baseline_trials) continue;
    grown.push_back(
        {{"mechanism", mechanism}, {"trials", trials}, {"baseline_trials", baseline_trials}});
    grown_text += (grown_text.empty() ? "" : "; ") + mechanism + " " +
                  std::to_string(baseline_trials) + " -> " + std::to_string(trials);
  }
  check.numbers["grown_failure_mechanisms"] = grown;
  if (!check.passed && !grown_text.empty()) check.detail += "; failures that grew: " + grown_text;
  return check;
}

/// max_tick_slowdown: are the candidate's normalised per-trial tick p50s more than `factor`
/// times the baseline's? Paired trials: the exact sign test on the per-trial ratios (a
/// trial's tick cost depends on its terrain and path, which pairing cancels); unpaired: Mann-
/// Whitney's U. Both one-sided at `alpha` (significance.hpp says why these tests).
GateCheck tick_slowdown(const GateRun& candidate, const GateScenario& c, const GateRun& baseline,
                        const GateScenario& b, double factor, double alpha) {
  GateCheck check{c.name, "max_tick_slowdown", true, "", json::object()};
  check.numbers = {{"limit", factor}, {"alpha", alpha}};
  std::vector<double> x, y;  // candidate, baseline: normalised per-trial p50s, µs
  const auto reason = unpaired_reason(candidate, c, baseline, b);
  if (!reason) {
    std::map<std::string, std::optional<double>> base;
    for (const GateTrial& t : b.trial_list) base[t.trial_id] = t.tick_cpu_p50_norm_us;
    for (const GateTrial& t : c.trial_list) {
      const std::optional<double>& before = base[t.trial_id];
      if (t.tick_cpu_p50_norm_us && before) {
        x.push_back(*t.tick_cpu_p50_norm_us);
        y.push_back(*before);
      }
    }
  } else {
    for (const GateTrial& t : c.trial_list) {
      if (t.tick_cpu_p50_norm_us) x.push_back(*t.tick_cpu_p50_norm_us);
    }
    for (const GateTrial& t : b.trial_list) {
      if (t.tick_cpu_p50_norm_us) y.push_back(*t.tick_cpu_p50_norm_us);
    }
  }
  if (x.empty() || y.empty()) {
    const auto timed = [](const GateScenario& s) {
      return std::any_of(s.trial_list.begin(), s.trial_list.end(),
                         [](const GateTrial& t) { return t.tick_cpu_p50_norm_us.has_value(); });
    };
    const bool in_run = timed(c), in_baseline = timed(b);
    check.passed = false;
    check.detail = std::string("cannot compare tick times: no per-trial tick times in ") +
                   (!in_run && !in_baseline ? "this run or the baseline"
                    : !in_run               ? "this run"
                    : !in_baseline          ? "the baseline"
                                            : "the same trials of this run and the baseline") +
                   (baseline.has_trials ? ""
                                        : " (a summary.json baseline has none: give its "
                                          "results folder or a baseline file)");
    return check;
  }
  const double median_x = *percentile(x, 50), median_y = *percentile(y, 50);
  const SlowdownTest t =
      reason ? mann_whitney_slowdown(x, y, factor) : sign_test_slowdown(x, y, factor);
  std::string test;
  if (!reason) {
    test = "paired on " + std::to_string(x.size()) +
           " trials: " + std::to_string(static_cast<size_t>(t.statistic)) + " of " +
           std::to_string(t.n) + " slower than " + fixed(factor, 2) +
           "x; sign test one-sided p = " + p_text(t.p_value);
    check.numbers["test"] = "sign_exact";
  } else {
    test = "unpaired (" + *reason + "): Mann-Whitney U = " + fixed(t.statistic, 1) + " of " +
           std::to_string(x.size() * y.size()) + (t.exact ? ", exact" : ", normal approx.") +
           " one-sided p = " + p_text(t.p_value);
    check.numbers["test"] = t.exact ? "mann_whitney_exact" : "mann_whitney_normal";
    check.numbers["unpaired_reason"] = *reason;
  }
  check.numbers["p_value"] = t.p_value;
  check.numbers["statistic"] = t.statistic;
  check.numbers["value"] = median_x / median_y;
  check.numbers["median_norm_us"] = median_x;
  check.numbers["baseline_median_norm_us"] = median_y;
  check.numbers["trials"] = x.size();
  check.numbers["baseline_trials"] = y.size();
  check.passed = !(t.p_value < alpha);
  check.detail = "normalised tick CPU p50, median " + fixed(median_x, 1) + " us vs baseline " +
                 fixed(median_y, 1) + " us (ratio " + fixed(median_x / median_y, 2) + ", allowed " +
                 fixed(factor, 2) + "); " + test + (check.passed ? " >= " : " < ") + p_text(alpha) +
                 (check.passed ? ": not significantly slower than allowed"
                               : ": significantly slower than allowed");
  return check;
}
}  // namespace

size_t GateReport::failed() const {
  return static_cast<size_t>(
      std::count_if(checks.begin(), checks.end(), [](const GateCheck& c) { return !c.passed; }));
}

GateReport evaluate_gate(const GateConfig& config, const GateRun& candidate,
                         const GateRun* baseline, const GateOptions& options) {
  GateReport report;
  report.suite = candidate.context.value("suite", "");
  report.suite_hash = candidate.context.value("suite_hash", "");
  report.results = candidate.source;
  report.baseline = baseline ? baseline->source : "";
  report.confidence = options.confidence.value_or(config.confidence);
  if (!(report.confidence > 0.0 && report.confidence < 1.0)) {
    throw core::InputError("--confidence must be in (0, 1) (got " +
                           std::to_string(report.confidence) + ")");
  }
  report.tilt_tolerance_deg = config.tilt_tolerance_deg;
  report.collision_tolerance = config.collision_tolerance;
  for (const GateScenario& s : candidate.scenarios) report.scenarios.push_back(s.name);

  // Rules, in the order written; within a rule, the run's scenario order.
  for (const GateRule& rule : config.rules) {
    bool matched = false;
    for (const GateScenario& s : candidate.scenarios) {
      if (!glob_match(rule.scenarios, s.name)) continue;
      matched = true;
      auto add = [&](const char* name, bool passed, std::string detail, json numbers) {
        report.checks.push_back({s.name, name, passed, std::move(detail), std::move(numbers)});
      };
      if (rule.min_success_rate) {
        const double limit = *rule.min_success_rate;
        const bool ok = s.success_rate() >= limit - kSlack;
        add("min_success_rate", ok,
            "success rate " + fixed(s.success_rate(), 3) + " (" +
                count_text(s.successes, s.trials) + ") " + (ok ? ">= " : "< ") + fixed(limit, 3),
            {{"value", s.success_rate()},
             {"limit", limit},
             {"successes", s.successes},
             {"trials", s.trials}});
      }
      if (rule.min_success_lower_bound) {
        const double limit = *rule.min_success_lower_bound;
        const double lower = s.success_interval.lower;
        const bool ok = lower >= limit - kSlack;
        add("min_success_lower_bound", ok,
            "Wilson lower bound " + fixed(lower, 3) + " (" + fixed(100 * s.interval_confidence, 0) +
                "% two-sided, " + count_text(s.successes, s.trials) + ") " + (ok ? ">= " : "< ") +
                fixed(limit, 3),
            {{"value", lower}, {"limit", limit}, {"confidence", s.interval_confidence}});
      }
      if (rule.max_p95_tilt_deg) {
        const double limit = *rule.max_p95_tilt_deg;
        if (!s.p95_max_tilt_rad) {
          add("max_p95_tilt_deg", false, "no tilt measured (no trial has metrics)",
              {{"value", nullptr}, {"limit", limit}});
        } else {
          const double v = *s.p95_max_tilt_rad * kDegPerRad;
          const bool ok = v <= limit + kSlack;
          add("max_p95_tilt_deg", ok,
              "p95 of max tilt " + fixed(v, 1) + " deg " + (ok ? "<= " : "> ") + fixed(limit, 1) +
                  " deg",
              {{"value", v}, {"limit", limit}});
        }
      }
      if (rule.max_collision_rate) {
        const double limit = *rule.max_collision_rate;
        if (!s.collision_rate) {
          add("max_collision_rate", false, "no collisions measured (no trial has metrics)",
              {{"value", nullptr}, {"limit", limit}});
        } else {
          const bool ok = *s.collision_rate <= limit + kSlack;
          add("max_collision_rate", ok,
              "hull collisions per trial " + fixed(*s.collision_rate, 3) + " " +
                  (ok ? "<= " : "> ") + fixed(limit, 3),
              {{"value", *s.collision_rate}, {"limit", limit}});
        }
      }
      if (rule.max_errors) {
        const bool ok = s.errors <= static_cast<size_t>(*rule.max_errors);
        add("max_errors", ok,
            "errors " + std::to_string(s.errors) + " " + (ok ? "<= " : "> ") +
                std::to_string(*rule.max_errors),
            {{"value", s.errors}, {"limit", *rule.max_errors}});
      }
      if (rule.max_tick_p99_ms) {
        const double limit = *rule.max_tick_p99_ms;
        if (!s.tick_cpu_p99_max_us) {
          add("max_tick_p99_ms", false, "no tick times measured (no trial timed a controller tick)",
              {{"value", nullptr}, {"limit", limit}});
        } else {
          const double v = *s.tick_cpu_p99_max_us / 1000.0;
          const bool ok = v <= limit + kSlack;
          add("max_tick_p99_ms", ok,
              "largest per-trial p99 of tick CPU time " + fixed(v, 3) + " ms (this machine) " +
                  (ok ? "<= " : "> ") + fixed(limit, 3) + " ms",
              {{"value", v}, {"limit", limit}});
        }
      }
      if (rule.max_tick_slowdown && baseline) {
        if (const GateScenario* b = baseline->find(s.name)) {
          report.checks.push_back(tick_slowdown(candidate, s, *baseline, *b,
                                                *rule.max_tick_slowdown, 1.0 - report.confidence));
        }
      }
    }
    if (rule.max_tick_slowdown && !baseline) {
      report.notes.push_back("max_tick_slowdown (scenarios '" + rule.scenarios +
                             "'): no baseline given, not checked");
    }
    if (rule.min_real_time_factor && matched) {
      // Over every timed trial of the matched scenarios: sim time / normalised CPU time.
      const double limit = *rule.min_real_time_factor;
      double sim_s = 0.0, normalised_cpu_s = 0.0;
      for (const GateScenario& s : candidate.scenarios) {
        if (!glob_match(rule.scenarios, s.name) || !s.real_time_factor_norm) continue;
        if (!(*s.real_time_factor_norm > 0.0)) continue;
        sim_s += s.compute_sim_time_s;
        normalised_cpu_s += s.compute_sim_time_s / *s.real_time_factor_norm;
      }
      if (!(normalised_cpu_s > 0.0)) {
        report.checks.push_back({rule.scenarios,
                                 "min_real_time_factor",
                                 false,
                                 "no real-time factor measured (no trial timed a controller tick)",
                                 {{"value", nullptr}, {"limit", limit}}});
      } else {
        const double v = sim_s / normalised_cpu_s;
        const bool ok = v >= limit - kSlack;
        report.checks.push_back({rule.scenarios,
                                 "min_real_time_factor",
                                 ok,
                                 "real-time factor per CPU second on the reference machine " +
                                     fixed(v, 2) + " (" + fixed(sim_s, 1) + " s simulated) " +
                                     (ok ? ">= " : "< ") + fixed(limit, 2),
                                 {{"value", v}, {"limit", limit}, {"sim_time_s", sim_s}}});
      }
    }
    if (!matched) {
      report.checks.push_back(
          {rule.scenarios,
           "rule.matches",
           false,
           "the rule's glob '" + rule.scenarios + "' matches no scenario of this run",
           {{"scenarios", rule.scenarios}}});
    }
  }

  if (baseline) {
    // Paired tests stay valid when a file changed (that is what an A/B of a robot or plugin
    // change is), but the reader must know what the comparison is between.
    for (const std::string& line : input_differences(inputs_from_json(baseline->context),
                                                     inputs_from_json(candidate.context))) {
      report.notes.push_back(
          "input differs from the baseline (first: baseline, second: this "
          "run): " +
          line);
    }
    const double alpha = 1.0 - report.confidence;
    for (const GateScenario& b : baseline->scenarios) {
      const GateScenario* c = candidate.find(b.name);
      if (!c) {
        report.scenarios.push_back(b.name);
        report.checks.push_back({b.name,
                                 "baseline.scenario_present",
                                 false,
                                 "in the baseline (" + count_text(b.successes, b.trials) +
                                     " successes) but not in this run",
                                 {{"baseline_trials", b.trials}}});
        continue;
      }
      report.checks.push_back(success_regression(candidate, *c, *baseline, b, alpha, report.notes));
      // A figure missing on either side (no trial with metrics) cannot be compared: say so.
      const auto untested = [&](const std::string& test, const std::string& figure, bool in_run,
                                bool in_baseline) {
        const std::string where = !in_run && !in_baseline ? "this run or the baseline"
                                  : !in_run               ? "this run"
                                                          : "the baseline";
        report.notes.push_back(c->name + ": no " + test + " regression test (no " + figure +
                               " measured in " + where + ")");
      };
      if (!c->p95_max_tilt_rad || !b.p95_max_tilt_rad) {
        untested("tilt", "tilt", c->p95_max_tilt_rad.has_value(), b.p95_max_tilt_rad.has_value());
      }
      if (!c->collision_rate || !b.collision_rate) {
        untested("collision", "collisions", c->collision_rate.has_value(),
                 b.collision_rate.has_value());
      }
      if (c->p95_max_tilt_rad && b.p95_max_tilt_rad) {
        const double v = *c->p95_max_tilt_rad * kDegPerRad;
        const double base = *b.p95_max_tilt_rad * kDegPerRad;
        const bool ok = v <= base + config.tilt_tolerance_deg + kSlack;
        report.checks.push_back(
            {c->name,
             "regression.p95_tilt",
             ok,
             "p95 of max tilt " + fixed(v, 1) + " deg vs baseline " + fixed(base, 1) +
                 " deg + tolerance " + fixed(config.tilt_tolerance_deg, 1) + " deg" +
                 (ok ? ": within"
                     : ": exceeded by " + fixed(v - base - config.tilt_tolerance_deg, 1) + " deg"),
             {{"value", v}, {"baseline", base}, {"tolerance", config.tilt_tolerance_deg}}});
      }
      if (c->collision_rate && b.collision_rate) {
        const double v = *c->collision_rate;
        const double base = *b.collision_rate;
        const bool ok = v <= base + config.collision_tolerance + kSlack;
        report.checks.push_back(
            {c->name,
             "regression.collision_rate",
             ok,
             "hull collisions per trial " + fixed(v, 3) + " vs baseline " + fixed(base, 3) +
                 " + tolerance " + fixed(config.collision_tolerance, 3) +
                 (ok ? ": within"
                     : ": exceeded by " + fixed(v - base - config.collision_tolerance, 3)),
             {{"value", v}, {"baseline", base}, {"tolerance", config.collision_tolerance}}});
      }
    }
    for (const GateScenario& c : candidate.scenarios) {
      if (!baseline->find(c.name)) {
        report.notes.push_back(c.name + ": not in the baseline, no regression test");
      }
    }
  }
  report.passed = report.failed() == 0;
  return report;
}

std::string gate_text(const GateReport& report) {
  std::ostringstream out;
  out << "gate: suite " << report.suite << " (hash " << report.suite_hash << "), results "
      << report.results << "\n";
  if (!report.baseline.empty()) {
    out << "gate: baseline " << report.baseline << ", confidence " << report.confidence
        << " (one-sided), tilt tolerance " << report.tilt_tolerance_deg
        << " deg, collision tolerance " << report.collision_tolerance << "\n";
  }
  size_t width = 8, rule_width = 8;
  for (const GateCheck& c : report.checks) {
    width = std::max(width, c.scenario.size());
    rule_width = std::max(rule_width, c.rule.size());
  }
  for (const GateCheck& c : report.checks) {
    out << (c.passed ? "PASS  " : "FAIL  ") << std::left << std::setw(static_cast<int>(width))
        << c.scenario << "  " << std::setw(static_cast<int>(rule_width)) << c.rule << "  "
        << c.detail << "\n";
  }
  for (const std::string& n : report.notes) out << "note: " << n << "\n";
  out << "gate: " << (report.passed ? "PASS" : "FAIL") << " (" << report.failed() << " of "
      << report.checks.size() << " checks failed)\n";
  return out.str();
}

std::string gate_markdown(const GateReport& report) {
  auto cell = [](std::string s) {
    std::string out;
    for (char ch : s) {
      if (ch == '|') {
        out += "\\|";
      } else if (ch == '\n') {
        out += ' ';
      } else {
        out += ch;
      }
    }
    return out;
  };
  std::ostringstream out;
  out << "## crawlbench gate: " << (report.passed ? "PASS" : "FAIL") << " — suite `" << report.suite
      << "`\n\n";
  out << report.failed() << " of " << report.checks.size() << " checks failed. Results `"
      << report.results << "`";
  if (!report.baseline.empty()) {
    out << ", baseline `" << report.baseline << "` (one-sided confidence " << report.confidence
        << ", tilt tolerance " << report.tilt_tolerance_deg << " deg, collision tolerance "
        << report.collision_tolerance << ")";
  }
  out << ".\n\n";
  out << "| | scenario | check | numbers |\n|---|---|---|---|\n";
  // Failures first: a long table should show what broke without scrolling.
  for (int pass = 0; pass < 2; ++pass) {
    for (const GateCheck& c : report.checks) {
      if (c.passed != (pass == 1)) continue;
      out << "| " << (c.passed ? "✅" : "❌") << " | " << cell(c.scenario) << " | `" << c.rule
          << "` | " << cell(c.detail) << " |\n";
    }
  }
  if (!report.notes.empty()) {
    out << "\n";
    for (const std::string& n : report.notes) out << "- " << cell(n) << "\n";
  }
  return out.str();
}

json gate_json(const GateReport& report) {
  json checks = json::array();
  for (const GateCheck& c : report.checks) {
    checks.push_back({{"scenario", c.scenario},
                      {"rule", c.rule},
                      {"passed", c.passed},
                      {"detail", c.detail},
                      {"numbers", c.numbers}});
  }
  return {{"verdict", report.passed ? "pass" : "fail"},
          {"suite", report.suite},
          {"suite_hash", report.suite_hash},
          {"results", report.results},
          {"baseline", report.baseline.empty() ? json(nullptr) : json(report.baseline)},
          {"confidence", report.confidence},
          {"tilt_tolerance_deg", report.tilt_tolerance_deg},
          {"collision_tolerance", report.collision_tolerance},
          {"checks_failed", report.failed()},
          {"checks", checks},
          {"notes", report.notes}};
}
}  // namespace crawlbench::analysis
