#include "app/report_command.hpp"

#include <iostream>
#include <memory>

#include "report/html_report.hpp"

namespace crawlbench::app {

void add_report_command(CLI::App& app, CommandResult& result) {
  CLI::App* command = app.add_subcommand(
      "report",
      "Write a self-contained report.html of a results folder: run metadata, summary tables, "
      "plots (matplotlib via /usr/bin/python3), pictures of every scenario and the failures "
      "with their trajectories (recorded with crawlbench run --record)");
  auto dir = std::make_shared<std::string>();
  auto options = std::make_shared<report::ReportOptions>();
  auto output = std::make_shared<std::string>();
  auto no_pictures = std::make_shared<bool>(false);
  command->add_option("results", *dir, "Results folder of crawlbench run (or merge)")
      ->required()
      ->check(CLI::ExistingDirectory);
  command->add_option("-o,--output", *output, "Report file (default RESULTS/report.html)");
  command
      ->add_option("--max-failures", options->max_failures,
                   "Failures shown in detail with plots and pictures (default 20)")
      ->check(CLI::Range(0, 100000));
  command
      ->add_option("--picture-size", options->picture_width,
                   "Width of the perspective pictures in pixels (height 9/16 of it)")
      ->check(CLI::Range(64, 3840));
  command->add_flag("--no-pictures", *no_pictures,
                    "Leave out the Embree and top-down pictures (and the videos)");
  command
      ->add_option("--videos", options->group_videos,
                   "Failure groups, the largest first, whose representative gets a short replay "
                   "video in the report when its trajectory was recorded (default 3; needs "
                   "ffmpeg)")
      ->check(CLI::Range(0, 1000));
  command->callback([=, &result]() {
    report::ReportOptions o = *options;
    o.output = *output;
    o.pictures = !*no_pictures;
    o.picture_height = std::max(16, o.picture_width * 9 / 16);
    const report::ResultsFolder results(*dir);
    const report::ReportStats stats = report::write_report(results, o, std::cerr);
    std::cout << "wrote " << stats.file.string() << ": " << results.records().size() << " trials, "
              << stats.failures << " failures (" << stats.failures_listed << " in detail), "
              << stats.plots << " plots, " << stats.pictures << " pictures";
    if (stats.videos) std::cout << ", " << stats.videos << " videos";
    if (!stats.warnings.empty()) std::cout << ", " << stats.warnings.size() << " warnings";
    std::cout << "\n";
    result.exit_code = core::ExitCode::kOk;
  });
}

}  // namespace crawlbench::app
