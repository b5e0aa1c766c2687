#pragma once
/// Reading a whole file in the tests that check what a command wrote.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace crawlbench::testing {

/// The file's whole content; empty if it cannot be opened (the test's expectations then fail).
inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace crawlbench::testing
