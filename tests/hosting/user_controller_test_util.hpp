#pragma once
// Helpers for the tests that run crawlbench (or cmake) as a user would, with a user's own
// controller: run a command, write files into a temporary folder, read trial records.

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "common/command_run.hpp"

namespace crawlbench::testing {

/// A temporary folder, removed at the end.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::string write(const std::string& name, const std::string& bytes) const {
    std::ofstream(path / name, std::ios::binary) << bytes;
    return (path / name).string();
  }
};

/// trials.jsonl by trial id.
inline std::map<std::string, nlohmann::json> read_records(const std::filesystem::path& dir) {
  std::map<std::string, nlohmann::json> out;
  std::ifstream in(dir / "trials.jsonl");
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    nlohmann::json record = nlohmann::json::parse(line);
    out[record["trial_id"].get<std::string>()] = record;
  }
  return out;
}

}  // namespace crawlbench::testing
