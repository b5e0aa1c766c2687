#include "core/text.hpp"

#include <gtest/gtest.h>

namespace crawlbench::core {
namespace {

TEST(Text, EscapeXmlForElementsAndAttributes) {
  EXPECT_EQ(escape_xml("a<b>&\"c\" 'd'"), "a&lt;b&gt;&amp;&quot;c&quot; &apos;d&apos;");
  // XML 1.0 has no control characters but tab and newlines: a stray one must not make
  // junit.xml unreadable.
  EXPECT_EQ(escape_xml(std::string("x\x01y\tz\n")), "xy\tz\n");
}

TEST(Text, UtcTimestampFollowsTheFormat) {
  const std::string iso = utc_timestamp();
  ASSERT_EQ(iso.size(), 20u) << iso;
  EXPECT_EQ(iso[10], 'T');
  EXPECT_EQ(iso.back(), 'Z');
  EXPECT_EQ(utc_timestamp("%Y").size(), 4u);
}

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
