// A finished trial as it travels between MPI ranks, without MPI: what encode_result writes,
// decode_result reads back exactly (record and trajectory), a cancelled trial stays one, and a
// message it did not write is refused.
#include "distributed/mpi_messages.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "batch/records.hpp"

namespace crawlbench::distributed {
namespace {

TEST(MpiMessages, AFinishedTrialTravelsWithItsRecordAndTrajectoryUnchanged) {
  batch::TrialRef ref;
  ref.scenario = 3;
  ref.index = 18446744073709551615u;
  batch::FinishedTrial done;
  done.record = {{"trial_id", "step#7"}, {"outcome", "success"}, {"metrics", {{"x", 0.1}}}};
  batch::TrajectoryRow row;
  row.time_s = 0.05;
  row.p_WR = core::Vec3(1.0 / 3.0, 0.0, 0.25);
  row.mode = "traversing";
  done.trajectory = {row, row};
  done.trajectory[1].time_s = 0.1;
  const DecodedResult r = decode_result(encode_result(ref, done));
  EXPECT_EQ(r.scenario, 3u);
  EXPECT_EQ(r.index, ref.index);
  ASSERT_TRUE(r.done.has_value());
  EXPECT_EQ(batch::record_line(r.done->record), batch::record_line(done.record));
  ASSERT_EQ(r.done->trajectory.size(), 2u);
  EXPECT_EQ(r.done->trajectory[0].p_WR.x(), 1.0 / 3.0);  // bit for bit
  EXPECT_EQ(r.done->trajectory[1].time_s, 0.1);
  EXPECT_EQ(r.done->trajectory[0].mode, "traversing");
}

TEST(MpiMessages, ACancelledTrialHasNoRecordAndAnUnrecordedTrajectoryStaysEmpty) {
  batch::TrialRef ref;
  ref.scenario = 0;
  ref.index = 5;
  const DecodedResult cancelled = decode_result(encode_result(ref, std::nullopt));
  EXPECT_EQ(cancelled.index, 5u);
  EXPECT_FALSE(cancelled.done.has_value());
  batch::FinishedTrial done;
  done.record = {{"trial_id", "a#5"}};
  const DecodedResult plain = decode_result(encode_result(ref, done));
  ASSERT_TRUE(plain.done.has_value());
  EXPECT_TRUE(plain.done->trajectory.empty());
}

TEST(MpiMessages, AMessageItDidNotWriteIsRefused) {
  EXPECT_THROW(decode_result("no newline"), std::runtime_error);
  EXPECT_THROW(decode_result("1 2\n{\"record\": 1}"), std::runtime_error);  // record cut short
}

TEST(MpiMessages, AnAssignmentCarriesEachTrialAndItsSearchedValuesExactly) {
  batch::SuiteSpec suite;
  suite.scenarios.resize(2);
  suite.scenarios[0].name = "flat";
  suite.scenarios[1].name = "step";
  batch::TrialRef plain{0, 4, "flat#4", {}};
  batch::TrialRef searched{1, 18446744073709551615u, "step#18446744073709551615", {}};
  searched.overrides = {{"terrain.height_m", 0.1 + 0.2}, {"start.yaw_deg", -1.0 / 3.0}};
  const std::vector<batch::TrialRef> back =
      decode_assignment(encode_assignment({plain, searched}), suite);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].id, "flat#4");
  EXPECT_TRUE(back[0].overrides.empty());
  EXPECT_EQ(back[1].index, searched.index);
  EXPECT_EQ(back[1].id, searched.id);
  ASSERT_EQ(back[1].overrides.size(), 2u);
  EXPECT_EQ(back[1].overrides[0].key_path, "terrain.height_m");
  EXPECT_EQ(back[1].overrides[0].value, 0.1 + 0.2);  // bit for bit
  EXPECT_EQ(back[1].overrides[1].value, -1.0 / 3.0);
  EXPECT_TRUE(decode_assignment(encode_assignment({}), suite).empty());
  EXPECT_THROW(decode_assignment("2 0\n", suite), std::runtime_error);  // no scenario 2
  EXPECT_THROW(decode_assignment("1 0 terrain.height_m\n", suite), std::runtime_error);
  EXPECT_THROW(decode_assignment("x\n", suite), std::runtime_error);
}

}  // namespace
}  // namespace crawlbench::distributed
