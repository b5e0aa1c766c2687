#include "core/tsan.hpp"

#include <gtest/gtest.h>
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/partitioner.h>
#include <oneapi/tbb/task_arena.h>

#include <numeric>
#include <string>
#include <vector>

namespace crawlbench::core {
namespace {

// The pattern of report/renderer.cpp (and of the batch scheduler before it ran plain threads): the
// caller writes the work, oneTBB's workers each take a part and write their results, the caller
// reads them all afterwards. Under `scripts/sanitize.sh thread` this test is what shows the
// hand-off is complete: without ParallelHandOff (or with either half of it missing) TSan reports
// the caller's writes read by the tasks, or the tasks' writes read by the caller, and halt_on_error
// fails the test. In any other build it only checks the results.
TEST(ParallelHandOff, TasksSeeTheCallersWritesAndTheCallerSeesTheirs) {
  for (int round = 0; round < 4; ++round) {
    std::vector<std::string> inputs(64);
    for (size_t i = 0; i < inputs.size(); ++i) inputs[i] = "trial " + std::to_string(i);
    std::vector<size_t> outputs(inputs.size(), 0);
    tbb::task_arena arena(2);
    {
      const ParallelHandOff hand_off;
      arena.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<size_t>(0, inputs.size(), 1),
            [&](const tbb::blocked_range<size_t>& range) {
              const auto task = hand_off.task();
              for (size_t i = range.begin(); i != range.end(); ++i) {
                size_t sum = 0;
                for (int k = 0; k < 20000; ++k)
                  sum += inputs[i].size() + static_cast<size_t>(k % 3);
                outputs[i] = sum;
              }
            },
            tbb::simple_partitioner());
      });
    }
    size_t want = 0;
    for (const std::string& input : inputs) want += 20000 * input.size() + 19999;
    EXPECT_EQ(std::accumulate(outputs.begin(), outputs.end(), size_t{0}), want);
  }
}

}  // namespace
}  // namespace crawlbench::core
