// Failure signatures and their groups on hand-made records.

#include "analysis/failures.hpp"

#include <gtest/gtest.h>

#include "analysis/aggregate.hpp"

namespace crawlbench::analysis {
namespace {

using nlohmann::json;

json failed(const std::string& id, const std::string& outcome, double x, double roll, double pitch,
            std::vector<std::string> contacts, double lb_short = 0.0, double rb_short = 0.0) {
  const json angles = {{"LF", 0.1}, {"LB", 0.2}, {"RF", 0.1}, {"RB", 0.2}};
  const json targets = {{"LF", 0.1}, {"LB", 0.2 + lb_short}, {"RF", 0.1}, {"RB", 0.2 + rb_short}};
  return {{"trial_id", id},
          {"scenario", "step"},
          {"outcome", outcome},
          {"message", ""},
          {"metrics",
           {{"end",
             {{"x_m", x},
              {"roll_rad", roll},
              {"pitch_rad", pitch},
              {"mode", "traversing"},
              {"flipper_angle_rad", angles},
              {"flipper_target_rad", targets},
              {"recent_contacts", contacts}}}}}};
}

TEST(FailureSignature, SaysHowTheTrialEndedInWords) {
  const auto s = failure_signature(
      failed("step#1", "tipped_over", 1.2, 0.1, -1.4, {"main_belt", "hull"}, 0.5, 0.6));
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->tilt, "backwards");
  EXPECT_EQ(s->resting_on, "chassis");
  EXPECT_EQ(s->flippers_short, "rear");
  EXPECT_EQ(s->description(),
            "tipped over backwards, in traversing mode, the chassis touching, rear flipper(s) "
            "short of their targets");
  // Roll > 0 lifts the left side: the robot falls onto its right.
  EXPECT_EQ(failure_signature(failed("a", "tipped_over", 1, 1.4, 0.2, {}))->tilt, "onto its right");
  EXPECT_EQ(failure_signature(failed("a", "tipped_over", 1, -1.4, 0.2, {}))->tilt, "onto its left");
  const auto stuck = failure_signature(
      failed("b", "stuck", 1, 0.0, -0.1, {"main_belt", "flipper_side.LF"}, 0.5, 0.0));
  EXPECT_EQ(stuck->tilt, "level");
  EXPECT_EQ(stuck->resting_on, "flipper side plates");
  EXPECT_EQ(stuck->flippers_short, "LB");
  EXPECT_EQ(stuck->description(),
            "stuck, level, in traversing mode, flipper side plates touching, LB flipper(s) short "
            "of their targets");
  json modeless = failed("c", "tipped_over", 1, 0.0, -1.4, {"main_belt"});
  modeless["metrics"]["end"]["mode"] = "none";  // a baseline without modes
  EXPECT_EQ(failure_signature(modeless)->description(), "tipped over backwards");
  EXPECT_FALSE(failure_signature({{"outcome", "success"}}).has_value());
  const auto error = failure_signature(
      {{"outcome", "error"}, {"message", "exceeded the wall-clock limit of 600 s"}});
  EXPECT_EQ(error->description(), "error: exceeded the wall-clock limit of");
  // A record of an older version without the end state still gets a signature.
  const auto old = failure_signature({{"outcome", "stuck"}, {"metrics", json::object()}});
  EXPECT_EQ(old->tilt, "?");
  EXPECT_EQ(old->description(), "stuck");
}

json with_terrain(json record, const json& recent_terrain) {
  record["metrics"]["end"]["recent_terrain"] = recent_terrain;
  return record;
}

TEST(FailureSignature, NamesWhatOfTheTerrainThePartsItRestsOnTouched) {
  // The chassis on a step's edge while the belts are on the tread: the chassis decides.
  const auto high_centred =
      failure_signature(with_terrain(failed("s#1", "stuck", 1.0, 0.0, -0.1, {"main_belt", "hull"}),
                                     {{"main_belt", {"face"}}, {"hull", {"edge"}}}));
  EXPECT_EQ(high_centred->terrain, "edge");
  EXPECT_EQ(high_centred->description(),
            "stuck, level, in traversing mode, the chassis touching at an edge");
  // Belts only, on the ground and on a rubble piece: the piece is the more particular.
  const auto on_piece = failure_signature(
      with_terrain(failed("s#2", "tipped_over", 1.0, 1.4, 0.0, {"main_belt", "flipper_belt.LF"}),
                   {{"main_belt", {"face"}}, {"flipper_belt.LF", {"face", "piece"}}}));
  EXPECT_EQ(on_piece->terrain, "rubble piece");
  EXPECT_EQ(on_piece->description(),
            "tipped over onto its right, in traversing mode, on a rubble piece");
  // Belts on faces only, a loose piece under a side plate; records without the field.
  EXPECT_EQ(failure_signature(with_terrain(failed("s#3", "stuck", 1, 0, 0, {"main_belt"}),
                                           {{"main_belt", {"face"}}}))
                ->terrain,
            "faces");
  EXPECT_EQ(failure_signature(
                with_terrain(failed("s#4", "stuck", 1, 0, 0, {"main_belt", "flipper_side.RB"}),
                             {{"main_belt", {"edge"}}, {"flipper_side.RB", {"loose_piece"}}}))
                ->terrain,
            "loose piece");
  EXPECT_EQ(failure_signature(failed("s#5", "stuck", 1, 0, 0, {"main_belt"}))->terrain, "?");
  EXPECT_EQ(failure_signature(failed("s#6", "stuck", 1, 0, 0, {}))->terrain, "nothing");
}

TEST(FailureClusters, ATerrainFeatureMostMembersShareIsNamed) {
  const json edge = {{"main_belt", {"edge"}}};
  std::vector<json> records = {
      with_terrain(failed("s#0", "stuck", 1.0, 0, 0, {"main_belt"}), edge),
      with_terrain(failed("s#1", "stuck", 1.1, 0, 0, {"main_belt"}), edge),
      with_terrain(failed("s#2", "stuck", 1.2, 0, 0, {"main_belt"}), {{"main_belt", {"face"}}}),
  };
  std::vector<const json*> pointers;
  for (const json& r : records) pointers.push_back(&r);
  const std::vector<FailureCluster> clusters = cluster_failures(pointers);
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0].terrain.at("edge"), 2u);
  EXPECT_EQ(clusters[0].description(),
            "stuck, level, in traversing mode; only belts touching in 3 of 3; touching an edge in "
            "2 of 3; every flipper at its target in 3 of 3");
  EXPECT_EQ(clusters[0].mechanism(), "stuck, level, in traversing mode");
  EXPECT_EQ(failure_clusters_json(clusters)[0]["terrain"]["faces"], 1);
}

TEST(FailureClusters, ControllersASuiteSweepsNeverShareAGroup) {
  // rubble.yaml's scenarios sweep the controller (a grid): each gets its own groups, named.
  std::vector<json> records = {failed("heavy#0", "stuck", 1.0, 0, 0, {"main_belt"}),
                               failed("heavy#1", "stuck", 1.1, 0, 0, {"main_belt"}),
                               failed("heavy#2", "stuck", 1.2, 0, 0, {"main_belt"})};
  records[0]["parameters"] = {{"controller", "fixed"}};
  records[1]["parameters"] = {{"controller", "imu_leveling"}};
  records[2]["parameters"] = {{"controller", "fixed"}};
  std::vector<const json*> pointers;
  for (const json& r : records) pointers.push_back(&r);
  const std::vector<FailureCluster> clusters = cluster_failures(pointers);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].members.size(), 2u);
  EXPECT_EQ(clusters[0].mechanism(), "fixed: stuck, level, in traversing mode");
  EXPECT_EQ(clusters[1].mechanism(), "imu_leveling: stuck, level, in traversing mode");
  EXPECT_EQ(failure_clusters_json(clusters)[1]["signature"]["controller"], "imu_leveling");
}

TEST(FailureClusters, TheSameSignatureIsOneGroupTheLargestFirst) {
  std::vector<json> records = {
      failed("step#0", "tipped_over", 1.30, 0.0, -1.4, {"hull"}),
      failed("step#1", "stuck", 1.00, 0.0, 0.0, {"main_belt"}),
      failed("step#2", "tipped_over", 1.10, 0.0, -1.5, {"hull"}),
      {{"trial_id", "step#3"}, {"scenario", "step"}, {"outcome", "success"}},
      failed("step#4", "tipped_over", 1.20, 0.1, -1.45, {"hull", "main_belt"}),
  };
  std::vector<const json*> pointers;
  for (const json& r : records) pointers.push_back(&r);
  const std::vector<FailureCluster> clusters = cluster_failures(pointers);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].members.size(), 3u);
  EXPECT_EQ(clusters[0].signature.tilt, "backwards");
  EXPECT_EQ(clusters[0].representative->value("trial_id", ""), "step#4");  // the median x, 1.2
  EXPECT_EQ(clusters[1].members.size(), 1u);
  const json j = failure_clusters_json(clusters);
  EXPECT_EQ(j[0]["trials"], 3);
  EXPECT_DOUBLE_EQ(j[0]["share"].get<double>(), 0.75);
  EXPECT_EQ(j[0]["end_x_m"]["min"], 1.1);
  EXPECT_EQ(j[0]["end_x_m"]["max"], 1.3);
  EXPECT_EQ(j[0]["trial_ids"], json::array({"step#0", "step#2", "step#4"}));
  EXPECT_EQ(j[0]["description"],
            "tipped over backwards, in traversing mode; the chassis touching in 3 of 3; every "
            "flipper at its target in 3 of 3");
  // The summary lists them per scenario and in summary.md.
  const json summary = summarize(records, {"step"}, batch::StatisticsConfig{});
  EXPECT_EQ(summary["scenarios"][0]["failure_clusters"].size(), 2u);
  EXPECT_NE(summary_markdown(summary).find("| step | 3 | 0.75 | tipped over backwards"),
            std::string::npos)
      << summary_markdown(summary);
}

TEST(FailureClusters, WhatTouchedAndWhichFlipperLaggedAreCountedWithinAGroup) {
  // Four rollovers onto the right side: the same mechanism, whichever flipper lagged.
  std::vector<json> records = {
      failed("o#0", "tipped_over", 1.1, 1.4, 0.1, {"flipper_side.RF"}, 0.0, 0.5),
      failed("o#1", "tipped_over", 1.2, 1.4, 0.1, {"flipper_side.RF"}, 0.5, 0.0),
      failed("o#2", "tipped_over", 1.3, 1.4, 0.1, {"flipper_side.LB"}, 0.0, 0.5),
      failed("o#3", "tipped_over", 1.4, 1.4, 0.1, {"main_belt"}, 0.0, 0.0),
  };
  std::vector<const json*> pointers;
  for (const json& r : records) pointers.push_back(&r);
  const std::vector<FailureCluster> clusters = cluster_failures(pointers);
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0].resting_on.at("flipper side plates"), 3u);
  EXPECT_EQ(clusters[0].flippers_short.at("RB"), 2u);
  // 3 of 4 share the side plates (>= 60 %); no flipper state is shared by 60 %.
  EXPECT_EQ(clusters[0].description(),
            "tipped over onto its right, in traversing mode; flipper side plates touching in 3 "
            "of 4");
}

}  // namespace
}  // namespace crawlbench::analysis
