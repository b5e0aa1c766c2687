#include "study/run.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "analysis/aggregate.hpp"
#include "batch/compute.hpp"
#include "batch/inputs.hpp"
#include "batch/records.hpp"
#include "batch/run_context.hpp"
#include "batch/scheduler.hpp"
#include "batch/selection.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/text.hpp"
#include "core/version.hpp"
#include "study/progress.hpp"
#include "study/run_folder.hpp"

namespace crawlbench::study {

using analysis::summarize;
using analysis::summary_markdown;
using batch::Calibration;
using batch::count_trials;
using batch::debris_track_csv;
using batch::debris_track_file_name;
using batch::default_jobs;
using batch::expand_trials;
using batch::FinishedCallback;
using batch::FinishedTrial;
using batch::for_each_trial;
using batch::input_differences;
using batch::InputFile;
using batch::inputs_from_json;
using batch::inputs_json;
using batch::kReferenceCalibrationUs;
using batch::make_trial;
using batch::measure_calibration;
using batch::read_records;
using batch::read_run_context;
using batch::read_suite_file;
using batch::record_line;
using batch::records_csv;
using batch::RecordWriter;
using batch::run_trials;
using batch::RunnerFactory;
using batch::scenario_order_of_context;
using batch::SchedulerOptions;
using batch::sort_records;
using batch::statistics_of_context;
using batch::StatisticsConfig;
using batch::suite_inputs;
using batch::SuiteReadOptions;
using batch::SuiteSpec;
using batch::to_string;
using batch::trajectory_csv;
using batch::trajectory_file_name;
using batch::Trial;
using batch::trial_id;
using batch::TrialRef;
using batch::TrialRunner;
using batch::TrialSelection;
using batch::without_wall_time;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string host_name() {
  char buffer[256] = {};
  if (gethostname(buffer, sizeof buffer - 1) != 0) return "unknown";
  return buffer;
}

json build_context() {
  const core::BuildInfo& info = core::build_info();
  return {{"tool", "crawlbench"},          {"version", info.version},
          {"revision", info.git_revision}, {"build_type", info.build_type},
          {"compiler", info.compiler},     {"bullet_precision", info.bullet_precision}};
}

json run_context(const SuiteSpec& suite, const std::vector<InputFile>& inputs,
                 const RunOptions& options, int jobs) {
  json j = build_context();
  j["suite"] = suite.name;
  j["suite_file"] = suite.file.string();
  j["suite_hash"] = suite.hash;
  j["inputs"] = inputs_json(inputs);
  j["seed"] = suite.seed;
  json order = json::array();
  for (const auto& s : suite.scenarios) order.push_back(s.name);
  j["scenario_order"] = order;
  j["statistics"] = {{"confidence", suite.statistics.confidence},
                     {"reliability_confidence", suite.statistics.reliability_confidence},
                     {"bins", suite.statistics.bins}};
  j["started_at"] = core::utc_timestamp();
  j["host"] = host_name();
  j["command_line"] = options.command_line;
  j["selection"] = {{"filter", options.selection.filter},
                    {"trials", options.selection.trials ? json(*options.selection.trials) : json()},
                    {"trial", options.selection.trial_id},
                    {"shard", std::to_string(options.selection.shard_index) + "/" +
                                  std::to_string(options.selection.shard_count)}};
  j["jobs"] = jobs;
  j["isolate"] = options.isolate;
  // The machine at the start, on the main thread; each record has its trial's own calibration.
  const Calibration calibration = measure_calibration(25);
  j["calibration"] = {{"workload", "crawlbench calibration kernel v1 (src/batch/compute.cpp)"},
                      {"reference_us", kReferenceCalibrationUs},
                      {"cpu_us", calibration.cpu_us},
                      {"wall_us", calibration.wall_us}};
  for (const auto& [key, value] : options.extra_context.items()) j[key] = value;
  return j;
}

void write_text(const fs::path& file, const std::string& text) {
  core::write_file_atomically(file, text);
}

std::string expanded_suite_file(const SuiteSpec& suite) {
  const core::BuildInfo& info = core::build_info();
  std::ostringstream out;
  out << "# The suite exactly as run: includes merged, terrains inlined, distributions still in\n"
      << "# place (each trial's draws are in trials.jsonl under \"parameters\").\n"
      << "# crawlbench " << info.version << " (revision " << info.git_revision << ", "
      << info.build_type << "), suite hash " << suite.hash << "\n"
      << suite.expanded_yaml;
  return out.str();
}

// Streams: a suite of 10^9 trials lists in constant memory (and `| head` stops it early).
uint64_t print_list(const SuiteSpec& suite, const TrialSelection& selection, std::ostream& out) {
  out << count_trials(suite, selection) << " trials of suite '" << suite.name << "' (seed "
      << suite.seed << ", hash " << suite.hash << ")\n";
  return for_each_trial(suite, selection, [&](const TrialRef& ref) {
    std::string params;
    uint64_t seed = 0;
    try {
      const Trial t = make_trial(suite, ref);
      seed = t.seed;
      for (const auto& p : t.parameters) {
        params += "  " + p.key_path + "=" +
                  (p.value.IsScalar() ? p.value.Scalar() : std::string("<") + p.kind + ">");
      }
    } catch (const std::exception& e) {
      params = std::string("  (does not resolve: ") + e.what() + ")";
    }
    out << ref.id << "  seed=" << seed << params << "\n";
  });
}

}  // namespace

RecordMode record_mode_from_string(const std::string& text) {
  if (text == "none") return RecordMode::kNone;
  if (text == "failures") return RecordMode::kFailures;
  if (text == "all") return RecordMode::kAll;
  throw core::InputError("--record expects all, failures or none (got '" + text + "')");
}

std::string write_summaries(const fs::path& dir) {
  const json context = read_run_context(dir);
  const StatisticsConfig stats = statistics_of_context(context);
  std::vector<std::string> order = scenario_order_of_context(context);
  std::vector<json> records = read_records(dir / "trials.jsonl");
  sort_records(records, order);
  std::string lines;
  for (const json& r : records) lines += record_line(r);
  write_text(dir / "trials.jsonl", lines);
  write_text(dir / "trials.csv", records_csv(records));
  json summary = summarize(records, order, stats);
  summary["context"] = context;
  write_text(dir / "summary.json",
             summary.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
  std::ostringstream md;
  md << "# " << context.value("suite", "suite") << ": " << records.size() << " trials\n\n"
     << "crawlbench " << context.value("version", "?") << " (revision "
     << context.value("revision", "?") << "), suite hash " << context.value("suite_hash", "?")
     << ", seed " << context.value("seed", uint64_t{0}) << "\n\n"
     << summary_markdown(summary);
  write_text(dir / "summary.md", md.str());
  return summary_markdown(summary);
}

Progress::Style progress_style(ProgressMode mode) {
  switch (mode) {
    case ProgressMode::kBar:
      return Progress::Style::kBar;
    case ProgressMode::kLines:
      return Progress::Style::kLines;
    case ProgressMode::kQuiet:
      return Progress::Style::kQuiet;
    case ProgressMode::kAuto:
      break;
  }
  return isatty(STDERR_FILENO) ? Progress::Style::kBar : Progress::Style::kLines;
}

SchedulerOptions scheduler_options(const SuiteSpec& suite, const RunOptions& options, int jobs,
                                   const std::atomic<bool>* cancel) {
  SchedulerOptions scheduler;
  scheduler.jobs = jobs;
  scheduler.isolate = options.isolate;
  scheduler.wall_time_limit_s = options.wall_time_limit_s.value_or(suite.wall_time_limit_s);
  scheduler.record_trajectories = options.record != RecordMode::kNone;
  scheduler.cancel = cancel;
  return scheduler;
}

RunFolder open_run_folder(const fs::path& dir, const SuiteSpec& suite,
                          const std::vector<InputFile>& inputs, const RunOptions& options, int jobs,
                          const std::string& purpose, const json& identity, std::ostream& err) {
  RunFolder folder;
  folder.dir = dir;
  const fs::path records_file = dir / "trials.jsonl";
  // Locked before anything is read or written in it: a second run into the folder (or a resume
  // while the first still runs) is refused instead of interleaving records.
  fs::create_directories(dir);
  folder.lock = std::make_unique<core::FolderLock>(dir, purpose);
  std::error_code ec;
  const bool has_results = fs::exists(records_file, ec) || fs::exists(dir / "run.json", ec);
  if (has_results && !options.resume) {
    throw core::InputError(dir.string() + " already holds results; add --resume to continue " +
                           "that run, or choose another -o folder");
  }
  if (!has_results) {
    write_text(dir / "suite.yaml", expanded_suite_file(suite));
    write_text(dir / "run.json", run_context(suite, inputs, options, jobs)
                                         .dump(2, ' ', false, json::error_handler_t::replace) +
                                     "\n");
    if (options.record != RecordMode::kNone) fs::create_directories(dir / "trajectories");
    return folder;
  }
  const json previous = read_run_context(dir);
  const core::BuildInfo& info = core::build_info();
  if (previous.value("suite_hash", "") != suite.hash) {
    throw core::InputError("cannot resume in " + dir.string() + ": it holds a run of another " +
                           "suite (or the suite changed since): hash " +
                           previous.value("suite_hash", "?") + ", this suite " + suite.hash);
  }
  if (previous.value("version", "") != info.version ||
      previous.value("revision", "") != info.git_revision) {
    throw core::InputError("cannot resume in " + dir.string() + ": it was run by crawlbench " +
                           previous.value("version", "?") + " (" + previous.value("revision", "?") +
                           "), this is " + info.version + " (" + info.git_revision + ")");
  }
  const std::vector<std::string> changed = input_differences(inputs_from_json(previous), inputs);
  if (!changed.empty()) {
    throw core::InputError("cannot resume in " + dir.string() + ": the files the suite reads " +
                           "changed since that run (first: that run, second: now):\n  " +
                           core::join(changed, "\n  "));
  }
  // What the command searched must be what it searches now.
  for (const auto& [key, value] : identity.items()) {
    if (previous.contains(key) && previous[key] != value) {
      throw core::InputError("cannot resume in " + dir.string() + ": that run's " + key + " was " +
                             previous[key].dump() + ", this one's is " + value.dump());
    }
  }
  size_t dropped = 0;
  std::string lines;
  for (json& r : read_records(records_file, &dropped)) {
    if (!folder.done_ids.insert(r.value("trial_id", "")).second) continue;
    if (r.value("outcome", "") == "success") ++folder.done_successes;
    lines += record_line(r);
    folder.previous_records.push_back(std::move(r));
  }
  // Rewrite without a line cut short by the kill, so appending starts on a fresh line.
  core::write_file_atomically(records_file, lines);
  if (dropped) err << "resume: dropped " << dropped << " incomplete record(s)\n";
  if (options.record != RecordMode::kNone) fs::create_directories(dir / "trajectories");
  return folder;
}

TrialRecorder::TrialRecorder(const fs::path& dir, RecordMode mode, Progress& progress)
    : dir_(dir), mode_(mode), progress_(progress), writer_(dir / "trials.jsonl") {}

void TrialRecorder::operator()(FinishedTrial&& done) {
  const bool success = done.record.value("outcome", "") == "success";
  if ((mode_ == RecordMode::kAll || (mode_ == RecordMode::kFailures && !success)) &&
      !done.trajectory.empty()) {
    const std::string id = done.record.value("trial_id", "");
    write_text(dir_ / "trajectories" / trajectory_file_name(id), trajectory_csv(done.trajectory));
    const std::string debris = debris_track_csv(done.trajectory);
    if (!debris.empty()) write_text(dir_ / "trajectories" / debris_track_file_name(id), debris);
  }
  writer_.append(done.record);
  ++recorded_;
  progress_.finished(success);
}

fs::path default_output_dir(const std::string& suite_name) {
  return fs::path("results") / (suite_name + "-" + core::utc_timestamp("%Y%m%dT%H%M%SZ"));
}

RunReport run_suite(const RunOptions& options, const RunnerFactory& factory, std::ostream& out,
                    std::ostream& err, const std::atomic<bool>* cancel) {
  SuiteReadOptions read_options;
  read_options.terrain_dirs = options.terrain_dirs;
  const SuiteSpec suite = read_suite_file(options.suite_file, read_options);
  RunReport report;
  if (options.list) {
    report.trials_total = print_list(suite, options.selection, out);
    return report;
  }
  std::vector<TrialRef> refs = expand_trials(suite, options.selection);
  report.trials_total = refs.size();
  // Built before any file is written, so a suite the runner refuses leaves no half-made folder.
  std::unique_ptr<TrialRunner> runner = factory(suite);
  const std::vector<InputFile> inputs = suite_inputs(suite, *runner);
  const fs::path dir =
      options.output_dir.empty() ? default_output_dir(suite.name) : options.output_dir;
  report.output_dir = dir;
  const int jobs = options.jobs > 0 ? options.jobs : default_jobs();
  RunFolder folder =
      open_run_folder(dir, suite, inputs, options, jobs, "crawlbench run", json::object(), err);
  std::vector<TrialRef> todo;
  for (TrialRef& r : refs) {
    if (folder.done_ids.count(r.id)) {
      ++report.trials_skipped;
      continue;
    }
    todo.push_back(std::move(r));
  }
  if (report.trials_skipped) {
    err << "resume: " << report.trials_skipped << " of " << report.trials_total
        << " trials already recorded, running " << todo.size() << "\n";
  }
  Progress progress(err, progress_style(options.progress), report.trials_total,
                    report.trials_skipped, folder.done_successes);
  const SchedulerOptions scheduler = scheduler_options(suite, options, jobs, cancel);
  TrialRecorder recorder(dir, options.record, progress);
  const FinishedCallback on_finished = [&](FinishedTrial&& done) {
    recorder(std::move(done));
    ++report.trials_run;
  };
  try {
    if (options.executor) {
      options.executor(suite, todo, *runner, scheduler, dir, on_finished);
    } else {
      run_trials(suite, todo, *runner, scheduler, on_finished);
    }
  } catch (const core::FileError& e) {
    progress.close();
    // A full disk, say: every record in the file is whole, so the run can go on later.
    throw core::FileError(std::string(e.what()) + "\nthe run stopped; " +
                          std::to_string(report.trials_skipped + report.trials_run) + " of " +
                          std::to_string(report.trials_total) + " trials are recorded in " +
                          dir.string() + "; once the cause is fixed, run again with --resume");
  }
  progress.close();
  report.jobs = jobs;
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) == 0) {
    report.peak_resident_bytes = static_cast<size_t>(usage.ru_maxrss) * 1024;  // KiB on Linux
  }
  const std::string table = write_summaries(dir);
  out << table;
  const bool interrupted = cancel && cancel->load();
  if (interrupted) {
    err << "interrupted: " << report.trials_skipped + report.trials_run << " of "
        << report.trials_total << " trials recorded in " << dir.string()
        << "; run again with --resume to finish\n";
    report.exit_code = static_cast<int>(core::ExitCode::kInterrupted);
  } else {
    err << "results in " << dir.string();
    if (report.peak_resident_bytes > 0) {
      err << " (peak memory " << (report.peak_resident_bytes + (1 << 19)) / (1 << 20) << " MB with "
          << jobs << (jobs == 1 ? " worker)" : " workers)");
    }
    err << "\n";
  }
  return report;
}

size_t merge_results(const std::vector<fs::path>& inputs, const fs::path& output_dir,
                     std::ostream& out, std::ostream& err) {
  if (inputs.empty()) throw core::InputError("merge needs at least one results folder");
  json first;
  std::vector<json> merged;
  std::map<std::string, json> by_id;
  size_t duplicates = 0, conflicts = 0;
  json sources = json::array();
  for (const fs::path& dir : inputs) {
    const json context = read_run_context(dir);
    if (first.is_null()) {
      first = context;
    } else {
      for (const char* key : {"suite_hash", "version", "revision"}) {
        if (context.value(key, "") != first.value(key, "")) {
          throw core::InputError(
              "cannot merge " + dir.string() + " with " + inputs[0].string() + ": different " +
              (std::string(key) == "suite_hash" ? "suites" : "tool versions") + " (" + key + " " +
              context.value(key, "?") + " vs " + first.value(key, "?") + ")");
        }
      }
    }
    const std::vector<std::string> changed =
        input_differences(inputs_from_json(first), inputs_from_json(context));
    if (!changed.empty()) {
      throw core::InputError("cannot merge " + dir.string() + " with " + inputs[0].string() +
                             ": the files the suite reads differ (first: " + inputs[0].string() +
                             ", second: " + dir.string() + "):\n  " + core::join(changed, "\n  "));
    }
    sources.push_back(
        {{"dir", dir.string()},
         {"shard", context.contains("selection") ? context["selection"].value("shard", "") : ""},
         {"host", context.value("host", "")}});
    size_t dropped = 0;
    for (json& r : read_records(dir / "trials.jsonl", &dropped)) {
      const std::string id = r.value("trial_id", "");
      auto [it, inserted] = by_id.emplace(id, r);
      if (!inserted) {
        ++duplicates;
        if (without_wall_time(it->second) != without_wall_time(r)) ++conflicts;
      }
    }
    if (dropped)
      err << "merge: " << dir.string() << ": dropped " << dropped << " incomplete record\n";
  }
  fs::create_directories(output_dir);
  const core::FolderLock folder_lock(output_dir, "crawlbench merge");
  if (fs::exists(output_dir / "trials.jsonl") &&
      std::find(inputs.begin(), inputs.end(), output_dir) == inputs.end()) {
    throw core::InputError(output_dir.string() + " already holds results; merge into a new folder");
  }
  std::string lines;
  for (const auto& [id, r] : by_id) lines += record_line(r);
  core::write_file_atomically(output_dir / "trials.jsonl", lines);
  json context = first;
  context["merged_from"] = sources;
  context["merged_at"] = core::utc_timestamp();
  core::write_file_atomically(output_dir / "run.json",
                              context.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
  const fs::path suite_copy = inputs[0] / "suite.yaml";
  if (fs::exists(suite_copy) && !fs::equivalent(inputs[0], output_dir)) {
    fs::copy_file(suite_copy, output_dir / "suite.yaml", fs::copy_options::overwrite_existing);
  }
  for (const fs::path& dir : inputs) {
    const fs::path trajectories = dir / "trajectories";
    if (!fs::is_directory(trajectories)) continue;
    fs::create_directories(output_dir / "trajectories");
    for (const auto& entry : fs::directory_iterator(trajectories)) {
      const fs::path target = output_dir / "trajectories" / entry.path().filename();
      if (!fs::exists(target)) fs::copy_file(entry.path(), target);
    }
  }
  if (duplicates) {
    err << "merge: dropped " << duplicates << " duplicate trial(s)";
    if (conflicts) err << ", " << conflicts << " of them with different results (kept the first)";
    err << "\n";
  }
  out << write_summaries(output_dir);
  return by_id.size();
}

}  // namespace crawlbench::study
