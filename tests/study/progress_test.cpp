#include "study/progress.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace crawlbench::study {
namespace {

TEST(Progress, BarShowsDoneTotalSuccessesRateAndEta) {
  std::ostringstream out;
  Progress p(out, Progress::Style::kBar, 4, 1, 1);
  p.finished(true);
  p.finished(false);
  p.finished(true);  // the last one always draws
  p.close();
  const std::string text = out.str();
  EXPECT_NE(text.find("\r["), std::string::npos);
  EXPECT_NE(text.find("4/4 done, 3 ok"), std::string::npos) << text;
  EXPECT_NE(text.find("trials/s, ETA 0s"), std::string::npos) << text;
  EXPECT_EQ(text.back(), '\n');
}

TEST(Progress, PlainLinesWhenNotATerminalAndNothingWhenQuiet) {
  std::ostringstream lines, quiet;
  Progress a(lines, Progress::Style::kLines, 2, 0, 0, 3600.0);
  a.finished(true);  // within the period: no line yet
  EXPECT_EQ(lines.str(), "");
  a.finished(true);
  EXPECT_EQ(lines.str().rfind("progress: 2/2 done, 2 ok", 0), 0u) << lines.str();
  EXPECT_EQ(lines.str().find('\r'), std::string::npos);
  Progress b(quiet, Progress::Style::kQuiet, 2);
  b.finished(true);
  b.close();
  EXPECT_EQ(quiet.str(), "");
}

}  // namespace
}  // namespace crawlbench::study
