#include "batch/suite.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "core/files.hpp"
#include "core/rng.hpp"
#include "core/text.hpp"

namespace crawlbench::batch {
namespace {

namespace fs = std::filesystem;

/// The blocks of a trial document that belong to other layers: passed through with their
/// distributions resolved. `success`, `metrics` and `start` are read here.
const std::vector<std::string> kPassThrough = {"robot",      "controller", "sensor",
                                               "map_source", "physics",    "command"};
const std::vector<std::string> kTrialKeys = {"robot",   "controller", "sensor",  "map_source",
                                             "physics", "command",    "success", "metrics",
                                             "start",   "terrain"};
constexpr int kMaxIncludeDepth = 16;

/// A copy of a terrain tree whose relative `file:` paths (plain, or the values of a choice or
/// grid) are made absolute in `dir`, the folder of the file they were written in: the trial
/// document then names the same files from any working directory.
YAML::Node with_absolute_files(const YAML::Node& terrain, const fs::path& dir) {
  const auto absolute = [&dir](const YAML::Node& value) -> YAML::Node {
    if (!value.IsScalar()) return value;
    const fs::path path = value.Scalar();
    if (path.empty() || path.is_absolute()) return value;
    return YAML::Node((fs::absolute(dir) / path).lexically_normal().string());
  };
  YAML::Node out = deep_copy(terrain);
  const std::function<void(YAML::Node)> visit = [&](YAML::Node node) {
    if (node.IsSequence()) {
      for (YAML::Node element : node) visit(element);
      return;
    }
    if (!node.IsMap()) return;
    for (auto entry : node) {
      YAML::Node value = entry.second;
      if (entry.first.Scalar() != "file") {
        visit(value);
      } else if (value.IsScalar()) {
        node[entry.first] = absolute(value);
      } else if (value.IsMap()) {
        for (const char* list : {"choice", "grid"}) {
          YAML::Node values = value[list];
          if (!values.IsSequence()) continue;
          for (std::size_t i = 0; i < values.size(); ++i) values[i] = absolute(values[i]);
        }
      }
    }
  };
  visit(out);
  return out;
}

/// A copy of a `robot:` block (a path, or a map with `file:`) written in a file of `dir` whose
/// relative robot file is found from `dir` (as the runner looks: `dir`, its ancestors, the
/// installed data), with that file's absolute path: a suite that includes the block from
/// another folder then loads the robot its author meant. A file not found there is left as
/// written (the runner looks again from the suite's folder and names it if it fails).
YAML::Node with_robot_found_from(const YAML::Node& robot, const fs::path& dir) {
  const auto found = [&dir](const YAML::Node& value) -> YAML::Node {
    if (!value.IsScalar() || value.Scalar().empty() || fs::path(value.Scalar()).is_absolute()) {
      return value;
    }
    try {
      return YAML::Node(
          fs::absolute(core::resolve_data_path(value.Scalar(), dir)).lexically_normal().string());
    } catch (const core::FileError&) {
      return value;
    }
  };
  if (robot.IsScalar()) return found(robot);
  YAML::Node out = deep_copy(robot);
  if (out.IsMap() && out["file"]) out["file"] = found(out["file"]);
  return out;
}

struct Reader {
  SuiteReadOptions options;
  fs::path suite_dir;  ///< the folder of the suite file read (not of its includes)
  std::shared_ptr<core::Diagnostics> sink = std::make_shared<core::Diagnostics>();
  std::vector<std::string> include_stack;
  std::map<std::string, core::SourceLocation> scenario_where;
  KeyLocations suite_keys;                            // trial blocks at suite level
  std::map<std::string, KeyLocations> scenario_keys;  // by scenario name

  /// Records where `node` (at `path` of a trial document) and everything under it was written.
  static void record_locations(const YAML::Node& node, const std::string& path,
                               const std::string& file, KeyLocations& out) {
    core::KeyOrigin origin;
    origin.where.file = file;
    const YAML::Mark mark = node.Mark();
    if (!mark.is_null()) {
      origin.where.line = mark.line + 1;
      origin.where.column = mark.column + 1;
    }
    if (is_distribution(node)) {
      origin.note = "the value drawn or swept by the distribution written here";
      out.insert_or_assign(path, origin);
      return;
    }
    out.insert_or_assign(path, origin);
    if (node.IsMap()) {
      for (const auto& entry : node) {
        record_locations(entry.second, path + "." + entry.first.Scalar(), file, out);
      }
    } else if (node.IsSequence()) {
      for (size_t i = 0; i < node.size(); ++i) {
        record_locations(node[i], path + "[" + std::to_string(i) + "]", file, out);
      }
    }
  }
  fs::path top_directory;

  void report(const core::SourceLocation& where, const std::string& path,
              const std::string& message) {
    sink->add(core::Diagnostic{where, path, message});
  }

  void check_start(const core::ConfigNode& node) {
    if (!node.exists()) return;
    for (const char* key : {"x_m", "y_m", "z_m", "yaw_deg"}) {
      const core::ConfigNode c = node.child(key);
      if (!c.exists()) continue;
      if (is_distribution(c.yaml())) {
        check_distributions(c);
      } else {
        c.as_double();
      }
    }
  }

  void check_statistics(const core::ConfigNode& node) {
    StatisticsConfig s;
    node.read("confidence", s.confidence, {0.0, 1.0, true, true});
    node.read("reliability_confidence", s.reliability_confidence, {0.0, 1.0, true, true});
    node.read("bins", s.bins, core::Range::closed(1, 100));
  }

  void check_gate(const core::ConfigNode& node) { read_gate(node); }

  static GateConfig read_gate(const core::ConfigNode& node) {
    GateConfig g;
    node.read("confidence", g.confidence, {0.0, 1.0, true, true});
    node.read("tilt_tolerance_deg", g.tilt_tolerance_deg, core::Range::non_negative());
    node.read("collision_tolerance", g.collision_tolerance, core::Range::non_negative());
    for (const core::ConfigNode& r : node.child("rules").elements()) {
      GateRule rule;
      r.read("scenarios", rule.scenarios);
      auto opt = [&](const char* key, std::optional<double>& v, const core::Range& range) {
        if (!r.has(key)) return;
        double x = 0.0;
        r.read(key, x, range);
        v = x;
      };
      opt("min_success_rate", rule.min_success_rate, core::Range::closed(0, 1));
      opt("min_success_lower_bound", rule.min_success_lower_bound, core::Range::closed(0, 1));
      opt("max_p95_tilt_deg", rule.max_p95_tilt_deg, core::Range::closed(0, 180));
      opt("max_collision_rate", rule.max_collision_rate, core::Range::non_negative());
      opt("max_tick_p99_ms", rule.max_tick_p99_ms, core::Range::positive());
      opt("max_tick_slowdown", rule.max_tick_slowdown, core::Range::at_least(1));
      opt("min_real_time_factor", rule.min_real_time_factor, core::Range::positive());
      if (r.has("max_errors")) {
        int e = 0;
        r.read("max_errors", e, core::Range::non_negative());
        rule.max_errors = e;
      }
      g.rules.push_back(rule);
    }
    return g;
  }

  /// Checks the trial-document blocks present in `node` (suite level or one scenario).
  void check_trial_blocks(const core::ConfigNode& node) {
    for (const std::string& key : kPassThrough) check_distributions(node.child(key));
    if (node.has("success")) read_success_criteria(node.child("success"), false);
    if (node.has("metrics")) read_metrics_config(node.child("metrics"));
    check_start(node.child("start"));
    const core::ConfigNode terrain = node.child("terrain");
    if (terrain.exists() && !terrain.is_scalar()) check_distributions(terrain);
  }

  std::optional<fs::path> find_terrain(const std::string& name, const fs::path& base) {
    std::vector<fs::path> dirs = options.terrain_dirs;
    // A suite given as a bare file name has an empty folder: it is the working directory.
    for (fs::path d = base.empty() ? fs::current_path() : fs::absolute(base);;
         d = d.parent_path()) {
      dirs.push_back(d / "terrains");
      if (d == d.parent_path()) break;
    }
    dirs.insert(dirs.begin() + static_cast<long>(options.terrain_dirs.size()), base);
    for (const fs::path& d : dirs) {
      for (const char* ext : {".yaml", ".yml"}) {
        const fs::path candidate = d / (name + ext);
        std::error_code ec;
        if (fs::is_regular_file(candidate, ec)) return candidate;
      }
    }
    return std::nullopt;
  }

  /// Loads `terrains/NAME.yaml`, checks its distributions in its own file, returns its tree.
  YAML::Node load_terrain(const core::ConfigNode& at, const std::string& name, const fs::path& base,
                          KeyLocations& keys) {
    const auto file = find_terrain(name, base);
    if (!file) {
      at.error("no terrain named '" + name + "' (looked for " + name +
               ".yaml in the --terrain-dir folders and the terrains/ folders above the suite)");
      return {};
    }
    auto document = core::ConfigDocument::load_file(*file, sink);
    if (!document->parsed()) return {};
    core::ConfigNode root = document->root();
    check_distributions(root);
    document->check_unknown_keys();
    for (const auto& entry : root.yaml()) {
      record_locations(entry.second, "terrain." + entry.first.Scalar(), document->file_name(),
                       keys);
    }
    return with_absolute_files(root.yaml(), document->base_directory());
  }

  /// One file: its own keys checked strictly, its includes merged beneath it.
  YAML::Node load(const core::ConfigNode& root, const fs::path& base) {
    if (root.has("kind")) {
      std::string kind;
      static const std::vector<std::string> kKinds = {"suite"};
      root.read_choice("kind", kind, kKinds);
    }
    YAML::Node merged(YAML::NodeType::Map);
    std::vector<std::string> includes;
    const core::ConfigNode include = root.child("include");
    if (include.is_scalar()) {
      root.read("include", includes.emplace_back());
    } else {
      root.read("include", includes);
    }
    for (const std::string& inc : includes) {
      fs::path path = inc;
      if (path.is_relative()) path = base / path;
      const std::string key = fs::weakly_canonical(path).string();
      if (std::find(include_stack.begin(), include_stack.end(), key) != include_stack.end() ||
          include_stack.size() > kMaxIncludeDepth) {
        include.error("include cycle: " + inc + " includes itself");
        continue;
      }
      auto document = core::ConfigDocument::load_file(path, sink);
      if (!document->parsed()) continue;
      include_stack.push_back(key);
      const YAML::Node layer = load(document->root(), document->base_directory());
      include_stack.pop_back();
      document->check_unknown_keys();
      merged = merge_layers(merged, layer);
    }

    std::string name;
    root.read("name", name);
    uint64_t seed = 0;
    root.read("seed", seed);
    std::string description;
    root.read("description", description);
    double wall_time_s = 0.0;
    root.child("limits").read("wall_time_s", wall_time_s, core::Range::non_negative());
    check_statistics(root.child("statistics"));
    check_gate(root.child("gate"));
    check_trial_blocks(root);

    YAML::Node own(YAML::NodeType::Map);
    const std::string file = root.location().file;
    for (const auto& entry : root.yaml()) {
      const std::string key = entry.first.Scalar();
      if (key == "include" || key == "kind" || key == "scenarios") continue;
      record_locations(entry.second, key, file, suite_keys);
      own[key] = key == "terrain" && entry.second.IsMap() ? with_absolute_files(entry.second, base)
                 : key == "robot" && fs::weakly_canonical(base) != suite_dir
                     ? with_robot_found_from(entry.second, base)
                     : entry.second;
    }
    YAML::Node scenarios(YAML::NodeType::Sequence);
    for (const core::ConfigNode& s : root.child("scenarios").elements()) {
      std::string scenario_name;
      if (s.require("name")) s.read("name", scenario_name);
      uint64_t trials = 0;
      if (s.require("trials")) {
        int64_t t = 0;
        s.read("trials", t);
        if (s.child("trials").exists() && t < 1) {
          s.error_at("trials", "a scenario needs at least 1 trial (got " + std::to_string(t) +
                                   "); a suite with zero trials is refused");
        }
        trials = static_cast<uint64_t>(std::max<int64_t>(t, 0));
      }
      (void)trials;
      s.read("description", description);
      check_trial_blocks(s);
      YAML::Node scenario(YAML::NodeType::Map);
      KeyLocations& keys = scenario_keys[scenario_name];
      for (const auto& entry : s.yaml()) {
        scenario[entry.first.Scalar()] = entry.second;
        record_locations(entry.second, entry.first.Scalar(), file, keys);
      }
      const core::ConfigNode terrain = s.child("terrain");
      if (terrain.is_scalar()) {
        const std::string terrain_name = terrain.yaml().Scalar();
        scenario["terrain"] = load_terrain(terrain, terrain_name, base, keys);
        scenario["terrain_name"] = terrain_name;
      } else if (terrain.exists()) {
        scenario["terrain"] = with_absolute_files(terrain.yaml(), base);
      }
      if (!scenario_name.empty()) {
        if (scenario_where.count(scenario_name)) {
          s.error_at("name", "scenario '" + scenario_name + "' is defined twice");
        }
        scenario_where[scenario_name] = s.location();
      }
      scenarios.push_back(scenario);
    }
    own["scenarios"] = scenarios;
    return merge_layers(merged, own);
  }

  /// Later layers override earlier ones; scenario lists concatenate.
  static YAML::Node merge_layers(const YAML::Node& base, const YAML::Node& over) {
    YAML::Node out = deep_copy(base);
    for (const auto& entry : over) {
      const std::string key = entry.first.Scalar();
      if (key == "scenarios" && out["scenarios"]) {
        YAML::Node list = out["scenarios"];
        for (const auto& s : entry.second) list.push_back(s);
        continue;
      }
      const YAML::Node previous = base[key];
      out[key] = deep_merge(previous, entry.second);
    }
    return out;
  }

 public:
  /// A block that names another `type:` (a pure_pursuit command over a constant one) is a
  /// different thing: it replaces the block instead of inheriting keys that do not apply.
  static bool changes_type(const YAML::Node& base, const YAML::Node& over) {
    const YAML::Node base_type = base["type"];
    const YAML::Node over_type = over["type"];
    return base_type && over_type && base_type.IsScalar() && over_type.IsScalar() &&
           base_type.Scalar() != over_type.Scalar();
  }

  static YAML::Node deep_merge(const YAML::Node& base, const YAML::Node& over) {
    if (!over.IsDefined() || over.IsNull()) return deep_copy(base);
    if (!base.IsDefined() || !base.IsMap() || !over.IsMap() || is_distribution(over) ||
        is_distribution(base) || changes_type(base, over)) {
      return deep_copy(over);
    }
    YAML::Node out = deep_copy(base);
    for (const auto& entry : over) {
      const std::string key = entry.first.Scalar();
      out[key] = deep_merge(base[key], entry.second);
    }
    return out;
  }
};

SuiteSpec finish_suite(Reader& reader, const YAML::Node& merged, const fs::path& file,
                       const core::SourceLocation& top) {
  SuiteSpec suite;
  suite.file = file;
  if (merged["name"]) suite.name = merged["name"].as<std::string>();
  if (suite.name.empty()) reader.report(top, "name", "missing: a suite needs a name");
  if (merged["seed"]) suite.seed = merged["seed"].as<uint64_t>();
  if (merged["limits"] && merged["limits"]["wall_time_s"]) {
    suite.wall_time_limit_s = merged["limits"]["wall_time_s"].as<double>();
  }
  const YAML::Node stats = merged["statistics"];
  if (stats) {
    if (stats["confidence"]) suite.statistics.confidence = stats["confidence"].as<double>();
    if (stats["reliability_confidence"]) {
      suite.statistics.reliability_confidence = stats["reliability_confidence"].as<double>();
    }
    if (stats["bins"]) suite.statistics.bins = stats["bins"].as<int>();
  }
  if (merged["gate"]) {
    // Checked where it was written already; read again from the merged tree for the values.
    suite.gate = core::read_config_string(emit_yaml(merged["gate"]), file.string() + " (gate)",
                                          [](core::ConfigNode r) { return Reader::read_gate(r); });
  }
  const YAML::Node scenarios = merged["scenarios"];
  if (!scenarios || scenarios.size() == 0) {
    reader.report(top, "scenarios", "missing: a suite needs at least one scenario");
  }
  YAML::Node expanded(YAML::NodeType::Map);
  expanded["kind"] = "suite";
  expanded["name"] = suite.name;
  expanded["seed"] = suite.seed;
  for (const char* key : {"description", "limits", "statistics", "gate"}) {
    if (merged[key]) expanded[key] = deep_copy(merged[key]);
  }
  YAML::Node expanded_scenarios(YAML::NodeType::Sequence);
  for (size_t i = 0; scenarios && i < scenarios.size(); ++i) {
    const YAML::Node s = scenarios[i];
    ScenarioSpec spec;
    spec.name = s["name"] ? s["name"].as<std::string>() : "";
    spec.trials = s["trials"] ? s["trials"].as<uint64_t>() : 0;
    spec.where = reader.scenario_where.count(spec.name) ? reader.scenario_where[spec.name] : top;
    if (s["terrain_name"]) spec.terrain_name = s["terrain_name"].as<std::string>();
    YAML::Node doc(YAML::NodeType::Map);
    for (const std::string& key : kTrialKeys) {
      const YAML::Node merged_value = Reader::deep_merge(merged[key], s[key]);
      if (merged_value.IsDefined() && !merged_value.IsNull()) doc[key] = merged_value;
    }
    const std::string where = "scenarios[" + std::to_string(i) + "] (" + spec.name + ")";
    const YAML::Node success = doc["success"];
    if (!success || !success["goal"] || !success["time_limit_s"]) {
      reader.report(spec.where, where + ".success",
                    "no success criteria: every scenario needs success.goal and "
                    "success.time_limit_s (from the suite, an include or the scenario); a "
                    "suite without them is refused");
    }
    if (!doc["terrain"]) reader.report(spec.where, where + ".terrain", "missing: no terrain");
    spec.document = doc;
    spec.document_yaml = emit_yaml(doc);
    auto keys = std::make_shared<KeyLocations>(reader.suite_keys);
    for (const auto& [path, origin] : reader.scenario_keys[spec.name]) {
      keys->insert_or_assign(path, origin);
    }
    spec.key_locations = std::move(keys);
    spec.grid_axes = find_grid_axes(doc);
    spec.grid_points = grid_point_count(spec.grid_axes);
    YAML::Node e(YAML::NodeType::Map);
    e["name"] = spec.name;
    e["trials"] = spec.trials;
    if (!spec.terrain_name.empty()) e["terrain_name"] = spec.terrain_name;
    e["trial_document"] = deep_copy(doc);
    expanded_scenarios.push_back(e);
    suite.scenarios.push_back(std::move(spec));
  }
  expanded["scenarios"] = expanded_scenarios;
  if (!reader.sink->empty()) throw core::ConfigError(*reader.sink);
  suite.expanded = expanded;
  suite.expanded_yaml = emit_yaml(expanded);
  suite.hash = hash_hex(suite.expanded_yaml);
  // Surface errors of drawn values before anything runs: resolve the first repetition of
  // every grid point (bounded, so a huge sweep does not stall the start).
  for (size_t s = 0; s < suite.scenarios.size(); ++s) {
    const size_t points = std::min<size_t>(suite.scenarios[s].grid_points, 256);
    for (size_t g = 0; g < points; ++g) {
      make_trial(suite, TrialRef{s, g, trial_id(suite.scenarios[s].name, g)});
    }
  }
  return suite;
}

// The override replaces a number (or what a distribution drew there): a key the scenario does
// not write would be an unknown key to its layer's reader, so it is refused here, by name.
void apply_override(Resolution& r, const ParameterOverride& o, const std::string& scenario) {
  std::vector<std::string> parts;
  std::istringstream path(o.key_path);
  for (std::string part; std::getline(path, part, '.');) parts.push_back(part);
  YAML::Node node = r.tree;
  for (const std::string& part : parts) {
    if (!node.IsMap() || !node[part]) {
      throw core::InputError("scenario '" + scenario + "' has no key '" + o.key_path +
                             "' to set (the key must be written in the suite, its includes or " +
                             "its terrain)");
    }
    node.reset(node[part]);
  }
  double number = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, number)) {
    throw core::InputError("scenario '" + scenario + "': '" + o.key_path +
                           "' is not a number, so a search cannot set it");
  }
  node = format_double(o.value);
  const auto same_key = [&](const ParameterValue& p) { return p.key_path == o.key_path; };
  r.parameters.erase(std::remove_if(r.parameters.begin(), r.parameters.end(), same_key),
                     r.parameters.end());
  r.parameters.push_back(ParameterValue{o.key_path, "search", YAML::Node(format_double(o.value))});
}

SuiteSpec read_from_document(core::ConfigDocument& document, const SuiteReadOptions& options,
                             const fs::path& file, const fs::path& base) {
  Reader reader;
  reader.options = options;
  reader.sink = document.shared_diagnostics();
  if (!document.parsed()) throw core::ConfigError(*reader.sink);
  reader.include_stack.push_back(fs::weakly_canonical(file).string());
  reader.suite_dir = fs::weakly_canonical(base);
  const YAML::Node merged = reader.load(document.root(), base);
  document.check_unknown_keys();
  if (!reader.sink->empty()) throw core::ConfigError(*reader.sink);
  return finish_suite(reader, merged, file, document.root().location());
}

}  // namespace

StartPose read_start_pose(const core::ConfigNode& node) {
  StartPose p;
  node.read("x_m", p.x_m);
  node.read("y_m", p.y_m);
  if (node.has("z_m")) {
    double z = 0.0;
    node.read("z_m", z);
    p.z_m = z;
  }
  node.read_degrees("yaw_deg", p.yaw_rad, core::Range::closed(-360.0, 360.0));
  return p;
}

SuiteSpec read_suite_file(const fs::path& file, const SuiteReadOptions& options) {
  auto document = core::ConfigDocument::load_file(file);
  return read_from_document(*document, options, file, document->base_directory());
}

SuiteSpec read_suite_string(const std::string& text, const std::string& name,
                            const fs::path& base_directory, const SuiteReadOptions& options) {
  auto document = core::ConfigDocument::load_string(text, name);
  return read_from_document(*document, options, base_directory / name, base_directory);
}

std::string trial_id(const std::string& scenario, uint64_t index) {
  return scenario + "#" + std::to_string(index);
}

uint64_t ScenarioSpec::trial_count() const {
  if (grid_points != 0 && trials > std::numeric_limits<uint64_t>::max() / grid_points) {
    return std::numeric_limits<uint64_t>::max();
  }
  return trials * grid_points;
}

Trial make_trial(const SuiteSpec& suite, const TrialRef& ref) {
  const ScenarioSpec& scenario = suite.scenarios.at(ref.scenario);
  Trial t;
  t.id = ref.id;
  t.suite = suite.name;
  t.scenario = scenario.name;
  t.scenario_order = ref.scenario;
  t.index = ref.index;
  t.grid_point = static_cast<size_t>(ref.index % scenario.grid_points);
  t.repetition = ref.index / scenario.grid_points;
  t.seed = core::trial_seed(suite.seed, scenario.name, ref.index);
  const YAML::Node document = YAML::Load(scenario.document_yaml);  // this thread's own tree
  Resolution r = resolve_parameters(document, t.grid_point, t.seed);
  for (const ParameterOverride& o : ref.overrides) apply_override(r, o, scenario.name);
  YAML::Node doc(YAML::NodeType::Map);
  YAML::Node meta(YAML::NodeType::Map);
  meta["suite"] = suite.name;
  meta["scenario"] = scenario.name;
  meta["trial"] = ref.index;
  meta["seed"] = t.seed;
  if (!scenario.terrain_name.empty()) meta["terrain_name"] = scenario.terrain_name;
  doc["meta"] = meta;
  for (const auto& entry : r.tree) doc[entry.first.Scalar()] = entry.second;
  t.resolved = doc;
  t.resolved_yaml = emit_yaml(doc);
  t.scenario_hash = hash_hex(t.resolved_yaml);
  t.parameters = std::move(r.parameters);
  for (const ParameterOverride& o : ref.overrides) t.overrides.emplace_back(o.key_path, o.value);
  t.key_locations = scenario.key_locations;
  struct Owned {
    SuccessCriteria success;
    MetricsConfig metrics;
    StartPose start;
  };
  const std::unique_ptr<core::ConfigDocument> trial_document = load_trial_document(t);
  const core::ConfigNode root = trial_document->root();
  for (const char* key :
       {"meta", "robot", "controller", "sensor", "map_source", "physics", "command", "terrain"}) {
    root.child(key).accept_any();
  }
  Owned owned;
  owned.success = read_success_criteria(root.child("success"), true);
  owned.metrics = read_metrics_config(root.child("metrics"));
  owned.start = read_start_pose(root.child("start"));
  trial_document->finish();
  t.success = owned.success;
  t.metrics = owned.metrics;
  t.start = owned.start;
  return t;
}

GateConfig read_gate_config(const core::ConfigNode& node) { return Reader::read_gate(node); }

std::string hash_hex(const std::string& text) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx",
                static_cast<unsigned long long>(core::hash_string(text)));
  return buffer;
}

}  // namespace crawlbench::batch
