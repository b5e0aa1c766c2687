// The controller compute block of a record (issue 22): tick percentiles, the calibration, the
// record's JSON and reading it back, and the clocks it is measured with. Timing here is only
// checked for sense (positive, finite, CPU time growing with work), never against a speed.

#include "batch/compute.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>

#include "batch/records.hpp"

namespace crawlbench::batch {
namespace {

using nlohmann::json;

TEST(TickTimer, PercentilesOverTheTicksInMicroseconds) {
  TickTimer timer;
  EXPECT_FALSE(timer.summary({400, 410}, false, 1.0).has_value());  // no tick, no block
  // 1..100 ms of CPU, wall = 2 x CPU.
  for (int i = 1; i <= 100; ++i) timer.add(1e-3 * i, 2e-3 * i);
  const std::optional<ControllerCompute> c = timer.summary({400, 410}, true, 2.5);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->ticks, 100u);
  // Hyndman-Fan 7: p50 of 1..100 = 50.5, p99 = 99.01.
  EXPECT_NEAR(c->tick_cpu.p50_us, 50500.0, 1e-6);
  EXPECT_NEAR(c->tick_cpu.p99_us, 99010.0, 1e-6);
  EXPECT_NEAR(c->tick_cpu.max_us, 100000.0, 1e-6);
  EXPECT_NEAR(c->tick_wall.p50_us, 101000.0, 1e-6);
  EXPECT_TRUE(c->includes_child_cpu);
  EXPECT_DOUBLE_EQ(c->calibration.cpu_us, 400.0);
  EXPECT_DOUBLE_EQ(c->trial_cpu_s, 2.5);
}

TEST(ComputeRecord, RoundTripsThroughTheRecordAndIsIgnoredByComparisons) {
  TickTimer timer;
  for (int i = 1; i <= 10; ++i) timer.add(1e-4 * i, 1e-4 * i);
  json record = {{"trial_id", "a#0"},
                 {"compute", compute_json(timer.summary({200, 250}, false, 0.5))}};
  const std::optional<TrialCompute> c = trial_compute(record);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->tick_cpu_p50_us, 550.0, 1e-9);
  EXPECT_DOUBLE_EQ(c->calibration_cpu_us, 200.0);
  EXPECT_DOUBLE_EQ(c->calibration_wall_us, 250.0);
  EXPECT_DOUBLE_EQ(c->trial_cpu_s, 0.5);
  // Normalised: on the reference machine, 550 x reference / 200.
  EXPECT_NEAR(c->normalised(c->tick_cpu_p50_us), 550.0 * kReferenceCalibrationUs / 200.0, 1e-9);
  EXPECT_FALSE(without_wall_time(record).contains("compute"));
  // Null (no tick ran), absent, or malformed: no figures.
  EXPECT_FALSE(trial_compute(json{{"compute", nullptr}}).has_value());
  EXPECT_FALSE(trial_compute(json::object()).has_value());
  record["compute"]["calibration_cpu_us"] = 0.0;
  EXPECT_FALSE(trial_compute(record).has_value());
  record["compute"]["calibration_cpu_us"] = "fast";
  EXPECT_FALSE(trial_compute(record).has_value());
}

TEST(ComputeRecord, TrialsCsvHasTheTickColumns) {
  TickTimer timer;
  timer.add(1e-3, 2e-3);
  const json record = {{"trial_id", "a#0"},
                       {"scenario", "a"},
                       {"compute", compute_json(timer.summary({500, 500}, false, 0.1))}};
  // 1000 us on a worker whose calibration took 500 us: 1000 x reference / 500 normalised.
  const std::string normalised = json(1000.0 * kReferenceCalibrationUs / 500.0).dump();
  const std::string csv = records_csv({record});
  EXPECT_NE(csv.find("tick_cpu_p50_us,tick_cpu_p99_us,tick_cpu_max_us,tick_wall_p99_us,"
                     "tick_cpu_p50_norm_us,tick_cpu_p99_norm_us"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find(",1000.0,1000.0,1000.0,2000.0," + normalised + "," + normalised + "\n"),
            std::string::npos)
      << csv;
}

TEST(Calibration, IsPositiveAndSampledEveryFewTicks) {
  const Calibration a = measure_calibration(5);
  EXPECT_GT(a.cpu_us, 0.0);
  EXPECT_GT(a.wall_us, 0.0);
  EXPECT_TRUE(std::isfinite(a.cpu_us) && std::isfinite(a.wall_us));
  CalibrationSampler sampler(3, 4);
  EXPECT_EQ(sampler.repetitions(), 3u);
  for (int tick = 0; tick < 10; ++tick) sampler.after_tick();
  EXPECT_EQ(sampler.repetitions(), 5u);  // after ticks 4 and 8
  EXPECT_GT(sampler.result().cpu_us, 0.0);
}

TEST(ComputeClocks, ThreadAndProcessCpuTimeGrowWithWork) {
  const double t0 = thread_cpu_s();
  const std::optional<double> p0 = process_cpu_s(::getpid());
  ASSERT_TRUE(p0.has_value());
  volatile double sink = 0.0;
  for (int i = 0; i < 20'000'000; ++i) sink = sink + std::sqrt(static_cast<double>(i));
  EXPECT_GT(thread_cpu_s(), t0);
  EXPECT_GT(*process_cpu_s(::getpid()), *p0);
  EXPECT_FALSE(process_cpu_s(-1).has_value());
}

}  // namespace
}  // namespace crawlbench::batch
