#include "core/config_reader.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace crawlbench::core {
namespace {

struct Sample {
  double length_m = 1.0;
  int count = 3;
  bool enabled = false;
  std::string mode = "fast";
  std::vector<double> gains = {1.0, 2.0};
  double yaw_rad = 0.0;
};

Sample read_sample(const ConfigNode& node) {
  static const std::vector<std::string> kModes = {"fast", "slow"};
  Sample s;
  node.read("length_m", s.length_m, Range::positive());
  node.read("count", s.count, Range::at_least(1));
  node.read("enabled", s.enabled);
  node.read_choice("mode", s.mode, kModes);
  node.read("gains", s.gains, Range::non_negative(), 2);
  node.read_degrees("yaw_deg", s.yaw_rad, Range::closed(-180, 180));
  return s;
}

// Reads `text`; returns the diagnostics (empty if valid) and the result.
std::pair<std::vector<Diagnostic>, Sample> read(std::string_view text) {
  auto doc = ConfigDocument::load_string(text, "test.yaml");
  Sample s;
  if (doc->parsed()) s = read_sample(doc->root());
  doc->check_unknown_keys();
  return {doc->diagnostics().kept(), s};
}

TEST(ConfigReader, DefaultsWhenKeysAreAbsent) {
  auto [diagnostics, s] = read("count: 4\n");
  EXPECT_TRUE(diagnostics.empty());
  EXPECT_EQ(s.count, 4);
  EXPECT_EQ(s.length_m, 1.0);
  EXPECT_EQ(s.mode, "fast");
}

TEST(ConfigReader, ReadsEveryType) {
  auto [diagnostics, s] =
      read("length_m: 2.5\ncount: 7\nenabled: true\nmode: slow\ngains: [0.5, 3]\nyaw_deg: 90\n");
  ASSERT_TRUE(diagnostics.empty());
  EXPECT_EQ(s.length_m, 2.5);
  EXPECT_EQ(s.count, 7);
  EXPECT_TRUE(s.enabled);
  EXPECT_EQ(s.mode, "slow");
  EXPECT_EQ(s.gains, (std::vector<double>{0.5, 3.0}));
  EXPECT_NEAR(s.yaw_rad, 3.14159265358979 / 2, 1e-12);
}

TEST(ConfigReader, MisspeltKeyGetsSuggestionWithLocation) {
  auto [diagnostics, s] = read("count: 2\nlenght_m: 3\n");
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].where.line, 2);
  EXPECT_EQ(diagnostics[0].where.column, 1);
  EXPECT_EQ(diagnostics[0].key_path, "lenght_m");
  EXPECT_NE(diagnostics[0].message.find("did you mean 'length_m'"), std::string::npos);
}

TEST(ConfigReader, WrongTypeNamesExpectedAndFound) {
  auto [diagnostics, s] = read("length_m: abc\n");
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].format(),
            "test.yaml:1:11: error: length_m: expected a number > 0, found 'abc'");
  EXPECT_EQ(s.length_m, 1.0) << "a bad value leaves the default";
}

TEST(ConfigReader, OutOfRangeValue) {
  auto [diagnostics, s] = read("length_m: -0.1\ncount: 0\n");
  ASSERT_EQ(diagnostics.size(), 2u);
  EXPECT_EQ(diagnostics[0].message, "expected a number > 0, found -0.1");
  EXPECT_EQ(diagnostics[1].message, "expected an integer >= 1, found 0");
}

TEST(ConfigReader, NonFiniteNumbersAreRejected) {
  auto [diagnostics, s] = read("length_m: .nan\n");
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_NE(diagnostics[0].message.find("finite"), std::string::npos);
}

TEST(ConfigReader, IntegerRejectsFraction) {
  auto [diagnostics, s] = read("count: 1.5\n");
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_NE(diagnostics[0].message.find("expected an integer"), std::string::npos);
}

TEST(ConfigReader, IntegerOutOfTheTypesRangeIsRefusedNotWrapped) {
  // 2^32 + 5 fits the reader's int64 but not an int: it once wrapped to 5 and passed.
  auto [diagnostics, s] = read("count: 4294967301\n");
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_NE(diagnostics[0].message.find("found 4294967301"), std::string::npos)
      << diagnostics[0].message;
  EXPECT_EQ(s.count, 3);  // the default, untouched
}

TEST(ConfigReader, ChoiceSuggestsClosest) {
  auto [diagnostics, s] = read("mode: slwo\n");
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_NE(diagnostics[0].message.find("expected one of fast or slow"), std::string::npos);
  EXPECT_NE(diagnostics[0].message.find("did you mean 'slow'"), std::string::npos);
}

TEST(ConfigReader, ListOfWrongLengthAndBadElement) {
  auto [d1, s1] = read("gains: [1, 2, 3]\n");
  ASSERT_EQ(d1.size(), 1u);
  EXPECT_NE(d1[0].message.find("list of 2 numbers"), std::string::npos);
  auto [d2, s2] = read("gains: [1, -2]\n");
  ASSERT_EQ(d2.size(), 1u);
  EXPECT_EQ(d2[0].key_path, "gains[1]");
}

TEST(ConfigReader, ReportsEveryProblemNotOnlyTheFirst) {
  auto [diagnostics, s] =
      read("lenght_m: 1\ncount: many\nenabled: maybe\nmode: 3\ngains: {a: 1}\n");
  EXPECT_EQ(diagnostics.size(), 5u);
}

TEST(ConfigReader, SyntaxErrorIsReportedAndTheRestStillChecked) {
  auto [diagnostics, s] = read("length_m: -1\ngains: [1, 2\ncount: 0\nlenght: 2\n");
  // The unclosed bracket is one problem; the rest of the file is still read.
  ASSERT_GE(diagnostics.size(), 2u);
  EXPECT_NE(diagnostics[0].message.find("YAML syntax error"), std::string::npos);
  bool found_range = false;
  for (const Diagnostic& d : diagnostics) found_range |= d.key_path == "length_m";
  EXPECT_TRUE(found_range);
}

TEST(ConfigReader, NestedPathsAndSequences) {
  auto doc = ConfigDocument::load_string("items:\n  - {length_m: 1}\n  - {length_m: -2, x: 1}\n",
                                         "t.yaml");
  for (const ConfigNode& item : doc->root().child("items").elements()) read_sample(item);
  doc->check_unknown_keys();
  const auto& d = doc->diagnostics().kept();
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].key_path, "items[1].length_m");
  EXPECT_EQ(d[0].where.line, 3);
  EXPECT_EQ(d[1].key_path, "items[1].x");
}

TEST(ConfigReader, AnAliasBombIsRefusedAtTheAliasThatCrossesTheLimit) {
  // Nine levels of ten aliases each stand for 10^9 values; the reader never expands them.
  std::string text = "a: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level <= 9; ++level) {
    const std::string prev = "*l" + std::to_string(level - 1);
    text += "l" + std::to_string(level) + ": &l" + std::to_string(level) + " [";
    for (int i = 0; i < 10; ++i) text += (i ? ", " : "") + prev;
    text += "]\n";
  }
  auto doc = ConfigDocument::load_string(text, "bomb.yaml");
  EXPECT_FALSE(doc->parsed());
  const auto& d = doc->diagnostics().kept();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NE(d[0].message.find("aliases expand this file to more than 1000000 values"),
            std::string::npos)
      << d[0].message;
  EXPECT_EQ(d[0].where.line, 6);  // l5 stands for 1,111,111 values: the limit falls inside it
}

TEST(ConfigReader, AliasesWithinTheLimitReadAsCopies) {
  auto doc = ConfigDocument::load_string(
      "base: &b {length_m: 2.5}\nitems: [*b, *b, {length_m: 1}]\n", "t.yaml");
  ASSERT_TRUE(doc->parsed());
  std::vector<double> lengths;
  for (const ConfigNode& item : doc->root().child("items").elements()) {
    lengths.push_back(read_sample(item).length_m);
  }
  EXPECT_EQ(lengths, (std::vector<double>{2.5, 2.5, 1.0}));
}

TEST(ConfigReader, RequireReportsMissingKey) {
  auto doc = ConfigDocument::load_string("a: 1\n", "t.yaml");
  EXPECT_TRUE(doc->root().require("a"));
  EXPECT_FALSE(doc->root().require("type"));
  EXPECT_NE(doc->diagnostics().format().find("missing required key 'type'"), std::string::npos);
}

TEST(ConfigReader, AcceptAnySkipsUnknownKeyCheck) {
  auto doc = ConfigDocument::load_string("params: {anything: 1, goes: [2]}\n", "t.yaml");
  doc->root().child("params").accept_any();
  doc->check_unknown_keys();
  EXPECT_TRUE(doc->diagnostics().empty());
}

TEST(ConfigReader, DiagnosticLimit) {
  Diagnostics diagnostics(2);
  for (int i = 0; i < 5; ++i) {
    Diagnostic d;
    d.where.file = "f";
    d.where.line = i + 1;
    d.message = "bad";
    diagnostics.add(d);
  }
  EXPECT_EQ(diagnostics.total(), 5u);
  EXPECT_EQ(diagnostics.kept().size(), 2u);
  EXPECT_NE(diagnostics.format().find("... and 3 more problems"), std::string::npos);
}

class ConfigFileTest : public ::testing::Test {
 protected:
  std::filesystem::path dir_ = std::filesystem::temp_directory_path() /
                               ("crawlbench_config_test_" + std::to_string(::getpid()));
  void SetUp() override { std::filesystem::create_directories(dir_); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path write(const std::string& name, const std::string& bytes) {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    return dir_ / name;
  }
  std::string error_of(const std::filesystem::path& file) {
    try {
      read_config_file(file, read_sample);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(ConfigFileTest, MissingFile) {
  EXPECT_NE(error_of(dir_ / "absent.yaml").find("does not exist"), std::string::npos);
}

TEST_F(ConfigFileTest, EmptyFile) {
  EXPECT_NE(error_of(write("empty.yaml", "")).find("empty"), std::string::npos);
  EXPECT_NE(error_of(write("comments.yaml", "# only a comment\n")).find("empty"),
            std::string::npos);
}

TEST_F(ConfigFileTest, BinaryFile) {
  EXPECT_NE(error_of(write("binary.yaml", std::string("\x7f"
                                                      "ELF\x02\x01\x00\x00",
                                                      8)))
                .find("binary"),
            std::string::npos);
}

TEST_F(ConfigFileTest, NotAMap) {
  EXPECT_NE(error_of(write("list.yaml", "- 1\n- 2\n")).find("expected a map"), std::string::npos);
}

TEST_F(ConfigFileTest, ErrorNamesTheFile) {
  const auto file = write("bad.yaml", "length_m: -3\n");
  EXPECT_NE(error_of(file).find(file.string() + ":1:11: error: length_m"), std::string::npos);
}

TEST_F(ConfigFileTest, ValidFileReads) {
  const Sample s = read_config_file(write("good.yaml", "count: 9\n"), read_sample);
  EXPECT_EQ(s.count, 9);
}

}  // namespace
}  // namespace crawlbench::core
