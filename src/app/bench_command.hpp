#pragma once
/// `crawlbench bench`: runs the Google Benchmark programs of this build (tests/bench/) and
/// prints their numbers and ratios in one table.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "app/commands.hpp"

namespace crawlbench::app {

/// One benchmark program of the build: its name (the CMake target) and its executable.
struct BenchmarkProgram {
  std::string name;
  std::filesystem::path executable;
};

/// Reads the manifest CMake writes at generate time (one "name<TAB>path" per line).
/// Throws core::InputError naming the file when it is missing or malformed.
std::vector<BenchmarkProgram> read_benchmark_manifest(const std::filesystem::path& manifest);

/// The manifest of the build tree this binary was built in.
std::filesystem::path default_benchmark_manifest();

void add_bench_command(CLI::App& app, CommandResult& result);

}  // namespace crawlbench::app
