#pragma once
/// The files a run reads besides its suite (whose merged YAML the suite hash covers): the
/// robot and its meshes, terrain meshes and heightmaps, a plugin library, an external
/// controller's program. Their contents are hashed into the run's identity (run.json
/// "inputs"), so `--resume` and `merge` refuse runs whose inputs changed underneath, naming
/// the file, and the gate says which inputs differ from its baseline.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace crawlbench::batch {

struct SuiteSpec;
class TrialRunner;

/// One input file and its content.
struct InputFile {
  std::filesystem::path file;  ///< absolute
  std::string hash;            ///< hex FNV-1a 64 of the bytes
  uint64_t bytes = 0;
};

/// Hex FNV-1a 64 of a file's bytes. Throws core::FileError when it cannot be read.
InputFile hash_input_file(const std::filesystem::path& file);

/// Every file the runner reports for the suite's trials, hashed, sorted by path. The first
/// trial of every grid point is asked (repetitions differ only in drawn numbers), and every
/// trial of a scenario with a `choice:` (which may draw a file name), up to
/// kMaxTrialsAskedPerScenario of them.
std::vector<InputFile> suite_inputs(const SuiteSpec& suite, const TrialRunner& runner);
inline constexpr uint64_t kMaxTrialsAskedPerScenario = 100000;

nlohmann::json inputs_json(const std::vector<InputFile>& inputs);
/// Reads run.json's "inputs" (absent in runs older than this: empty).
std::vector<InputFile> inputs_from_json(const nlohmann::json& run_context);

/// How two input lists differ, one line per file ("<file>: changed (hash a -> b)", "... only
/// in the first", "... only in the second"); empty when they are the same.
std::vector<std::string> input_differences(const std::vector<InputFile>& first,
                                           const std::vector<InputFile>& second);

}  // namespace crawlbench::batch
