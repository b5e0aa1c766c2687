#include "core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace crawlbench::core {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next_u64(), b.next_u64());
}

TEST(Rng, KnownFirstValuesPinThePlatformIndependentStream) {
  // Literal values: a change of the generator, the stream derivation, the normal or the trial
  // seed (a library, a compiler, a refactor) changes every recorded trial's inputs and breaks
  // --resume, merge and the gate's pairing. If one of these fails, bump the tool version.
  Rng rng(1);
  EXPECT_EQ(rng.next_u64(), 12966619160104079557ull);
  EXPECT_EQ(rng.next_u64(), 9600361134598540522ull);
  EXPECT_EQ(Rng(1).stream("terrain").next_u64(), 1485169543567914949ull);
  EXPECT_EQ(Rng(2025).uniform(), 0x1.93f97ecb808c2p-1);  // 0.789013...
  EXPECT_EQ(Rng(2025).normal(), 0x1.79b7b6edc4cbbp+0);   // 1.47546...
  EXPECT_EQ(trial_seed(2025, "step_020", 0), 14184577742317806967ull);
  EXPECT_EQ(trial_seed(17, "medium", 98), 12457586780860536427ull);  // rubble.yaml medium#98
  EXPECT_EQ(hash_string("abc"), 0xE71FA2190541574Bull);              // FNV-1a 64 reference value
}

TEST(Rng, TrialSeedDependsOnEveryInput) {
  std::set<uint64_t> seeds;
  for (uint64_t suite : {1ull, 2ull}) {
    for (const char* scenario : {"step", "stairs"}) {
      for (uint64_t index = 0; index < 50; ++index)
        seeds.insert(trial_seed(suite, scenario, index));
    }
  }
  EXPECT_EQ(seeds.size(), 200u);
  EXPECT_EQ(trial_seed(7, "step", 3), trial_seed(7, "step", 3));
}

TEST(Rng, StreamsAreIndependentOfDrawCount) {
  Rng a(5), b(5);
  b.next_u64();
  b.next_u64();
  EXPECT_EQ(a.stream("terrain").next_u64(), b.stream("terrain").next_u64());
  EXPECT_NE(a.stream("terrain").next_u64(), a.stream("noise").next_u64());
}

TEST(Rng, UniformMoments) {
  Rng rng(3);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.uniform(2.0, 4.0);
    ASSERT_GE(x, 2.0);
    ASSERT_LT(x, 4.0);
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 3.0, 0.01);
  EXPECT_NEAR(var, 4.0 / 12.0, 0.005);
}

TEST(Rng, NormalMoments) {
  Rng rng(4);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal(1.0, 2.0);
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 1.0, 0.02);
  EXPECT_NEAR(std::sqrt(var), 2.0, 0.02);
}

TEST(Rng, UniformIntCoversRangeInclusive) {
  Rng rng(9);
  std::set<int64_t> seen;
  for (int i = 0; i < 1000; ++i) {
    const int64_t k = rng.uniform_int(-2, 2);
    ASSERT_GE(k, -2);
    ASSERT_LE(k, 2);
    seen.insert(k);
  }
  EXPECT_EQ(seen.size(), 5u);
}

}  // namespace
}  // namespace crawlbench::core
