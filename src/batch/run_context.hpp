#pragma once
/// A run's context, run.json: the suite, its inputs, the build, the selection and the machine
/// (written by study/run.cpp). Read here, below every reader: the gate, the history, merge and
/// the report check it the same way.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "batch/suite.hpp"

namespace crawlbench::batch {

/// The statistics block of a run.json (the suite's `statistics:`), defaults where absent.
/// Throws core::FileError for a run.json that is not an object, or a block of the wrong shape
/// or out of StatisticsConfig's ranges (a damaged or hand-edited file, not a crash).
StatisticsConfig statistics_of_context(const nlohmann::json& context);
/// run.json's scenario order (empty where absent); core::FileError unless a list of names.
std::vector<std::string> scenario_order_of_context(const nlohmann::json& context);

/// Checks the shape of a run's context (run.json, or the "context" of a summary.json or a
/// baseline): an object whose fields, where present, have the types run_context() writes, so
/// readers may use json::value() on them. Throws core::FileError naming `where` and the field.
void check_run_context(const nlohmann::json& context, const std::string& where);
/// dir/run.json, read and checked (check_run_context).
nlohmann::json read_run_context(const std::filesystem::path& dir);

}  // namespace crawlbench::batch
