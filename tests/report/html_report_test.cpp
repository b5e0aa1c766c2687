// report.html from records alone (src/report/html_report.cpp): the tables are written even
// when python3 is missing, the report says why it has no plots, and failures without a
// trajectory tell how to record one.
#include "report/html_report.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/aggregate.hpp"
#include "batch/records.hpp"

namespace crawlbench::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json record(const std::string& scenario, int index, const std::string& outcome) {
  return {{"trial_id", scenario + "#" + std::to_string(index)},
          {"suite", "s"},
          {"scenario", scenario},
          {"trial_index", index},
          {"outcome", outcome},
          {"message", outcome == "success" ? "" : "no progress <5 cm> in 10 s"},
          {"parameters", {{"physics.belt_friction", 0.7 + 0.1 * index}}},
          {"metrics",
           {{"sim_time_s", 12.5},
            {"max_abs_pitch_rad", 0.3},
            {"max_abs_roll_rad", 0.05},
            {"max_tilt_rad", 0.31},
            {"hull_collisions", 1}}}};
}

TEST(HtmlReport, WritesTablesAndSaysWhyPlotsAreMissing) {
  const fs::path dir =
      fs::temp_directory_path() / ("crawlbench_html_report_test_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::vector<json> records = {record("flat", 0, "success"), record("flat", 1, "stuck"),
                                     record("stairs", 0, "success")};
  std::ofstream jsonl(dir / "trials.jsonl");
  for (const json& r : records) jsonl << batch::record_line(r);
  jsonl.close();
  std::ofstream(dir / "summary.json")
      << analysis::summarize(records, {"flat", "stairs"}, {}).dump();
  std::ofstream(dir / "run.json") << json{{"suite", "s"}, {"seed", 3}, {"host", "h"}}.dump();

  ReportOptions options;
  options.python = "/nonexistent/python3";
  options.pictures = false;
  std::ostringstream log;
  const ResultsFolder results(dir);
  const ReportStats stats = write_report(results, options, log);
  EXPECT_EQ(stats.file, dir / "report.html");
  EXPECT_EQ(stats.failures, 1);
  EXPECT_EQ(stats.plots, 0);
  ASSERT_EQ(stats.warnings.size(), 1u);
  EXPECT_NE(log.str().find("/nonexistent/python3 not found"), std::string::npos) << log.str();

  std::ifstream in(stats.file);
  std::stringstream html;
  html << in.rdbuf();
  const std::string text = html.str();
  for (const char* needle :
       {"<!DOCTYPE html>", "crawlbench report: s", "/nonexistent/python3 not found",
        "<td class=\"l\">flat</td>", "<td class=\"l\">stairs</td>", "0.50 [", "Failures (1 of 3",
        "flat#1", "no progress &lt;5 cm&gt; in 10 s", "--record all", "physics.belt_friction",
        "</html>"}) {
    EXPECT_NE(text.find(needle), std::string::npos) << needle;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace crawlbench::report
