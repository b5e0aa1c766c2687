#pragma once
/// Aggregation of trial records per scenario and overall: success rate with its Wilson
/// interval, demonstrated reliability, collision rate, tilt percentiles and every metric by
/// bins of each randomised or swept parameter. Works on records (trials.jsonl), so a run and
/// a merge of shards summarise the same way.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "batch/suite.hpp"

namespace crawlbench::analysis {

/// summary.json: {"context": ..., "overall": {...}, "scenarios": [{...}, ...]}.
nlohmann::json summarize(const std::vector<nlohmann::json>& records,
                         const std::vector<std::string>& scenario_order,
                         const batch::StatisticsConfig& statistics);

/// summary.md: a per-scenario table, then the parameter bins. Angles in degrees.
std::string summary_markdown(const nlohmann::json& summary);

}  // namespace crawlbench::analysis
