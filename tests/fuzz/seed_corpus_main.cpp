// crawlbench_fuzz_seeds TARGET DIR: writes the seed corpus of a fuzz target into DIR (one file
// per seed, named by a hash of its bytes as libFuzzer names its inputs). scripts/fuzz.sh
// starts each campaign from it.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "core/rng.hpp"
#include "fuzz/fuzz_targets.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s TARGET DIR\n", argv[0]);
    return 2;
  }
  const crawlbench::fuzz::Target* target = crawlbench::fuzz::find_target(argv[1]);
  if (target == nullptr) {
    std::fprintf(stderr, "no fuzz target named '%s'\n", argv[1]);
    return 2;
  }
  const std::filesystem::path dir = argv[2];
  std::filesystem::create_directories(dir);
  size_t count = 0;
  for (const auto& seed : target->seeds(CRAWLBENCH_SOURCE_DIR)) {
    std::ostringstream name;
    name << "seed-" << std::hex << std::setw(16) << std::setfill('0')
         << crawlbench::core::hash_string(seed.bytes);
    std::ofstream(dir / name.str(), std::ios::binary) << seed.bytes;
    ++count;
  }
  std::printf("%zu seeds of %s in %s\n", count, argv[1], dir.c_str());
  return 0;
}
