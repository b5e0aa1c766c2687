#include "report/html_report.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <map>
#include <ostream>
#include <set>
#include <sstream>

#include "analysis/failures.hpp"
#include "batch/records.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/frames.hpp"
#include "core/text.hpp"
#include "report/height_image.hpp"
#include "report/pictures.hpp"
#include "report/process.hpp"

#ifndef CRAWLBENCH_SOURCE_TREE
#define CRAWLBENCH_SOURCE_TREE ""
#endif

namespace crawlbench::report {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kStyle = R"(
body{font-family:system-ui,-apple-system,"Segoe UI",Helvetica,Arial,sans-serif;margin:24px auto;
max-width:1200px;color:#222;background:#fff;line-height:1.4;padding:0 16px}
h1{font-size:26px;border-bottom:3px solid #2d5fcd;padding-bottom:6px}
h2{font-size:20px;margin-top:36px;border-bottom:1px solid #ccc;padding-bottom:4px}
h3{font-size:16px;margin:22px 0 6px}
table{border-collapse:collapse;margin:8px 0 16px;font-size:13px}
th,td{border:1px solid #c8ccd4;padding:4px 8px;text-align:right}
th{background:#e8eef9;text-align:center}
td.l,th.l{text-align:left}
tr:nth-child(even) td{background:#f6f8fb}
.meta td{text-align:left}
.ok{color:#1d7a33;font-weight:600}.bad{color:#b3261e;font-weight:600}
figure{display:inline-block;margin:6px 10px 14px 0;vertical-align:top}
figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:12px;color:#555}
.warn{background:#fff4d6;border:1px solid #e6c766;padding:8px 12px;margin:8px 0}
.failure{border-left:4px solid #b3261e;padding-left:12px;margin:18px 0}
.legend span{display:inline-block;padding:1px 8px;margin-right:6px;border:1px solid #999}
)";

std::string fmt(const json& v, int digits, double scale = 1.0) {
  if (!v.is_number()) return "–";
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << v.get<double>() * scale;
  return out.str();
}

std::string deg(const json& v) { return fmt(v, 1, 180.0 / core::kPi); }

const json& at(const json& j, std::initializer_list<const char*> path) {
  static const json kNull;
  const json* node = &j;
  for (const char* key : path) {
    if (!node->is_object() || !node->contains(key)) return kNull;
    node = &(*node)[key];
  }
  return *node;
}

std::string text_of(const json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

std::string rate_cell(const json& g) {
  if (!g["success_rate"].is_number()) return "–";
  return fmt(g["success_rate"], 2) + " [" + fmt(at(g, {"success_interval", "lower"}), 2) + ", " +
         fmt(at(g, {"success_interval", "upper"}), 2) + "]";
}

std::string outcomes_cell(const json& g) {
  std::string s;
  if (!g.contains("outcomes")) return s;
  for (const auto& [name, count] : g["outcomes"].items()) {
    if (!s.empty()) s += ", ";
    s += name + " " + text_of(count);
  }
  return core::escape_xml(s);
}

std::string image_tag(const std::vector<uint8_t>& png, const std::string& alt, int max_width = 0) {
  std::string style =
      max_width > 0 ? " style=\"max-width:" + std::to_string(max_width) + "px\"" : "";
  return "<img alt=\"" + core::escape_xml(alt) + "\"" + style + " src=\"" + data_uri(png) + "\">";
}

std::string figure(const std::vector<uint8_t>& png, const std::string& caption, int max_width = 0) {
  // A figure as wide as its image, so that captions wrap and pictures sit side by side.
  const std::string style =
      max_width > 0 ? " style=\"width:" + std::to_string(max_width) + "px;max-width:100%\"" : "";
  return "<figure" + style + ">" + image_tag(png, caption, max_width) + "<figcaption>" +
         core::escape_xml(caption) + "</figcaption></figure>\n";
}

std::vector<uint8_t> read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

/// A failure group's representative as a short replay, embedded as an MP4 data URI so that the
/// report stays one file: 320x180 at 10 frames/s, the whole trial in at most 20 s of video.
/// A warning instead when it cannot be made (no ffmpeg, no trajectory).
std::string replay_video(const ResultsFolder& results, const std::string& trial_id,
                         const std::string& caption, const fs::path& scratch_dir,
                         const std::shared_ptr<const sensors::EmbreeDevice>& device,
                         ReportStats& stats, std::ostream& log) {
  try {
    const RecordedTrial trial = results.load(trial_id, true);
    ReplayOptions replay;
    fs::create_directories(scratch_dir);
    replay.output =
        scratch_dir / (fs::path(batch::trajectory_file_name(trial_id)).stem().string() + ".mp4");
    replay.width = 320;
    replay.height = 180;
    replay.fps = 10.0;
    const double duration_s = trial.trajectory.back().time_s - trial.trajectory.front().time_s;
    replay.speed = std::clamp(duration_s / 20.0, 1.0, 100.0);
    const ReplayStats made = write_replay(trial, replay, device);
    ++stats.videos;
    std::ostringstream text;
    text << caption << " (" << made.frames << " frames, " << std::fixed << std::setprecision(1)
         << replay.speed << "x real time)";
    return "<figure style=\"width:320px;max-width:100%\"><video controls muted loop width=\"320\" "
           "height=\"180\" src=\"" +
           data_uri(read_bytes(replay.output), "video/mp4") + "\"></video><figcaption>" +
           core::escape_xml(text.str()) + "</figcaption></figure>\n";
  } catch (const std::exception& e) {
    const std::string w = "no replay video of " + trial_id + ": " + e.what();
    stats.warnings.push_back(w);
    log << "crawlbench report: warning: " << w << "\n";
    return "<p class=\"warn\">" + core::escape_xml(w) + "</p>\n";
  }
}

/// Runs the plotting script; returns index.json's plots (empty on failure, with a warning).
json make_plots(const ResultsFolder& results, const ReportOptions& options,
                const fs::path& plots_dir, const std::vector<std::string>& trial_ids,
                ReportStats& stats, std::ostream& log) {
  auto warn = [&](const std::string& w) {
    stats.warnings.push_back(w);
    log << "crawlbench report: warning: " << w << "\n";
  };
  const fs::path script = options.plot_script.empty() ? find_plot_script() : options.plot_script;
  if (script.empty() || !fs::exists(script)) {
    warn(
        "the plotting script scripts/plots/crawlbench_plots.py was not found (set "
        "CRAWLBENCH_PLOT_SCRIPT); the report has no plots");
    return json::array();
  }
  if (!is_executable(options.python.string())) {
    warn(options.python.string() +
         " not found: plots need Debian's python3 with python3-matplotlib and python3-numpy "
         "(bash scripts/install-deps.sh); the report has its tables but no plots");
    return json::array();
  }
  std::error_code ec;
  fs::create_directories(plots_dir, ec);
  std::vector<std::string> args = {options.python.string(), script.string(), results.dir().string(),
                                   plots_dir.string(), "--trials"};
  args.insert(args.end(), trial_ids.begin(), trial_ids.end());
  const ProcessResult run = run_process(args);
  if (run.exit_code != 0) {
    std::string why = run.output;
    if (why.size() > 1500) why = "..." + why.substr(why.size() - 1500);
    warn(run.exit_code == 3
             ? "matplotlib or numpy is missing for " + options.python.string() +
                   " (apt-get install python3-matplotlib python3-numpy); the report has no "
                   "plots: " +
                   why
             : "the plotting script failed (exit " + std::to_string(run.exit_code) +
                   "); the report has no plots: " + why);
    return json::array();
  }
  std::ifstream in(plots_dir / "index.json");
  try {
    const json index = json::parse(in);
    return index.value("plots", json::array());
  } catch (const json::exception& e) {
    warn(std::string("the plotting script wrote no readable index.json: ") + e.what());
    return json::array();
  }
}

std::string metrics_table(const json& record) {
  const json& m = at(record, {"metrics"});
  std::ostringstream h;
  h << "<table><tr><th>sim time (s)</th><th>distance made good (m)</th><th>max |pitch| (°)</th>"
       "<th>max |roll| (°)</th><th>max tilt (°)</th><th>hull collisions</th>"
       "<th>frontal flipper impacts</th><th>flipper side contacts</th><th>mode switches</th>"
       "<th>energy injected (J)</th></tr><tr>"
    << "<td>" << fmt(at(m, {"sim_time_s"}), 2) << "</td><td>"
    << fmt(at(m, {"distance_made_good_m"}), 2) << "</td><td>" << deg(at(m, {"max_abs_pitch_rad"}))
    << "</td><td>" << deg(at(m, {"max_abs_roll_rad"})) << "</td><td>"
    << deg(at(m, {"max_tilt_rad"})) << "</td><td>" << text_of(at(m, {"hull_collisions"}))
    << "</td><td>" << text_of(at(m, {"flipper_frontal_impacts"})) << "</td><td>"
    << text_of(at(m, {"flipper_side_contacts"})) << "</td><td>" << text_of(at(m, {"mode_switches"}))
    << "</td><td>" << fmt(at(m, {"energy_injected_J"}), 2) << "</td></tr></table>\n";
  return h.str();
}

std::string time_label(double t) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << t << " s";
  return out.str();
}

/// Pictures of one trial: top-down with its path, Embree renders at the chosen moments.
std::string trial_pictures(const ResultsFolder& results, const std::string& trial_id,
                           const ReportOptions& options,
                           const std::shared_ptr<const sensors::EmbreeDevice>& device,
                           bool all_moments, ReportStats& stats, std::ostream& log) {
  std::ostringstream h;
  try {
    const RecordedTrial trial = results.load(trial_id, false);
    const TopDownImage top = top_down_picture(trial, 640);
    std::ostringstream caption;
    caption << "Top-down heights of " << trial_id << " (" << trial.terrain.description << "), blue "
            << std::fixed << std::setprecision(2) << top.z_min_m << " m to yellow " << top.z_max_m
            << " m, grid lines every 1 m, +x to the right; "
            << (trial.trajectory.empty() ? "start (no trajectory recorded)"
                                         : "path from green to red, orange = traversing, "
                                           "white = driving");
    h << figure(encode_png(top.image), caption.str(), top.image.width);
    ++stats.pictures;
    if (!trial.trajectory.empty()) {
      SceneRenderer renderer(device, trial.terrain, *trial.robot);
      std::vector<double> moments = chosen_moments(trial.trajectory);
      if (!all_moments && moments.size() > 1) moments = {moments[moments.size() / 2]};
      for (double t : moments) {
        const RgbImage image = perspective_picture(renderer, trial, t, CameraMode::kFollow,
                                                   options.picture_width, options.picture_height);
        const batch::TrajectoryRow row = state_at(trial.trajectory, t);
        std::ostringstream c;
        c << trial_id << " at " << time_label(t) << ": pitch " << std::fixed << std::setprecision(1)
          << core::rad_to_deg(row.pitch_rad) << "°, roll " << core::rad_to_deg(row.roll_rad)
          << "°, mode " << row.mode;
        h << figure(encode_png(image), c.str(), options.picture_width);
        ++stats.pictures;
      }
    }
  } catch (const std::exception& e) {
    const std::string w = "no pictures of " + trial_id + ": " + e.what();
    stats.warnings.push_back(w);
    log << "crawlbench report: warning: " << w << "\n";
    h << "<p class=\"warn\">" << core::escape_xml(w) << "</p>\n";
  }
  return h.str();
}

}  // namespace

fs::path find_plot_script() {
  const fs::path relative = fs::path("scripts") / "plots" / "crawlbench_plots.py";
  if (const char* env = std::getenv("CRAWLBENCH_PLOT_SCRIPT"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "crawlbench" / relative;
    if (fs::exists(installed)) return installed;
  }
  const fs::path source = fs::path(CRAWLBENCH_SOURCE_TREE) / relative;
  if (std::string(CRAWLBENCH_SOURCE_TREE).size() > 0 && fs::exists(source)) return source;
  return {};
}

ReportStats write_report(const ResultsFolder& results, const ReportOptions& options,
                         std::ostream& log) {
  ReportStats stats;
  stats.file = options.output.empty() ? results.dir() / "report.html" : options.output;
  const fs::path plots_dir =
      options.plots_dir.empty() ? results.dir() / "plots" : options.plots_dir;
  const json& context = results.context();
  const json& summary = results.summary();

  // Which trials get detail: failures (up to max_failures) and one per scenario.
  std::vector<const json*> failures;
  std::map<std::string, std::string> representative;  // scenario -> trial id
  std::vector<std::string> scenario_order;
  for (const json& r : results.records()) {
    const std::string id = r.value("trial_id", "");
    const std::string scenario = r.value("scenario", "");
    if (r.value("outcome", "") != "success") failures.push_back(&r);
    if (!representative.count(scenario)) {
      scenario_order.push_back(scenario);
      representative[scenario] = id;
    }
    // Prefer a trial whose trajectory was recorded.
    if (results.trajectory_file(id) && !results.trajectory_file(representative[scenario])) {
      representative[scenario] = id;
    }
  }
  stats.failures = static_cast<int>(failures.size());
  // Failures grouped by mechanism; each group's representative is listed (with pictures) first.
  const std::vector<analysis::FailureCluster> clusters = analysis::cluster_failures(failures);
  {
    std::vector<const json*> ordered;
    for (const analysis::FailureCluster& c : clusters) ordered.push_back(c.representative);
    for (const json* f : failures) {
      if (std::find(ordered.begin(), ordered.end(), f) == ordered.end()) ordered.push_back(f);
    }
    failures = ordered;
  }
  const size_t listed =
      std::min(failures.size(), static_cast<size_t>(std::max(0, options.max_failures)));
  stats.failures_listed = static_cast<int>(listed);
  std::vector<std::string> plot_ids;
  for (size_t i = 0; i < listed; ++i) plot_ids.push_back(failures[i]->value("trial_id", ""));
  for (const auto& s : scenario_order) plot_ids.push_back(representative[s]);
  const json plots = make_plots(results, options, plots_dir, plot_ids, stats, log);
  std::map<std::string, fs::path> trajectory_plots;  // trial id -> png
  fs::path frontier_plot;
  std::ostringstream plot_html;
  for (const json& p : plots) {
    const fs::path file = plots_dir / p.value("file", "");
    if (!fs::exists(file)) continue;
    if (p.value("kind", "") == "trajectory") {
      trajectory_plots[p.value("trial_id", "")] = file;
      continue;
    }
    if (p.value("kind", "") == "frontier") {
      frontier_plot = file;
      continue;
    }
    plot_html << figure(read_bytes(file), p.value("title", ""));
    ++stats.plots;
  }

  std::shared_ptr<const sensors::EmbreeDevice> device;
  if (options.pictures) device = sensors::make_embree_device();

  std::ostringstream h;
  const std::string suite = context.value("suite", results.dir().filename().string());
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>crawlbench "
       "report: "
    << core::escape_xml(suite) << "</title>\n<style>" << kStyle << "</style></head>\n<body>\n";
  h << "<h1>crawlbench report: " << core::escape_xml(suite) << "</h1>\n";

  // Run metadata.
  h << "<table class=\"meta\">\n";
  auto meta_row = [&](const char* label, const json& v) {
    if (v.is_null() || (v.is_string() && v.get<std::string>().empty())) return;
    h << "<tr><th class=\"l\">" << label << "</th><td>" << core::escape_xml(text_of(v))
      << "</td></tr>\n";
  };
  meta_row("results folder", json(fs::absolute(results.dir()).string()));
  meta_row("suite file", at(context, {"suite_file"}));
  meta_row("suite hash", at(context, {"suite_hash"}));
  meta_row("seed", at(context, {"seed"}));
  meta_row("started", at(context, {"started_at"}));
  meta_row("host", at(context, {"host"}));
  meta_row("crawlbench",
           json(text_of(at(context, {"version"})) + " (" + text_of(at(context, {"revision"})) +
                ", " + text_of(at(context, {"build_type"})) + ")"));
  meta_row("compiler", at(context, {"compiler"}));
  meta_row("jobs", at(context, {"jobs"}));
  meta_row("filter", at(context, {"selection", "filter"}));
  meta_row("shard", at(context, {"selection", "shard"}));
  meta_row("trials", json(results.records().size()));
  h << "</table>\n";
  for (const std::string& w : stats.warnings) {
    h << "<p class=\"warn\">" << core::escape_xml(w) << "</p>\n";
  }

  // A `crawlbench frontier` search: its answer first (src/study/README.md).
  const fs::path frontier_file = results.dir() / "frontier.json";
  if (fs::exists(frontier_file)) {
    const json frontier = batch::read_json_file(frontier_file);
    const json& across = at(frontier, {"across"});
    h << "<h2>Frontier</h2>\n<p>Where the success probability of scenario <b>"
      << core::escape_xml(frontier.value("scenario", "")) << "</b> crosses "
      << fmt(at(frontier, {"target"}), 2) << " as <code>"
      << core::escape_xml(text_of(at(frontier, {"parameter", "key"}))) << "</code> grows ("
      << frontier.value("trend", "") << "), with its "
      << static_cast<int>(std::lround(100 * frontier.value("confidence", 0.95)))
      << " % credible interval"
      << (frontier.value("complete", true) ? "" : "; the search was interrupted") << ".</p>\n";
    h << "<table><tr>";
    if (across.is_object()) {
      h << "<th class=\"l\">" << core::escape_xml(text_of(at(across, {"key"}))) << "</th>";
    }
    h << "<th>crossing</th><th>interval</th><th>width</th><th>trials</th><th>errors</th>"
         "<th class=\"l\">note</th></tr>\n";
    for (const json& line : frontier.value("lines", json::array())) {
      const json& e = at(line, {"estimate"});
      h << "<tr>";
      if (across.is_object())
        h << "<td class=\"l\">" << fmt(at(line, {"across_value"}), 4) << "</td>";
      h << "<td>" << fmt(at(e, {"median"}), 4) << "</td><td>[" << fmt(at(e, {"lower"}), 4) << ", "
        << fmt(at(e, {"upper"}), 4) << "]</td><td>" << fmt(at(e, {"width"}), 4) << "</td><td>"
        << text_of(at(line, {"trials"})) << "</td><td>" << text_of(at(line, {"errors"}))
        << "</td><td class=\"l\">"
        << (e.value("below_range", false) ? "may lie below the range " : "")
        << (e.value("above_range", false) ? "may lie above the range" : "") << "</td></tr>\n";
    }
    h << "</table>\n";
    if (!frontier_plot.empty()) h << figure(read_bytes(frontier_plot), "The search");
  }

  // Summary tables.
  h << "<h2>Summary</h2>\n";
  const json& overall = at(summary, {"overall"});
  const double confidence = at(summary, {"statistics", "confidence"}).is_number()
                                ? at(summary, {"statistics", "confidence"}).get<double>()
                                : 0.95;
  h << "<table>\n<tr><th class=\"l\">scenario</th><th>trials</th><th>successes</th>"
       "<th>success rate [Wilson "
    << static_cast<int>(std::lround(100 * confidence))
    << " %]</th><th>reliability demonstrated</th><th class=\"l\">outcomes</th>"
       "<th>collisions / trial</th><th>p95 max |pitch| (°)</th><th>p95 max |roll| (°)</th>"
       "<th>p95 max tilt (°)</th><th>mean time to goal (s)</th>"
       "<th>max energy injected (J)</th><th>non-physical trials</th>"
       "<th>map reads without data (mean %)</th></tr>\n";
  auto summary_row = [&](const std::string& name, const json& g) {
    const bool all_ok = g.value("successes", 0) == g.value("trials", -1);
    h << "<tr><td class=\"l\">" << core::escape_xml(name) << "</td><td>" << text_of(g["trials"])
      << "</td><td class=\"" << (all_ok ? "ok" : "bad") << "\">" << text_of(g["successes"])
      << "</td><td>" << rate_cell(g) << "</td><td>"
      << fmt(at(g, {"reliability", "demonstrated"}), 3) << "</td><td class=\"l\">"
      << outcomes_cell(g) << "</td><td>" << fmt(at(g, {"collision_rate"}), 2) << "</td><td>"
      << deg(at(g, {"tilt", "max_abs_pitch_rad", "p95"})) << "</td><td>"
      << deg(at(g, {"tilt", "max_abs_roll_rad", "p95"})) << "</td><td>"
      << deg(at(g, {"tilt", "max_tilt_rad", "p95"})) << "</td><td>"
      << fmt(at(g, {"time_to_goal_s", "mean"}), 1) << "</td><td>"
      << fmt(at(g, {"energy_injected_J", "max"}), 2) << "</td><td>"
      << text_of(at(g, {"trials_with_nonphysical_events"})) << "</td><td>"
      << fmt(at(g, {"map_missing_read_share", "mean"}), 1, 100.0) << "</td></tr>\n";
  };
  if (summary.contains("scenarios")) {
    for (const json& g : summary["scenarios"]) summary_row(g.value("scenario", "?"), g);
  }
  if (overall.is_object()) summary_row("all", overall);
  h << "</table>\n";
  if (!summary.contains("scenarios")) {
    h << "<p class=\"warn\">summary.json is missing: run crawlbench run to the end, or merge.</p>";
  }

  // Controller compute (src/batch/README.md, "Controller compute").
  if (at(overall, {"compute", "trials"}).is_number() &&
      at(overall, {"compute", "trials"}).get<double>() > 0) {
    h << "<h3>Controller compute</h3>\n<p>CPU time per control tick, µs: the median over "
         "trials of each trial's p50 and p99, and the largest p99; normalised to the reference "
         "machine by each trial's calibration. Real-time factor: wall (this run) and per CPU "
         "second on the reference machine.</p>\n<table>\n<tr><th class=\"l\">scenario</th>"
         "<th>tick p50</th><th>tick p99</th><th>largest p99</th><th>p50 normalised</th>"
         "<th>p99 normalised</th><th>real-time factor</th><th>normalised</th></tr>\n";
    auto compute_row = [&](const std::string& name, const json& g) {
      h << "<tr><td class=\"l\">" << core::escape_xml(name) << "</td><td>"
        << fmt(at(g, {"compute", "tick_cpu_us", "p50"}), 0) << "</td><td>"
        << fmt(at(g, {"compute", "tick_cpu_us", "p99"}), 0) << "</td><td>"
        << fmt(at(g, {"compute", "tick_cpu_us", "p99_max"}), 0) << "</td><td>"
        << fmt(at(g, {"compute", "tick_cpu_norm_us", "p50"}), 0) << "</td><td>"
        << fmt(at(g, {"compute", "tick_cpu_norm_us", "p99"}), 0) << "</td><td>"
        << fmt(at(g, {"real_time_factor"}), 1) << "</td><td>"
        << fmt(at(g, {"compute", "real_time_factor_norm"}), 1) << "</td></tr>\n";
    };
    if (summary.contains("scenarios")) {
      for (const json& g : summary["scenarios"]) compute_row(g.value("scenario", "?"), g);
    }
    compute_row("all", overall);
    h << "</table>\n";
  }

  // Parameter bins.
  if (overall.is_object() && overall.contains("parameters") && !overall["parameters"].empty()) {
    h << "<h3>By parameter (all scenarios)</h3>\n";
    for (const json& p : overall["parameters"]) {
      h << "<table><tr><th class=\"l\">" << core::escape_xml(p.value("parameter", ""))
        << "</th><th>trials</th><th>success rate [Wilson]</th><th>collisions / trial</th>"
           "<th>p95 max |pitch| (°)</th><th>p95 max |roll| (°)</th></tr>\n";
      for (const json& b : p.value("bins", json::array())) {
        h << "<tr><td class=\"l\">" << core::escape_xml(text_of(b["label"])) << "</td><td>"
          << text_of(b["trials"]) << "</td><td>" << rate_cell(b) << "</td><td>"
          << fmt(b["collision_rate"], 2) << "</td><td>" << deg(b["p95_max_abs_pitch_rad"])
          << "</td><td>" << deg(b["p95_max_abs_roll_rad"]) << "</td></tr>\n";
      }
      h << "</table>\n";
    }
  }

  // Fitted success curves, per scenario (analysis/aggregate.cpp).
  std::ostringstream fits;
  for (const json& g :
       at(summary, {"scenarios"}).is_array() ? summary["scenarios"] : json::array()) {
    for (const json& p : g.value("parameters", json::array())) {
      if (!p.contains("fit")) continue;
      const json& f = p["fit"];
      if (!f.contains("curve") || !f["curve"].is_array() || f["curve"].empty()) continue;
      fits << "<tr><td class=\"l\">" << core::escape_xml(g.value("scenario", ""))
           << "</td><td class=\"l\">" << core::escape_xml(p.value("parameter", "")) << "</td><td>"
           << text_of(f["trials"]) << "</td><td class=\"l\">" << f.value("trend", "") << "</td><td>"
           << fmt(at(f, {"p50", "median"}), 4) << " [" << fmt(at(f, {"p50", "lower"}), 4) << ", "
           << fmt(at(f, {"p50", "upper"}), 4) << "]</td><td>" << fmt(f["curve"].front()["mean"], 2)
           << " at " << fmt(f["curve"].front()["x"], 4) << "</td><td>"
           << fmt(f["curve"].back()["mean"], 2) << " at " << fmt(f["curve"].back()["x"], 4)
           << "</td></tr>\n";
    }
  }
  if (!fits.str().empty()) {
    h << "<h3>Fitted success curves (per scenario)</h3>\n<p>A logistic curve in each numeric "
         "parameter, with the 50 % point and its credible interval; a parameter that does not "
         "matter gives a flat curve with a wide interval.</p>\n<table><tr><th class=\"l\">"
         "scenario</th><th class=\"l\">parameter</th><th>trials</th><th class=\"l\">success "
         "as it grows</th><th>50 % at</th><th>P(success) at the smallest</th><th>at the largest"
         "</th></tr>\n"
      << fits.str() << "</table>\n";
  }

  h << "<h2>Plots</h2>\n";
  if (stats.plots == 0) {
    h << "<p class=\"warn\">No plots (see the warnings above).</p>\n";
  } else {
    h << plot_html.str();
  }

  // Pictures of the scenarios.
  h << "<h2>Scenarios</h2>\n";
  if (!options.pictures) h << "<p>Pictures were turned off (--no-pictures).</p>\n";
  for (const std::string& scenario : scenario_order) {
    const std::string& id = representative[scenario];
    h << "<h3>" << core::escape_xml(scenario) << " <small>(" << core::escape_xml(id)
      << ")</small></h3>\n";
    if (options.pictures) h << trial_pictures(results, id, options, device, false, stats, log);
    if (trajectory_plots.count(id)) {
      h << figure(read_bytes(trajectory_plots[id]),
                  id + ": z, pitch, roll and flipper angles (solid measured, dashed target), "
                       "background by controller mode");
      ++stats.plots;
    }
  }

  // Failures.
  h << "<h2>Failures (" << failures.size() << " of " << results.records().size()
    << " trials)</h2>\n";
  if (failures.empty()) h << "<p class=\"ok\">Every trial succeeded.</p>\n";
  if (!clusters.empty()) {
    h << "<h3>By mechanism</h3>\n<p>Failed trials with the same signature: how they ended, which "
         "way the robot tilted, what touched in the last second and which terrain feature it "
         "touched (an edge, a rubble piece), the controller's mode and the flippers more than "
         "15° short of their targets. One of each group is shown first below, the largest "
         "groups' with a replay video."
         "</p>\n<table><tr><th class=\"l\">mechanism</th><th>trials</th><th>share</th>"
         "<th class=\"l\">scenarios</th><th class=\"l\">look at</th></tr>\n";
    for (const analysis::FailureCluster& c : clusters) {
      std::set<std::string> scenarios;
      for (const json* m : c.members) scenarios.insert(m->value("scenario", ""));
      const std::string id = c.representative->value("trial_id", "");
      h << "<tr><td class=\"l\">" << core::escape_xml(c.description()) << "</td><td>"
        << c.members.size() << "</td><td>"
        << fmt(json(static_cast<double>(c.members.size()) / failures.size()), 2)
        << "</td><td class=\"l\">"
        << core::escape_xml(
               core::join(std::vector<std::string>(scenarios.begin(), scenarios.end()), ", "))
        << "</td><td class=\"l\"><a href=\"#failure-" << core::escape_xml(id) << "\">"
        << core::escape_xml(id) << "</a></td></tr>\n";
    }
    h << "</table>\n";
  }
  for (size_t i = 0; i < failures.size(); ++i) {
    const json& r = *failures[i];
    const std::string id = r.value("trial_id", "");
    if (i >= listed) {
      h << "<p>" << failures.size() - listed << " more failures are not shown (--max-failures "
        << options.max_failures << "); trials.csv lists them all.</p>\n";
      break;
    }
    h << "<div class=\"failure\" id=\"failure-" << core::escape_xml(id) << "\"><h3>"
      << core::escape_xml(id) << ": <span class=\"bad\">"
      << core::escape_xml(r.value("outcome", "")) << "</span></h3>\n";
    if (const auto signature = analysis::failure_signature(r)) {
      h << "<p><b>Mechanism:</b> " << core::escape_xml(signature->description()) << "</p>\n";
    }
    if (!r.value("message", "").empty())
      h << "<p>" << core::escape_xml(r.value("message", "")) << "</p>\n";
    h << metrics_table(r);
    if (!results.trajectory_file(id)) {
      h << "<p class=\"warn\">No trajectory recorded for this trial. Re-run it with "
           "<code>crawlbench run SUITE --trial '"
        << core::escape_xml(id)
        << "' --record all -o DIR</code> (or the whole suite with --record failures), then "
           "<code>crawlbench replay DIR --trial '"
        << core::escape_xml(id) << "' --video out.mp4</code>.</p>\n";
    } else {
      h << "<p>Replay: <code>crawlbench replay " << core::escape_xml(results.dir().string())
        << " --trial '" << core::escape_xml(id) << "' --video "
        << core::escape_xml(fs::path(batch::trajectory_file_name(id)).stem().string())
        << ".mp4</code></p>\n";
    }
    if (trajectory_plots.count(id)) {
      h << figure(read_bytes(trajectory_plots[id]),
                  id + ": z, pitch, roll and flipper angles, background by controller mode");
      ++stats.plots;
    }
    if (options.pictures) h << trial_pictures(results, id, options, device, true, stats, log);
    // The first failures listed are the groups' representatives, the largest group first.
    if (options.pictures && i < clusters.size() && static_cast<int>(i) < options.group_videos &&
        results.trajectory_file(id)) {
      h << replay_video(results, id,
                        "Replay of " + id + ", one of " +
                            std::to_string(clusters[i].members.size()) + ": " +
                            clusters[i].mechanism(),
                        plots_dir / "videos", device, stats, log);
    }
    h << "</div>\n";
  }
  h << "<p style=\"color:#888;font-size:12px;margin-top:40px\">Written by crawlbench report. "
       "Angles in degrees; rates with Wilson intervals at the suite's confidence.</p>\n";
  h << "</body></html>\n";

  core::write_file_atomically(stats.file, h.str());
  return stats;
}

}  // namespace crawlbench::report
