// Fuzz target `config`: the strict config reader, for each config kind.
#include <string>
#include <string_view>
#include <vector>

#include "batch/suite.hpp"
#include "core/config_reader.hpp"
#include "core/error.hpp"
#include "fuzz/fuzz_targets.hpp"
#include "hosting/controller_factory.hpp"
#include "robot/robot_config.hpp"
#include "sensors/imu.hpp"
#include "sensors/lidar_config.hpp"
#include "sensors/map_source.hpp"
#include "sensors/sensors_config.hpp"
#include "sim/physics_config.hpp"
#include "terrain/terrain_spec.hpp"

namespace crawlbench::fuzz {
namespace {

// Reads `text` with one kind's reader as `crawlbench validate` does (the `kind:` key allowed).
template <typename Reader>
void read_kind(std::string_view text, Reader reader) {
  core::read_config_string(text, "fuzz.yaml", [&](const core::ConfigNode& root) {
    root.allow("kind");
    reader(root);
    return 0;
  });
}

// A suite: read with its includes and terrain names (resolved against the repository's
// terrains/), then the first trials of each scenario resolved, as a run would resolve them.
// Only the first few: the fuzzer may write a suite of 10^9 trials.
void read_suite(std::string_view text) {
  batch::SuiteReadOptions options;
  options.terrain_dirs.push_back(std::filesystem::path(CRAWLBENCH_SOURCE_DIR) / "terrains");
  const batch::SuiteSpec suite =
      batch::read_suite_string(std::string(text), "fuzz.yaml", scratch_directory(), options);
  for (size_t s = 0; s < suite.scenarios.size(); ++s) {
    const uint64_t first_trials = std::min<uint64_t>(suite.scenarios[s].trial_count(), 3);
    for (uint64_t index = 0; index < first_trials; ++index) {
      const batch::TrialRef ref{s, index, batch::trial_id(suite.scenarios[s].name, index)};
      (void)batch::make_trial(suite, ref);
    }
  }
}

struct Kind {
  const char* name;
  void (*read)(std::string_view text);
};

// The kinds of src/app/config_kinds.cpp (fuzz_regression_test checks that none is missing).
const std::vector<Kind>& kinds() {
  static const std::vector<Kind> table = {
      {"suite", read_suite},
      {"terrain", [](std::string_view t) { read_kind(t, terrain::read_terrain_spec); }},
      {"robot", [](std::string_view t) { read_kind(t, robot::read_robot_config); }},
      {"controller", [](std::string_view t) { read_kind(t, hosting::read_controller_config); }},
      {"lidar", [](std::string_view t) { read_kind(t, sensors::read_lidar_config); }},
      {"imu", [](std::string_view t) { read_kind(t, sensors::read_imu_config); }},
      {"sensors", [](std::string_view t) { read_kind(t, sensors::read_sensors_config); }},
      {"map_source", [](std::string_view t) { read_kind(t, sensors::read_map_source_config); }},
      {"physics", [](std::string_view t) { read_kind(t, sim::read_physics_config); }},
  };
  return table;
}

// The value of a top-level `kind:` line ("" when there is none). A textual look, so that a
// file the YAML parser refuses still goes to the reader of its kind.
std::string_view kind_of(std::string_view text) {
  size_t begin = 0;
  while (begin < text.size()) {
    size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(begin, end - begin);
    if (line.rfind("kind:", 0) == 0) {
      line.remove_prefix(5);
      const size_t first = line.find_first_not_of(" \t");
      if (first == std::string_view::npos) return "";
      line.remove_prefix(first);
      return line.substr(0, line.find_first_of(" \t\r#"));
    }
    begin = end + 1;
  }
  return "";
}

void read_guarded(const Kind& kind, std::string_view text) {
  try {
    kind.read(text);
  } catch (const core::InputError& e) {
    note_refusal(e);
    // ConfigError (every problem found) or a file the suite names that cannot be read.
  }
}

}  // namespace

// Input: the text of a YAML config file. Its top-level `kind:` chooses the reader, as for
// `crawlbench validate`; a file without a known kind is read by every reader.
void config_body(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string_view kind = kind_of(text);
  for (const Kind& k : kinds()) {
    if (k.name == kind) {
      read_guarded(k, text);
      return;
    }
  }
  for (const Kind& k : kinds()) read_guarded(k, text);
}

std::vector<std::string> fuzzed_config_kinds() {
  std::vector<std::string> names;
  for (const Kind& k : kinds()) names.emplace_back(k.name);
  return names;
}

}  // namespace crawlbench::fuzz
