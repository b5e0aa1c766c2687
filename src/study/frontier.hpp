#pragma once
/// `crawlbench frontier` as a library function: an adaptive, seeded search for the value of a
/// scenario's parameter at which the success probability crosses a target, with its credible
/// interval (analysis/success_curve.hpp), run into a results folder like `crawlbench run`:
/// trials.jsonl as trials finish, run.json, summaries, --resume. With a second parameter the
/// search runs once per slice of it, which traces the target's contour over the two.
/// Method, output files and their fields: src/study/README.md, "Frontier searches".

#include <atomic>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "analysis/success_curve.hpp"
#include "batch/trial.hpp"
#include "study/run.hpp"

namespace crawlbench::study {

/// A parameter of the search: a number of the scenario's trial document, by key path, and the
/// range searched (absent: the bounds of the scenario's uniform, int, grid or clipped normal
/// at that key).
struct SearchParameter {
  std::string key;
  std::optional<double> lower;
  std::optional<double> upper;
};

/// "terrain.height_m" or "terrain.height_m=0.05:0.4"; throws core::InputError.
SearchParameter parse_search_parameter(const std::string& text);

struct FrontierOptions {
  /// The folder, -j, --isolate, --record, --resume, progress, wall limit (selection and list
  /// are not used).
  RunOptions run;
  std::string scenario;
  SearchParameter searched;
  std::optional<SearchParameter> across;  ///< a second parameter: one search per slice
  size_t slices = 6;                      ///< of `across`, evenly over its range, >= 2
  /// With `across`: the slices' intervals together hold the whole contour with the confidence
  /// (each at 1 - (1 - C) / slices, Bonferroni); false: each alone at C.
  bool simultaneous_band = true;
  double target = 0.9;               ///< success probability, in (0, 1)
  std::optional<double> confidence;  ///< in (0, 1); absent = the suite's statistics
  analysis::Trend trend = analysis::Trend::kFalling;
  size_t budget = 120;  ///< trials per search (per slice with `across`), >= 1
  size_t batch = 8;     ///< trials placed at once, run in parallel, >= 1
  /// A search stops early once its interval is at most this wide (in the parameter's unit).
  std::optional<double> width;
};

/// One search's result: for one slice value of `across` (or the only one).
struct FrontierLine {
  std::optional<double> across_value;
  analysis::ThresholdEstimate estimate;
  size_t trials = 0;  ///< run or reused, errors included
  size_t errors = 0;  ///< trials with outcome error: not evidence about the controller
};

struct FrontierReport {
  int exit_code = 0;  ///< core::ExitCode: kOk, or kInterrupted
  std::filesystem::path output_dir;
  std::vector<FrontierLine> lines;
  size_t trials_run = 0;     ///< in this invocation
  size_t trials_reused = 0;  ///< recorded before (--resume)
};

FrontierReport run_frontier(const FrontierOptions& options, const batch::RunnerFactory& factory,
                            std::ostream& out, std::ostream& err,
                            const std::atomic<bool>* cancel = nullptr);

}  // namespace crawlbench::study
