// Fuzz target `results`: the readers of a results folder's files (trials.jsonl, run.json,
// summary.json, gate baseline files) and what resume, merge, report and the gate do with them.
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/aggregate.hpp"
#include "analysis/gate.hpp"
#include "batch/records.hpp"
#include "batch/run_context.hpp"
#include "batch/suite.hpp"
#include "core/error.hpp"
#include "fuzz/fuzz_targets.hpp"

namespace crawlbench::fuzz {
namespace {

using nlohmann::json;

// A gate with every kind of rule, so that each reads the run's numbers.
batch::GateConfig every_rule() {
  batch::GateConfig config;
  batch::GateRule rule;
  rule.min_success_rate = 0.5;
  rule.min_success_lower_bound = 0.3;
  rule.max_p95_tilt_deg = 45.0;
  rule.max_collision_rate = 0.5;
  rule.max_errors = 1;
  config.rules.push_back(rule);
  return config;
}

// The gate on `run`, with itself as the baseline, and its three reports.
void gate_on(const analysis::GateRun& run) {
  const analysis::GateReport report = analysis::evaluate_gate(every_rule(), run, &run);
  (void)analysis::gate_text(report);
  (void)analysis::gate_markdown(report);
  (void)analysis::gate_json(report).dump(-1, ' ', false, json::error_handler_t::replace);
  (void)analysis::baseline_json(run).dump(-1, ' ', false, json::error_handler_t::replace);
}

// trials.jsonl: read as resume, merge, report, history and the gate read it. `context` is the
// run.json beside it.
void as_records(const std::filesystem::path& file, const json& context) {
  size_t dropped = 0;
  std::vector<json> records = batch::read_records(file, &dropped);
  batch::check_run_context(context, "run.json");
  batch::sort_records(records, batch::scenario_order_of_context(context));
  for (const json& r : records) (void)batch::record_line(r);
  (void)batch::records_csv(records);
  const json summary = analysis::summarize(records, {}, batch::StatisticsConfig{});
  (void)analysis::summary_markdown(summary);
  gate_on(analysis::gate_run_from_records(context, records));
}

}  // namespace

// Input: the text of one results file. It is read as trials.jsonl (with an empty run.json, and
// with the text itself as run.json when it is one JSON object), and as the gate reads a
// summary.json or a baseline file.
void results_body(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::filesystem::path file = write_scratch_file("results.json", text);
  try {
    as_records(file, json::object());
  } catch (const core::InputError& e) {  // FileError: a bad line, a record of the wrong shape
    note_refusal(e);
  }
  const json whole = json::parse(text, nullptr, false);
  if (whole.is_object()) {
    try {
      as_records(file, whole);
    } catch (const core::InputError& e) {
      note_refusal(e);
    }
  }
  try {
    gate_on(analysis::read_gate_run(file));
  } catch (const core::InputError& e) {  // not a summary or baseline, a field missing, ...
    note_refusal(e);
  }
}

}  // namespace crawlbench::fuzz
