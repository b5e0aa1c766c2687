// Fuzz target `results`: the readers of a results folder's files (trials.jsonl, run.json,
// summary.json, gate baseline files) and what resume, merge, report and the gate do with them.
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "fuzz/fuzz_targets.hpp"
#include "harness/aggregate.hpp"
#include "harness/gate.hpp"
#include "harness/records.hpp"
#include "harness/run.hpp"
#include "harness/suite.hpp"

namespace crawlbench::fuzz {
namespace {

using nlohmann::json;

// A gate with every kind of rule, so that each reads the run's numbers.
harness::GateConfig every_rule() {
  harness::GateConfig config;
  harness::GateRule rule;
  rule.min_success_rate = 0.5;
  rule.min_success_lower_bound = 0.3;
  rule.max_p95_tilt_deg = 45.0;
  rule.max_collision_rate = 0.5;
  rule.max_errors = 1;
  config.rules.push_back(rule);
  return config;
}

// The gate on `run`, with itself as the baseline, and its three reports.
void gate_on(const harness::GateRun& run) {
  const harness::GateReport report = harness::evaluate_gate(every_rule(), run, &run);
  (void)harness::gate_text(report);
  (void)harness::gate_markdown(report);
  (void)harness::gate_json(report).dump(-1, ' ', false, json::error_handler_t::replace);
  (void)harness::baseline_json(run).dump(-1, ' ', false, json::error_handler_t::replace);
}

// trials.jsonl: read as resume, merge, report, history and the gate read it. `context` is the
// run.json beside it.
void as_records(const std::filesystem::path& file, const json& context) {
  size_t dropped = 0;
  std::vector<json> records = harness::read_records(file, &dropped);
  harness::check_run_context(context, "run.json");
  harness::sort_records(records, harness::scenario_order_of_context(context));
  for (const json& r : records) (void)harness::record_line(r);
  (void)harness::records_csv(records);
  const json summary = harness::summarize(records, {}, harness::StatisticsConfig{});
  (void)harness::summary_markdown(summary);
  gate_on(harness::gate_run_from_records(context, records));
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
    gate_on(harness::read_gate_run(file));
  } catch (const core::InputError& e) {  // not a summary or baseline, a field missing, ...
    note_refusal(e);
  }
}

}  // namespace crawlbench::fuzz
