#include "app/bench_command.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "batch/compute.hpp"
#include "core/error.hpp"
#include "core/text.hpp"
#include "core/version.hpp"

extern char** environ;

namespace crawlbench::app {

namespace {

struct BenchOptions {
  std::vector<std::string> programs;  // names; empty = all
  std::string filter;                 // --benchmark_filter regex; empty = all
  double min_time_s = 0.0;            // 0 = the program's own default
  int repetitions = 0;                // 0 = the program's own default
  bool list = false;
  std::string manifest;
  std::string output;   // combined JSON
  std::string compare;  // a baseline written by --out
};

// Runs one program with stdout/stderr inherited, so its console table and progress show live.
int run_program(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawn_error = posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ);
  if (spawn_error != 0) {
    throw core::FileError("cannot start " + argv[0] + ": " + std::strerror(spawn_error));
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error("waitpid failed for " + argv[0]);
  }
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WEXITSTATUS(status);
}

std::string format_number(double value) {
  std::ostringstream out;
  if (value != 0.0 && (std::abs(value) >= 1e6 || std::abs(value) < 1e-3)) {
    out << std::setprecision(3) << std::scientific << value;
  } else {
    out << std::setprecision(4) << value;
  }
  return out.str();
}

// Google Benchmark's JSON: every key of a run that is not one of its own is a user counter.
bool is_counter_key(const std::string& key) {
  static const std::vector<std::string> kOwn = {"name",
                                                "family_index",
                                                "per_family_instance_index",
                                                "run_name",
                                                "run_type",
                                                "repetitions",
                                                "repetition_index",
                                                "threads",
                                                "iterations",
                                                "real_time",
                                                "cpu_time",
                                                "time_unit",
                                                "aggregate_name",
                                                "aggregate_unit",
                                                "label",
                                                "error_occurred",
                                                "error_message"};
  return std::find(kOwn.begin(), kOwn.end(), key) == kOwn.end();
}

void print_table(const nlohmann::json& combined, std::ostream& out) {
  out << "\n"
      << std::left << std::setw(23) << "program" << std::setw(44) << "benchmark" << std::right
      << std::setw(12) << "real" << std::setw(12) << "cpu"
      << "  counters\n";
  for (const nlohmann::json& program : combined["programs"]) {
    for (const nlohmann::json& run : program["benchmarks"]) {
      if (run.value("run_type", "iteration") == "aggregate" &&
          run.value("aggregate_name", "") != "mean") {
        continue;
      }
      const std::string unit = run.value("time_unit", "ns");
      out << std::left << std::setw(23) << program["name"].get<std::string>() << std::setw(44)
          << run.value("name", "?") << std::right << std::setw(9)
          << format_number(run.value("real_time", 0.0)) << " " << std::setw(2) << unit
          << std::setw(9) << format_number(run.value("cpu_time", 0.0)) << " " << std::setw(2)
          << unit << " ";
      if (run.value("error_occurred", false)) out << " ERROR: " << run.value("error_message", "");
      for (const auto& [key, value] : run.items()) {
        if (is_counter_key(key) && value.is_number()) {
          out << " " << key << "=" << format_number(value.get<double>());
        }
      }
      out << "\n";
    }
  }
}

/// The time a comparison uses of one run: its CPU time in ns (aggregates: the median).
std::map<std::string, double> cpu_times_ns(const nlohmann::json& combined) {
  static const std::map<std::string, double> kToNs = {
      {"ns", 1.0}, {"us", 1e3}, {"ms", 1e6}, {"s", 1e9}};
  std::map<std::string, double> times;
  if (!combined.contains("programs") || !combined["programs"].is_array()) return times;
  for (const nlohmann::json& program : combined["programs"]) {
    if (!program.is_object() || !program.contains("benchmarks")) continue;
    for (const nlohmann::json& run : program["benchmarks"]) {
      if (!run.is_object() || run.value("error_occurred", false)) continue;
      const bool aggregate = run.value("run_type", "iteration") == "aggregate";
      if (aggregate && run.value("aggregate_name", "") != "median") continue;
      const auto unit = kToNs.find(run.value("time_unit", "ns"));
      const nlohmann::json cpu = run.value("cpu_time", nlohmann::json());
      if (unit == kToNs.end() || !cpu.is_number() || !(cpu.get<double>() > 0)) continue;
      std::string name = run.value("run_name", run.value("name", ""));
      times[program.value("name", "?") + " " + name] = cpu.get<double>() * unit->second;
    }
  }
  return times;
}

/// --compare: every benchmark of both runs, its CPU time now and in the baseline, the raw
/// ratio and the ratio normalised by each run's calibration (batch/compute.hpp). Information
/// only: machines differ, so nothing here fails.
void print_comparison(const nlohmann::json& now, const nlohmann::json& baseline,
                      const std::string& baseline_file, std::ostream& out) {
  const auto calibration = [](const nlohmann::json& j) {
    const nlohmann::json c = j.value("calibration", nlohmann::json());
    return c.is_object() && c.value("cpu_us", 0.0) > 0 ? c.value("cpu_us", 0.0) : 0.0;
  };
  const double cal_now = calibration(now), cal_base = calibration(baseline);
  const std::map<std::string, double> a = cpu_times_ns(now), b = cpu_times_ns(baseline);
  out << "\ncompared with " << baseline_file << " (revision " << baseline.value("revision", "?")
      << ", host " << baseline.value("host", "?") << "): CPU time per iteration, ratio now / "
      << "baseline";
  if (cal_now > 0 && cal_base > 0) {
    out << "; normalised by the calibration (now " << format_number(cal_now) << " us, baseline "
        << format_number(cal_base) << " us)";
  }
  out << "\n"
      << std::left << std::setw(60) << "benchmark" << std::right << std::setw(15) << "baseline"
      << std::setw(15) << "now" << std::setw(9) << "ratio" << std::setw(12) << "normalised"
      << "\n";
  double log_sum = 0.0, log_sum_norm = 0.0;
  size_t n = 0;
  for (const auto& [name, t] : a) {
    const auto it = b.find(name);
    if (it == b.end()) continue;
    const double ratio = t / it->second;
    const double normalised = cal_now > 0 && cal_base > 0 ? ratio * cal_base / cal_now : ratio;
    log_sum += std::log(ratio);
    log_sum_norm += std::log(normalised);
    ++n;
    out << std::left << std::setw(60) << name << std::right << std::setw(12)
        << format_number(it->second) << " ns" << std::setw(12) << format_number(t) << " ns"
        << std::setw(9) << format_number(ratio) << std::setw(12) << format_number(normalised)
        << "\n";
  }
  if (n == 0) {
    out << "(no benchmark in both runs)\n";
    return;
  }
  out << std::left << std::setw(60) << "geometric mean" << std::right << std::setw(15) << ""
      << std::setw(15) << "" << std::setw(9) << format_number(std::exp(log_sum / double(n)))
      << std::setw(12) << format_number(std::exp(log_sum_norm / double(n))) << "\n";
  size_t only_now = 0, only_base = 0;
  for (const auto& [name, t] : a) only_now += b.count(name) ? 0 : 1;
  for (const auto& [name, t] : b) only_base += a.count(name) ? 0 : 1;
  if (only_now || only_base) {
    out << "(" << only_now << " benchmark(s) only now, " << only_base << " only in the baseline)\n";
  }
}

void run_bench(const BenchOptions& options, CommandResult& result) {
  const std::filesystem::path manifest = options.manifest.empty()
                                             ? default_benchmark_manifest()
                                             : std::filesystem::path(options.manifest);
  std::vector<BenchmarkProgram> programs = read_benchmark_manifest(manifest);
  if (!options.programs.empty()) {
    std::vector<std::string> known;
    for (const BenchmarkProgram& p : programs) known.push_back(p.name);
    std::vector<BenchmarkProgram> chosen;
    for (const std::string& name : options.programs) {
      auto it = std::find_if(programs.begin(), programs.end(),
                             [&](const BenchmarkProgram& p) { return p.name == name; });
      if (it == programs.end()) {
        std::string message = "no benchmark program '" + name + "'";
        if (auto close = core::closest_match(name, known))
          message += " (did you mean " + *close + "?)";
        throw core::InputError(message + "; the programs are " + core::join(known, ", "));
      }
      chosen.push_back(*it);
    }
    programs = chosen;
  }
  for (const BenchmarkProgram& p : programs) {
    if (access(p.executable.c_str(), X_OK) != 0) {
      throw core::FileError(p.executable.string() + ": benchmark program '" + p.name +
                            "' is not built; build it with 'cmake --build build --target "
                            "crawlbench_bench_all'");
    }
  }

  if (options.list) {
    for (const BenchmarkProgram& p : programs) {
      std::cout << p.name << " (" << p.executable.string() << ")\n" << std::flush;
      std::vector<std::string> argv = {p.executable.string(), "--benchmark_list_tests=true"};
      if (!options.filter.empty()) argv.push_back("--benchmark_filter=" + options.filter);
      if (run_program(argv) != 0) result.exit_code = core::ExitCode::kInternalError;
    }
    return;
  }

  const core::BuildInfo& info = core::build_info();
  nlohmann::json combined = {{"crawlbench_version", info.version},
                             {"revision", info.git_revision},
                             {"build_type", info.build_type},
                             {"compiler", info.compiler},
                             {"programs", nlohmann::json::array()}};
  char host[256] = {};
  gethostname(host, sizeof(host) - 1);
  combined["host"] = host;

  nlohmann::json baseline;
  if (!options.compare.empty()) {
    std::ifstream in(options.compare);
    if (!in) throw core::FileError(options.compare + ": cannot read the benchmark baseline");
    try {
      baseline = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      throw core::FileError(options.compare +
                            ": not a benchmark baseline (crawlbench bench "
                            "--out writes one): " +
                            e.what());
    }
    if (!baseline.is_object() || !baseline.contains("programs")) {
      throw core::FileError(options.compare +
                            ": not a benchmark baseline (no \"programs\"; "
                            "crawlbench bench --out writes one)");
    }
  }
  // The machine's speed around the programs, so that a comparison across machines can be
  // normalised (src/batch/README.md, "Controller compute").
  const batch::Calibration before = batch::measure_calibration(101);

  const std::filesystem::path scratch =
      std::filesystem::temp_directory_path() / ("crawlbench-bench-" + std::to_string(getpid()));
  std::filesystem::create_directories(scratch);
  std::vector<std::string> failed;
  for (const BenchmarkProgram& p : programs) {
    const std::filesystem::path json_path = scratch / (p.name + ".json");
    std::vector<std::string> argv = {p.executable.string(), "--benchmark_out=" + json_path.string(),
                                     "--benchmark_out_format=json"};
    if (!options.filter.empty()) argv.push_back("--benchmark_filter=" + options.filter);
    if (options.min_time_s > 0) {
      argv.push_back("--benchmark_min_time=" + format_number(options.min_time_s));
    }
    if (options.repetitions > 0) {
      argv.push_back("--benchmark_repetitions=" + std::to_string(options.repetitions));
      argv.push_back("--benchmark_report_aggregates_only=true");
    }
    std::cout << "== " << p.name << "\n" << std::flush;
    const int status = run_program(argv);
    nlohmann::json entry = {{"name", p.name}, {"exit_status", status}};
    std::ifstream in(json_path);
    if (in) {
      try {
        const nlohmann::json report = nlohmann::json::parse(in);
        entry["context"] = report.value("context", nlohmann::json::object());
        entry["benchmarks"] = report.value("benchmarks", nlohmann::json::array());
      } catch (const nlohmann::json::exception& e) {
        entry["benchmarks"] = nlohmann::json::array();
        entry["error"] = std::string("unreadable JSON output: ") + e.what();
      }
    } else {
      entry["benchmarks"] = nlohmann::json::array();
    }
    if (status != 0) failed.push_back(p.name + " (exit status " + std::to_string(status) + ")");
    combined["programs"].push_back(entry);
  }
  std::filesystem::remove_all(scratch);
  const batch::Calibration after = batch::measure_calibration(101);
  combined["calibration"] = {{"cpu_us", 0.5 * (before.cpu_us + after.cpu_us)},
                             {"before_cpu_us", before.cpu_us},
                             {"after_cpu_us", after.cpu_us},
                             {"reference_us", batch::kReferenceCalibrationUs}};

  print_table(combined, std::cout);
  if (!options.compare.empty()) print_comparison(combined, baseline, options.compare, std::cout);
  if (!options.output.empty()) {
    std::ofstream out(options.output);
    if (!out) throw core::FileError(options.output + ": cannot write the benchmark results");
    out << combined.dump(2) << "\n";
    std::cerr << "wrote " << options.output << "\n";
  }
  if (!failed.empty()) {
    std::cerr << "crawlbench bench: failed: " << core::join(failed, ", ") << "\n";
    result.exit_code = core::ExitCode::kInternalError;
  } else {
    result.exit_code = core::ExitCode::kOk;
  }
}

}  // namespace

std::vector<BenchmarkProgram> read_benchmark_manifest(const std::filesystem::path& manifest) {
  std::ifstream in(manifest);
  if (!in) {
    throw core::FileError(manifest.string() +
                          ": no benchmark manifest; this build has no benchmark programs "
                          "(configure with -DCRAWLBENCH_BUILD_BENCHMARKS=ON) or was moved; "
                          "give the manifest with --manifest");
  }
  std::vector<BenchmarkProgram> programs;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const size_t tab = line.find('\t');
    if (tab == std::string::npos || tab == 0 || tab + 1 == line.size()) {
      throw core::FileError(manifest.string() + ":" + std::to_string(line_number) +
                            ": expected 'name<TAB>path', found '" + line + "'");
    }
    programs.push_back({line.substr(0, tab), line.substr(tab + 1)});
  }
  if (programs.empty()) throw core::FileError(manifest.string() + ": lists no benchmark program");
  return programs;
}

std::filesystem::path default_benchmark_manifest() { return CRAWLBENCH_BENCHMARK_MANIFEST; }

void add_bench_command(CLI::App& app, CommandResult& result) {
  CLI::App* command = app.add_subcommand(
      "bench",
      "Run the benchmark programs of this build (Google Benchmark, tests/bench/) and print one "
      "table of their times, rates and ratios. Speed targets live here, never in unit tests: "
      "compare numbers measured in the same run, the machine may be shared.");
  auto options = std::make_shared<BenchOptions>();
  command->add_option("programs", options->programs,
                      "Benchmark programs to run (default: all; --list shows them)");
  command->add_option("--filter", options->filter,
                      "Only benchmarks whose name matches this regular expression");
  command
      ->add_option("--min-time", options->min_time_s,
                   "Minimum time per benchmark in seconds (default: each program's own)")
      ->check(CLI::Range(0.0, 3600.0));
  command
      ->add_option("--repetitions", options->repetitions,
                   "Repeat each benchmark N times and report mean, median, stddev")
      ->check(CLI::Range(0, 1000));
  command->add_flag("--list", options->list, "List the programs and their benchmarks, run none");
  command->add_option("--out", options->output,
                      "Also write every result, with the machine context, to this JSON file");
  command->add_option("--compare", options->compare,
                      "Also compare with a baseline written by --out: CPU time ratios, raw and "
                      "normalised by the calibration both runs measured (information only)");
  command->add_option("--manifest", options->manifest,
                      "The benchmark manifest (default: the one of the build tree of this "
                      "binary)");
  command->callback([options, &result] { run_bench(*options, result); });
}

}  // namespace crawlbench::app
