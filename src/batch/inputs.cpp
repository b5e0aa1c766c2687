#include "batch/inputs.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>

#include "batch/suite.hpp"
#include "batch/trial.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"

namespace crawlbench::batch {
namespace {

namespace fs = std::filesystem;

bool draws_a_choice(const Trial& trial) {
  return std::any_of(trial.parameters.begin(), trial.parameters.end(),
                     [](const ParameterValue& p) { return p.kind == "choice"; });
}

}  // namespace

InputFile hash_input_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw core::FileError(file.string() + ": cannot be read (a run input)");
  // FNV-1a 64, the suite hash's function, over the bytes in chunks.
  uint64_t h = core::kFnv1aOffsetBasis;
  uint64_t bytes = 0;
  std::vector<char> buffer(1 << 20);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const auto n = static_cast<size_t>(in.gcount());
    h = core::hash_string(std::string_view(buffer.data(), n), h);
    bytes += n;
  }
  if (in.bad()) throw core::FileError(file.string() + ": read error (a run input)");
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return {fs::absolute(file).lexically_normal(), hex, bytes};
}

std::vector<InputFile> suite_inputs(const SuiteSpec& suite, const TrialRunner& runner) {
  std::set<fs::path> files;
  for (size_t s = 0; s < suite.scenarios.size(); ++s) {
    const ScenarioSpec& scenario = suite.scenarios[s];
    const uint64_t points = std::max<uint64_t>(scenario.grid_points, 1);
    uint64_t asked = points;
    for (uint64_t index = 0; index < asked && index < scenario.trial_count(); ++index) {
      // A trial that does not resolve or names a missing file is the run's to record as an
      // error; the files of the others are still inputs.
      try {
        const Trial trial = make_trial(suite, {s, index, trial_id(scenario.name, index)});
        if (index == 0 && draws_a_choice(trial)) {
          asked = std::min(scenario.trial_count(), kMaxTrialsAskedPerScenario);
        }
        for (const fs::path& f : runner.input_files(trial)) {
          files.insert(fs::absolute(f).lexically_normal());
        }
      } catch (const std::exception&) {
      }
    }
  }
  std::vector<InputFile> inputs;
  for (const fs::path& f : files) inputs.push_back(hash_input_file(f));
  return inputs;
}

nlohmann::json inputs_json(const std::vector<InputFile>& inputs) {
  nlohmann::json list = nlohmann::json::array();
  for (const InputFile& i : inputs) {
    list.push_back({{"file", i.file.string()}, {"hash", i.hash}, {"bytes", i.bytes}});
  }
  return list;
}

std::vector<InputFile> inputs_from_json(const nlohmann::json& run_context) {
  std::vector<InputFile> inputs;
  if (!run_context.contains("inputs") || !run_context["inputs"].is_array()) return inputs;
  for (const nlohmann::json& i : run_context["inputs"]) {
    if (!i.is_object()) continue;
    inputs.push_back(
        {i.value("file", std::string()), i.value("hash", std::string()), i.value("bytes", 0ull)});
  }
  return inputs;
}

std::vector<std::string> input_differences(const std::vector<InputFile>& first,
                                           const std::vector<InputFile>& second) {
  std::map<fs::path, const InputFile*> a, b;
  for (const InputFile& i : first) a[i.file] = &i;
  for (const InputFile& i : second) b[i.file] = &i;
  std::vector<std::string> lines;
  for (const auto& [file, input] : a) {
    auto it = b.find(file);
    if (it == b.end()) {
      lines.push_back(file.string() + ": only in the first");
    } else if (it->second->hash != input->hash) {
      lines.push_back(file.string() + ": changed (hash " + input->hash + " -> " + it->second->hash +
                      ")");
    }
  }
  for (const auto& [file, input] : b) {
    if (!a.count(file)) lines.push_back(file.string() + ": only in the second");
  }
  return lines;
}

}  // namespace crawlbench::batch
