#include "batch/run_context.hpp"

#include <algorithm>

#include "batch/records.hpp"
#include "core/error.hpp"

namespace crawlbench::batch {

namespace fs = std::filesystem;
using nlohmann::json;

StatisticsConfig statistics_of_context(const json& context) {
  if (!context.is_object()) throw core::FileError("run.json: expected a JSON object");
  StatisticsConfig stats;
  if (!context.contains("statistics")) return stats;
  const json& block = context["statistics"];
  if (!block.is_object()) {
    throw core::FileError("run.json: \"statistics\" must be an object, got " + block.dump());
  }
  const auto level = [&block](const char* key, double& value) {
    if (!block.contains(key)) return;
    const json& v = block[key];
    if (!v.is_number() || !(v.get<double>() > 0.0 && v.get<double>() < 1.0)) {
      throw core::FileError(std::string("run.json: statistics.") + key +
                            " must be a number in (0, 1), got " + v.dump());
    }
    value = v.get<double>();
  };
  level("confidence", stats.confidence);
  level("reliability_confidence", stats.reliability_confidence);
  if (block.contains("bins")) {
    const json& v = block["bins"];
    if (!v.is_number_integer() || v.get<int64_t>() < 1 || v.get<int64_t>() > 100) {
      throw core::FileError("run.json: statistics.bins must be an integer in [1, 100], got " +
                            v.dump());
    }
    stats.bins = static_cast<int>(v.get<int64_t>());
  }
  return stats;
}

std::vector<std::string> scenario_order_of_context(const json& context) {
  std::vector<std::string> order;
  if (!context.is_object() || !context.contains("scenario_order")) return order;
  const json& list = context["scenario_order"];
  const bool names = list.is_array() && std::all_of(list.begin(), list.end(),
                                                    [](const json& n) { return n.is_string(); });
  if (!names) {
    throw core::FileError("run.json: \"scenario_order\" must be a list of scenario names, got " +
                          list.dump());
  }
  for (const json& n : list) order.push_back(n.get<std::string>());
  return order;
}

void check_run_context(const json& context, const std::string& where) {
  if (!context.is_object()) throw core::FileError(where + ": expected a JSON object");
  const auto refuse = [&](const std::string& field, const char* expected, const json& got) {
    throw core::FileError(where + ": \"" + field + "\" must be " + expected + ", got " +
                          got.dump(-1, ' ', false, json::error_handler_t::replace));
  };
  for (const char* key :
       {"tool", "version", "revision", "build_type", "compiler", "bullet_precision", "suite",
        "suite_file", "suite_hash", "started_at", "host", "command_line", "merged_at"}) {
    if (context.contains(key) && !context[key].is_string()) refuse(key, "a string", context[key]);
  }
  if (context.contains("seed") && !is_non_negative_integer(context["seed"])) {
    refuse("seed", "a non-negative integer", context["seed"]);
  }
  for (const char* key : {"selection", "mpi"}) {
    if (context.contains(key) && !context[key].is_object()) refuse(key, "an object", context[key]);
  }
  if (context.contains("selection")) {
    const json& selection = context["selection"];
    if (selection.contains("shard") && !selection["shard"].is_string()) {
      refuse("selection.shard", "a string", selection["shard"]);
    }
  }
  if (context.contains("inputs")) {
    const json& inputs = context["inputs"];
    if (!inputs.is_array()) refuse("inputs", "a list", inputs);
    for (const json& i : inputs) {
      const bool ok = i.is_object() && i.contains("file") && i["file"].is_string() &&
                      i.contains("hash") && i["hash"].is_string() &&
                      (!i.contains("bytes") || is_non_negative_integer(i["bytes"]));
      if (!ok) refuse("inputs", "a list of {file, hash, bytes}", i);
    }
  }
  (void)statistics_of_context(context);
  (void)scenario_order_of_context(context);
}

json read_run_context(const fs::path& dir) {
  const fs::path file = dir / "run.json";
  json context = read_json_file(file);
  check_run_context(context, file.string());
  return context;
}

}  // namespace crawlbench::batch
