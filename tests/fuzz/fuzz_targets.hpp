#pragma once
/// The fuzz targets of crawlbench. Each target's body is a plain function compiled twice: into
/// its libFuzzer program (clang, CRAWLBENCH_FUZZ=ON; scripts/fuzz.sh) and into
/// fuzz_regression_test (the normal build), which runs every seed and every kept regression
/// input through it. A body returns normally when the input was read or when the code refused
/// it with one of its documented errors (core::InputError and its kinds, a controller's
/// ControllerError for the external protocol); anything else escaping it, a crash, a
/// sanitizer report or a hang is a finding.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace crawlbench::fuzz {

using Body = void (*)(const uint8_t* data, size_t size);

/// One input of a seed corpus: a name for messages and file names, and its bytes.
struct SeedInput {
  std::string name;
  std::string bytes;
};

struct Target {
  std::string_view name;  ///< as scripts/fuzz.sh and tests/fuzz/regressions/<name> spell it
  Body body;
  /// The seed corpus, from the repository's own files (CRAWLBENCH_SOURCE_DIR).
  std::vector<SeedInput> (*seeds)(const std::filesystem::path& source_dir);
};

// The bodies. Input formats are described at each definition.
void config_body(const uint8_t* data, size_t size);
void robot_body(const uint8_t* data, size_t size);
void mesh_body(const uint8_t* data, size_t size);
void heightmap_body(const uint8_t* data, size_t size);
void results_body(const uint8_t* data, size_t size);
void external_reply_body(const uint8_t* data, size_t size);

/// Every target, in the order scripts/fuzz.sh runs them.
const std::vector<Target>& targets();
/// The target named `name`, or nullptr.
const Target* find_target(std::string_view name);

/// The config kinds config_body reads (the names of the `kind:` key), for the test that
/// keeps it in step with `crawlbench validate`'s table.
std::vector<std::string> fuzzed_config_kinds();

/// A folder of this process's own under the system's temporary folder, made on first use and
/// removed at exit: bodies that must hand a reader a file write it there.
const std::filesystem::path& scratch_directory();
/// Writes `bytes` to scratch_directory() / name and returns the path.
std::filesystem::path write_scratch_file(const std::string& name, std::string_view bytes);

/// Called with each documented error a body catches: prints it to stderr when the environment
/// sets CRAWLBENCH_FUZZ_VERBOSE (to see why an input is refused, e.g. a seed that should read).
void note_refusal(const std::exception& error);

/// The whole content of a file (empty when it cannot be read).
std::string read_file_bytes(const std::filesystem::path& file);

}  // namespace crawlbench::fuzz
