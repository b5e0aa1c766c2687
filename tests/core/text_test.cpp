#include "core/text.hpp"

#include <gtest/gtest.h>

namespace crawlbench::core {
namespace {

TEST(Text, EditDistance) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3);
  EXPECT_EQ(edit_distance("", "abc"), 3);
  EXPECT_EQ(edit_distance("height", "height"), 0);
  EXPECT_EQ(edit_distance("slwo", "slow"), 1) << "a swap of neighbours is one typo";
}

TEST(Text, ClosestMatchAcceptsTyposOnly) {
  const std::vector<std::string> keys = {"height_m", "yaw_deg", "distance_m"};
  EXPECT_EQ(closest_match("heigth_m", keys), "height_m");
  EXPECT_EQ(closest_match("distanse_m", keys), "distance_m");
  EXPECT_FALSE(closest_match("colour", keys).has_value());
}

TEST(Text, JoinOr) {
  const std::vector<std::string> words = {"a", "b", "c"};
  EXPECT_EQ(join_or(words), "a, b or c");
  EXPECT_EQ(join_or(std::span(words).first(1)), "a");
}

}  // namespace
}  // namespace crawlbench::core
