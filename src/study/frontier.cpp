#include "study/frontier.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "batch/distributions.hpp"
#include "batch/inputs.hpp"
#include "batch/records.hpp"
#include "batch/scheduler.hpp"
#include "batch/suite.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/text.hpp"
#include "study/progress.hpp"
#include "study/run_folder.hpp"

namespace crawlbench::study {

namespace {

namespace fs = std::filesystem;
using analysis::LogisticThresholdPosterior;
using analysis::ThresholdEstimate;
using analysis::ThresholdSearchConfig;
using analysis::Trend;
using nlohmann::json;

std::optional<double> number_of(const YAML::Node& node) {
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

std::optional<double> parse_number(const std::string& text) {
  try {
    size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size() && std::isfinite(value)) return value;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

// The node at a dotted key path of an unresolved scenario document, or an undefined node.
YAML::Node node_at(const YAML::Node& document, const std::string& key) {
  YAML::Node node = YAML::Clone(document);
  std::istringstream path(key);
  for (std::string part; std::getline(path, part, '.');) {
    if (!node.IsMap() || !node[part]) return YAML::Node(YAML::NodeType::Undefined);
    node.reset(node[part]);
  }
  return node;
}

// The range a scenario declares at `key`: the bounds of its distribution there.
std::optional<std::pair<double, double>> declared_range(const YAML::Node& node) {
  if (!node.IsDefined() || !node.IsMap()) return std::nullopt;
  std::vector<double> values;
  for (const char* kind : {"uniform", "int", "grid", "clip"}) {
    if (!node[kind] || !node[kind].IsSequence()) continue;
    if (std::string(kind) == "grid" || !values.empty()) values.clear();
    for (const auto& item : node[kind]) {
      if (const auto v = number_of(item)) values.push_back(*v);
    }
  }
  if (values.size() < 2) return std::nullopt;
  return std::make_pair(*std::min_element(values.begin(), values.end()),
                        *std::max_element(values.begin(), values.end()));
}

struct ResolvedParameter {
  std::string key;
  double lower = 0.0, upper = 0.0;
};

ResolvedParameter resolve_parameter(const SearchParameter& p, const batch::ScenarioSpec& scenario) {
  const YAML::Node node = node_at(scenario.document, p.key);
  if (!node.IsDefined()) {
    throw core::InputError("scenario '" + scenario.name + "' has no key '" + p.key +
                           "' to search (write it in the suite, its includes or its terrain)");
  }
  ResolvedParameter r;
  r.key = p.key;
  if (p.lower && p.upper) {
    r.lower = *p.lower;
    r.upper = *p.upper;
  } else if (const auto range = declared_range(node)) {
    r.lower = range->first;
    r.upper = range->second;
  } else {
    throw core::InputError("give the range to search for '" + p.key + "' (--param " + p.key +
                           "=LOWER:UPPER): scenario '" + scenario.name +
                           "' does not draw it from a range");
  }
  if (!(r.lower < r.upper)) {
    throw core::InputError("the range of '" + p.key + "' needs LOWER < UPPER (got " +
                           batch::format_double(r.lower) + ":" + batch::format_double(r.upper) +
                           ")");
  }
  return r;
}

std::string format_value(double x) {
  std::ostringstream out;
  out << std::setprecision(4) << x;
  return out.str();
}

std::string describe(const ThresholdEstimate& e) {
  std::string text =
      format_value(e.median) + " [" + format_value(e.lower) + ", " + format_value(e.upper) + "]";
  if (e.below_range) text += " (may lie below the range)";
  if (e.above_range) text += " (may lie above the range)";
  return text;
}

json estimate_json(const ThresholdEstimate& e) {
  return {{"median", e.median},
          {"lower", e.lower},
          {"upper", e.upper},
          {"width", e.upper - e.lower},
          {"below_range", e.below_range},
          {"above_range", e.above_range},
          {"trials", e.trials}};
}

// One search: a slice of `across`, or the only one.
struct Line {
  std::optional<double> across_value;
  LogisticThresholdPosterior posterior;
  size_t trials = 0;
  size_t errors = 0;
  bool done = false;
  json rounds = json::array();
};

struct Planned {
  size_t line = 0;
  double x = 0.0;
  batch::TrialRef ref;
};

}  // namespace

SearchParameter parse_search_parameter(const std::string& text) {
  SearchParameter p;
  const size_t equals = text.find('=');
  p.key = text.substr(0, equals);
  if (p.key.empty()) throw core::InputError("--param needs a key path, e.g. terrain.height_m");
  if (equals == std::string::npos) return p;
  const std::string range = text.substr(equals + 1);
  const size_t colon = range.find(':');
  const auto lower = parse_number(range.substr(0, colon));
  const auto upper =
      colon == std::string::npos ? std::nullopt : parse_number(range.substr(colon + 1));
  if (!lower || !upper) {
    throw core::InputError("--param " + text + ": expected KEY=LOWER:UPPER with two numbers");
  }
  p.lower = lower;
  p.upper = upper;
  return p;
}

FrontierReport run_frontier(const FrontierOptions& options, const batch::RunnerFactory& factory,
                            std::ostream& out, std::ostream& err, const std::atomic<bool>* cancel) {
  batch::SuiteReadOptions read_options;
  read_options.terrain_dirs = options.run.terrain_dirs;
  const batch::SuiteSpec suite = batch::read_suite_file(options.run.suite_file, read_options);
  std::vector<std::string> names;
  size_t scenario_index = suite.scenarios.size();
  for (size_t s = 0; s < suite.scenarios.size(); ++s) {
    names.push_back(suite.scenarios[s].name);
    if (suite.scenarios[s].name == options.scenario) scenario_index = s;
  }
  if (scenario_index == suite.scenarios.size()) {
    throw core::InputError("suite '" + suite.name + "' has no scenario '" + options.scenario +
                           "'; its scenarios: " + core::join(names, ", "));
  }
  const batch::ScenarioSpec& scenario = suite.scenarios[scenario_index];
  const ResolvedParameter searched = resolve_parameter(options.searched, scenario);
  std::optional<ResolvedParameter> across;
  if (options.across) across = resolve_parameter(*options.across, scenario);
  if (across && across->key == searched.key) {
    throw core::InputError("the two --param keys are the same ('" + searched.key + "')");
  }
  for (const batch::GridAxis& axis : scenario.grid_axes) {
    if (axis.key_path != searched.key && (!across || axis.key_path != across->key)) {
      throw core::InputError("scenario '" + scenario.name + "' sweeps '" + axis.key_path +
                             "' (a grid): a search needs the other parameters fixed or drawn, " +
                             "so remove that grid or search that key");
    }
  }
  if (!(options.target > 0.0 && options.target < 1.0)) {
    throw core::InputError("--target must be a probability in (0, 1)");
  }
  const double confidence = options.confidence.value_or(suite.statistics.confidence);
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw core::InputError("--confidence must be in (0, 1)");
  }
  if (options.budget < 1 || options.batch < 1) {
    throw core::InputError("--budget and --batch must be at least 1");
  }
  if (across && options.slices < 2) throw core::InputError("--slices must be at least 2");
  if (options.width && !(*options.width > 0.0)) throw core::InputError("--width must be > 0");

  ThresholdSearchConfig config;
  config.lower = searched.lower;
  config.upper = searched.upper;
  config.target = options.target;
  // A band is read as one statement about the whole contour, so by default it is made to hold
  // as one: Bonferroni's bound needs no assumption about how the slices' errors relate.
  const bool simultaneous = across && options.simultaneous_band;
  const double slice_confidence =
      simultaneous ? analysis::simultaneous_level(confidence, options.slices) : confidence;
  config.confidence = slice_confidence;
  config.trend = options.trend;
  std::vector<Line> lines;
  const size_t line_count = across ? options.slices : 1;
  for (size_t i = 0; i < line_count; ++i) {
    Line line{std::nullopt, LogisticThresholdPosterior(config)};
    if (across) {
      line.across_value = across->lower + (across->upper - across->lower) * static_cast<double>(i) /
                                              static_cast<double>(line_count - 1);
    }
    lines.push_back(std::move(line));
  }
  const auto make_ref = [&](uint64_t index, double x, const Line& line) {
    batch::TrialRef ref{scenario_index, index, batch::trial_id(scenario.name, index), {}};
    ref.overrides.push_back({searched.key, x});
    if (across) ref.overrides.push_back({across->key, *line.across_value});
    return ref;
  };
  // A key the trial document has no number at is refused now, not as errors at run time.
  (void)batch::make_trial(suite, make_ref(0, searched.lower, lines.front()));

  json identity = {
      {"scenario", scenario.name},
      {"parameter", {{"key", searched.key}, {"range", {searched.lower, searched.upper}}}},
      {"target", options.target},
      {"confidence", confidence},
      {"trend", options.trend == Trend::kFalling ? "falling" : "rising"},
      {"budget", options.budget},
      {"batch", options.batch},
      {"width", options.width ? json(*options.width) : json()}};
  identity["across"] = across ? json{{"key", across->key},
                                     {"range", {across->lower, across->upper}},
                                     {"slices", options.slices},
                                     {"band", simultaneous ? "simultaneous" : "pointwise"},
                                     {"slice_confidence", slice_confidence}}
                              : json();
  RunOptions run = options.run;
  run.extra_context["frontier"] = identity;

  std::unique_ptr<batch::TrialRunner> runner = factory(suite);
  const std::vector<batch::InputFile> inputs = batch::suite_inputs(suite, *runner);
  const fs::path dir =
      run.output_dir.empty() ? default_output_dir(suite.name + "-frontier") : run.output_dir;
  const int jobs = run.jobs > 0 ? run.jobs : batch::default_jobs();
  RunFolder folder = open_run_folder(dir, suite, inputs, run, jobs, "crawlbench frontier",
                                     json{{"frontier", identity}}, err);
  std::map<std::string, json> recorded;
  for (json& r : folder.previous_records) {
    const std::string id = r.value("trial_id", "");
    recorded.emplace(id, std::move(r));
  }

  FrontierReport report;
  report.output_dir = dir;
  const Progress::Style style = progress_style(run.progress);
  Progress progress(err, style, options.budget * line_count, 0, 0);
  const batch::SchedulerOptions scheduler = scheduler_options(suite, run, jobs, cancel);
  TrialRecorder recorder(dir, run.record, progress);
  const batch::FinishedCallback on_finished = [&](batch::FinishedTrial&& done) {
    const std::string id = done.record.value("trial_id", "");
    json record = done.record;
    recorder(std::move(done));
    recorded[id] = std::move(record);
    ++report.trials_run;
  };
  uint64_t next_index = 0;
  bool interrupted = false;
  for (size_t round = 1; !interrupted; ++round) {
    std::vector<Planned> planned;
    for (size_t l = 0; l < lines.size(); ++l) {
      Line& line = lines[l];
      if (line.done) continue;
      const size_t count = std::min(options.batch, options.budget - line.trials);
      for (const double x : line.posterior.next_batch(count)) {
        planned.push_back({l, x, make_ref(next_index++, x, line)});
      }
    }
    if (planned.empty()) break;
    std::vector<batch::TrialRef> todo;
    for (const Planned& p : planned) {
      const auto it = recorded.find(p.ref.id);
      if (it == recorded.end()) {
        todo.push_back(p.ref);
        continue;
      }
      // A record of this folder must be the trial the search asks for now.
      const json search = it->second.value("search", json::object());
      for (const batch::ParameterOverride& o : p.ref.overrides) {
        if (!search.contains(o.key_path) || search[o.key_path] != json(o.value)) {
          throw core::InputError(
              "cannot resume in " + dir.string() + ": its trial " + p.ref.id +
              " was not made by this search (" + o.key_path + " " +
              (search.contains(o.key_path) ? search[o.key_path].dump() : std::string("absent")) +
              ", the search asks for " + batch::format_double(o.value) + ")");
        }
      }
      ++report.trials_reused;
      progress.finished(it->second.value("outcome", "") == "success");
    }
    try {
      if (run.executor) {
        run.executor(suite, todo, *runner, scheduler, dir, on_finished);
      } else {
        batch::run_trials(suite, todo, *runner, scheduler, on_finished);
      }
    } catch (const core::FileError& e) {
      progress.close();
      throw core::FileError(std::string(e.what()) + "\nthe search stopped; its trials so far " +
                            "are recorded in " + dir.string() +
                            "; once the cause is fixed, run it again with --resume");
    }
    if (cancel && cancel->load()) {
      interrupted = true;
      break;
    }
    // Outcomes enter the posteriors in trial order, whatever order they finished in.
    for (const Planned& p : planned) {
      Line& line = lines[p.line];
      const std::string outcome = recorded.at(p.ref.id).value("outcome", "");
      ++line.trials;
      if (outcome == "error") {
        ++line.errors;
      } else {
        line.posterior.add(p.x, outcome == "success");
      }
    }
    for (Line& line : lines) {
      if (line.done) continue;
      const ThresholdEstimate e = line.posterior.estimate();
      if (style != Progress::Style::kQuiet) {
        if (style == Progress::Style::kBar) err << "\r\033[K";  // over the bar; it redraws below
        err << "round " << round << ": ";
        if (across) err << across->key << " = " << format_value(*line.across_value) << ": ";
        err << searched.key << " = " << describe(e) << " after " << line.trials << " trials\n";
      }
      line.rounds.push_back({{"round", round},
                             {"trials", line.trials},
                             {"median", e.median},
                             {"lower", e.lower},
                             {"upper", e.upper}});
      line.done =
          line.trials >= options.budget || (options.width && e.upper - e.lower <= *options.width);
    }
  }
  progress.close();

  json frontier = identity;
  frontier["method"] =
      "logistic success curve, grid posterior over crossing and scale (uniform, log-uniform), "
      "trials placed by one-step expected variance reduction; equal-tailed credible interval "
      "(src/analysis/README.md, \"Success thresholds\")";
  frontier["complete"] = !interrupted;
  frontier["lines"] = json::array();
  std::ostringstream table;
  table << "frontier of " << scenario.name << ": " << searched.key
        << " where P(success) = " << options.target << ", " << confidence * 100
        << (across ? (simultaneous ? " % band (simultaneous: each slice at " +
                                         format_value(slice_confidence * 100) + " %)"
                                   : std::string(" % band (pointwise)"))
                   : std::string(" % interval"))
        << (options.trend == Trend::kFalling ? " (success falls as it grows)\n"
                                             : " (success rises as it grows)\n");
  for (const Line& line : lines) {
    FrontierLine result;
    result.across_value = line.across_value;
    result.estimate = line.posterior.estimate();
    result.trials = line.trials;
    result.errors = line.errors;
    json curve = json::array();
    for (int i = 0; i <= 40; ++i) {
      const double x = config.lower + (config.upper - config.lower) * i / 40.0;
      const auto point = line.posterior.success_probability(x, slice_confidence);
      curve.push_back(
          {{"x", x}, {"mean", point.mean}, {"lower", point.lower}, {"upper", point.upper}});
    }
    frontier["lines"].push_back(
        {{"across_value", line.across_value ? json(*line.across_value) : json()},
         {"estimate", estimate_json(result.estimate)},
         {"trials", line.trials},
         {"errors", line.errors},
         {"rounds", line.rounds},
         {"curve", curve}});
    if (across)
      table << "  " << across->key << " = " << format_value(*line.across_value) << ": ";
    else
      table << "  ";
    table << searched.key << " = " << describe(result.estimate) << " after " << line.trials
          << " trials";
    if (line.errors) table << " (" << line.errors << " errors, not counted)";
    table << "\n";
    report.lines.push_back(result);
  }
  core::write_file_atomically(dir / "frontier.json",
                              frontier.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
  core::write_file_atomically(dir / "frontier.md", "# " + table.str());
  write_summaries(dir);
  out << table.str();
  if (interrupted) {
    err << "interrupted: " << recorded.size() << " trials recorded in " << dir.string()
        << "; run the same command again with --resume to finish the search\n";
    report.exit_code = static_cast<int>(core::ExitCode::kInterrupted);
  } else {
    err << "results in " << dir.string() << "\n";
  }
  return report;
}

}  // namespace crawlbench::study
