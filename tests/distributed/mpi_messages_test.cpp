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

}  // namespace
}  // namespace crawlbench::distributed
