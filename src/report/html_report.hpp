#pragma once
/// `crawlbench report`: one self-contained report.html for a results folder — run metadata,
/// summary tables, the plots of scripts/plots/crawlbench_plots.py, pictures of every scenario
/// and the list of failures with their trajectories and pictures. Styles are inline and every
/// image is a base64 data URI, so the file opens in a browser without a server.

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "report/recorded_trial.hpp"

namespace crawlbench::report {

struct ReportOptions {
  std::filesystem::path output;     ///< report file; empty = RESULTS_DIR/report.html
  std::filesystem::path plots_dir;  ///< where the plots go; empty = RESULTS_DIR/plots
  std::filesystem::path python = "/usr/bin/python3";
  std::filesystem::path plot_script;  ///< empty = find_plot_script()
  int max_failures = 20;              ///< failures listed in detail, >= 0 (the rest counted)
  bool pictures = true;               ///< Embree and top-down pictures
  int picture_width = 640;            ///< px of perspective pictures, in [16, 3840]
  int picture_height = 360;           ///< px, in [16, 2160]
  /// Failure groups (the largest first) whose representative gets a short replay video in the
  /// report (when its trajectory was recorded), >= 0. Needs ffmpeg; without it, a warning.
  int group_videos = 3;
};

/// What went into the report.
struct ReportStats {
  int plots = 0;                      ///< plot images embedded
  int pictures = 0;                   ///< picture images embedded
  int videos = 0;                     ///< replay videos embedded
  int failures = 0;                   ///< trials that did not succeed
  int failures_listed = 0;            ///< of those, shown in detail
  std::vector<std::string> warnings;  ///< what is missing and why (also in the report)
  std::filesystem::path file;         ///< the report written
};

/// The plotting script: $CRAWLBENCH_PLOT_SCRIPT if set, else the installed copy
/// (<prefix>/share/crawlbench/scripts/plots/ next to the executable), else the source tree's.
/// Empty if none exists.
std::filesystem::path find_plot_script();

/// Writes the report. Warnings (python or matplotlib missing, a trial whose pictures failed)
/// go to `log` and into the report; the tables are written whatever happens to the plots.
/// Throws core::FileError if the report cannot be written.
ReportStats write_report(const ResultsFolder& results, const ReportOptions& options,
                         std::ostream& log);

}  // namespace crawlbench::report
