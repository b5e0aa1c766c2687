// The libFuzzer program of one target: CRAWLBENCH_FUZZ_TARGET names it (tests/fuzz/CMakeLists).
#include <cstdio>
#include <cstdlib>

#include "fuzz/fuzz_targets.hpp"

namespace {

const crawlbench::fuzz::Target& this_target() {
  static const crawlbench::fuzz::Target* target =
      crawlbench::fuzz::find_target(CRAWLBENCH_FUZZ_TARGET);
  if (target == nullptr) {
    std::fprintf(stderr, "no fuzz target named '%s'\n", CRAWLBENCH_FUZZ_TARGET);
    std::abort();
  }
  return *target;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // An exception escaping the body is a finding: it reaches std::terminate, which aborts
  // with the exception's message, and libFuzzer keeps the input.
  this_target().body(data, size);
  return 0;
}
