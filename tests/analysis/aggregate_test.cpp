// The summary's "by parameter" part: quantile bins for continuous draws, one row per value of a
// grid, and the fitted success curve (issue 21).

#include "analysis/aggregate.hpp"

#include <gtest/gtest.h>

#include "core/rng.hpp"

namespace crawlbench::analysis {
namespace {

using nlohmann::json;

const json* parameter(const json& group, const std::string& key) {
  for (const json& p : group["parameters"]) {
    if (p["parameter"] == key) return &p;
  }
  return nullptr;
}

// 80 trials: a step height drawn in [0.1, 0.5] (success below a capability of 0.3 +- 0.02), a
// friction drawn in [0.5, 1.5] that does not matter, and a speed on a grid of two values.
std::vector<json> records() {
  core::Rng rng(5);
  std::vector<json> out;
  for (int i = 0; i < 80; ++i) {
    const double h = rng.uniform(0.1, 0.5);
    const bool success = h < 0.3 + rng.normal(0.0, 0.02);
    out.push_back({{"trial_id", "s#" + std::to_string(i)},
                   {"scenario", "s"},
                   {"trial_index", i},
                   {"outcome", success ? "success" : "tipped_over"},
                   {"parameters",
                    {{"terrain.height_m", h},
                     {"physics.friction", rng.uniform(0.5, 1.5)},
                     {"command.v_mps", i % 2 ? 0.2 : 0.3}}},
                   {"metrics", json::object()}});
  }
  return out;
}

TEST(Summary, ContinuousDrawsGetQuantileBinsAndAFittedCurve) {
  const json summary = summarize(records(), {"s"}, batch::StatisticsConfig{});
  const json& scenario = summary["scenarios"][0];
  const json* height = parameter(scenario, "terrain.height_m");
  ASSERT_NE(height, nullptr);
  ASSERT_EQ((*height)["bins"].size(), 5u);  // statistics.bins, 16 trials each
  for (const json& b : (*height)["bins"]) EXPECT_EQ(b["trials"], 16);
  ASSERT_TRUE(height->contains("fit"));
  const json& fit = (*height)["fit"];
  EXPECT_EQ(fit["trend"], "falling");
  EXPECT_EQ(fit["trials"], 80);
  EXPECT_GT(fit["bayes_factor"].get<double>(), 1e6);  // the falling trend, by far
  EXPECT_NEAR(fit["p50"]["median"].get<double>(), 0.3, 0.03);
  EXPECT_LT(fit["p50"]["lower"].get<double>(), 0.3);
  EXPECT_GT(fit["p50"]["upper"].get<double>(), 0.3);
  EXPECT_GT(fit["curve"].front()["mean"].get<double>(), 0.9);
  EXPECT_LT(fit["curve"].back()["mean"].get<double>(), 0.1);
  // A parameter that does not matter: the band holds the overall rate in the middle of the
  // draws, and is wider at the ends, where the slope is least known.
  const json& friction = (*parameter(scenario, "physics.friction"))["fit"];
  const double rate = scenario["success_rate"].get<double>();
  const auto band = [&](size_t i) {
    return friction["curve"][i]["upper"].get<double>() -
           friction["curve"][i]["lower"].get<double>();
  };
  EXPECT_LE(friction["curve"][5]["lower"].get<double>(), rate);
  EXPECT_GE(friction["curve"][5]["upper"].get<double>(), rate);
  EXPECT_GT(band(0), band(5));
  EXPECT_GT(band(10), band(5));
  // A grid keeps its rows, one per value.
  EXPECT_EQ((*parameter(scenario, "command.v_mps"))["bins"].size(), 2u);
  // Pooled over scenarios nothing is fitted.
  EXPECT_FALSE(parameter(summary["overall"], "terrain.height_m")->contains("fit"));
  EXPECT_NE(summary_markdown(summary).find("Fitted logistic over 80 trials: success falls"),
            std::string::npos);
}

TEST(Summary, NoCurveIsFittedWithoutBothOutcomes) {
  // 10 successes say nothing about where success would fall: a curve would be the prior's.
  std::vector<json> all_succeed = records();
  for (json& r : all_succeed) r["outcome"] = "success";
  const json summary = summarize(all_succeed, {"s"}, batch::StatisticsConfig{});
  EXPECT_FALSE(parameter(summary["scenarios"][0], "terrain.height_m")->contains("fit"));
  EXPECT_EQ(summary_markdown(summary).find("Fitted logistic"), std::string::npos);
}

TEST(Summary, FewTrialsGetOneBinAndNoFit) {
  std::vector<json> few = records();
  few.resize(7);
  const json summary = summarize(few, {"s"}, batch::StatisticsConfig{});
  const json* height = parameter(summary["scenarios"][0], "terrain.height_m");
  EXPECT_EQ((*height)["bins"].size(), 1u);
  EXPECT_FALSE(height->contains("fit"));
}

}  // namespace
}  // namespace crawlbench::analysis
