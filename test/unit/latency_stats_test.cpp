// The statistics of the performance probe (latency_stats.h): nearest-rank percentiles, missed
// periods of a periodic stream, CPU percentage, the timer floor.
#include <self_collision_avoidance/experiment/latency_stats.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

using namespace self_collision_avoidance;

TEST(LatencyStats, NearestRankOnOneToHundred)
{
  std::vector<double> samples;
  for (int i = 100; i >= 1; --i)  // unsorted on purpose
    samples.push_back(static_cast<double>(i));
  const LatencySummary s = summarizeLatencies(samples);
  EXPECT_EQ(s.count, 100u);
  EXPECT_EQ(s.p50, 50.0);
  EXPECT_EQ(s.p99, 99.0);
  EXPECT_EQ(s.max, 100.0);
}

TEST(LatencyStats, PercentilesAreSampleValuesAndOrdered)
{
  std::mt19937 rng(7);
  std::exponential_distribution<double> latency(1.0 / 80.0);
  std::vector<double> samples;
  for (int i = 0; i < 1001; ++i)
    samples.push_back(latency(rng));
  const LatencySummary s = summarizeLatencies(samples);
  EXPECT_LE(s.p50, s.p99);
  EXPECT_LE(s.p99, s.max);
  int below_p99 = 0;
  for (double x : samples)
    below_p99 += x <= s.p99;
  EXPECT_EQ(below_p99, 991);  // rank ceil(0.99 * 1001); distinct samples
}

TEST(LatencyStats, EmptyIsNaN)
{
  const LatencySummary s = summarizeLatencies({});
  EXPECT_EQ(s.count, 0u);
  EXPECT_TRUE(std::isnan(s.p50));
  EXPECT_TRUE(std::isnan(s.p99));
  EXPECT_TRUE(std::isnan(s.max));
  EXPECT_THROW(nearestRankPercentile({}, 50.0), std::invalid_argument);
  EXPECT_THROW(nearestRankPercentile({ 1.0 }, 0.0), std::invalid_argument);
}

TEST(PeriodMonitor, RegularStreamMissesNothing)
{
  PeriodMonitor m(0.001, 1.5);
  for (int i = 0; i < 1000; ++i)
    m.add(10.0 + 0.001 * i + (i % 2 ? 0.0002 : -0.0002));  // steps of 1.4 and 0.6 periods
  EXPECT_EQ(m.samples(), 1000);
  EXPECT_EQ(m.missed(), 0);
  EXPECT_EQ(m.repeats(), 0);
  EXPECT_NEAR(m.expectedPeriods(), 999.0, 1.0);
  EXPECT_EQ(m.missedPercent(), 0.0);
}

TEST(PeriodMonitor, LateThenOnTimeIsAMiss)
{
  // One element 0.6 periods late: the step to it is 1.6 periods (a deadline missed), the next
  // one 0.4.
  PeriodMonitor m(0.001, 1.5);
  m.add(0.000);
  m.add(0.001);
  m.add(0.0026);
  m.add(0.003);
  EXPECT_EQ(m.missed(), 1);
}

TEST(PeriodMonitor, GapsCountTheSkippedPeriods)
{
  PeriodMonitor m(0.001, 1.5);
  double t = 0.0;
  m.add(t);
  for (int i = 0; i < 99; ++i)
    m.add(t += 0.001);
  m.add(t += 0.002);  // one period skipped
  m.add(t += 0.005);  // four skipped
  m.add(t += 0.0016);  // just above the tolerance: one
  m.add(t);  // repeated stamp
  m.add(t += 0.001);
  EXPECT_EQ(m.missed(), 6);
  EXPECT_EQ(m.repeats(), 1);
  EXPECT_NEAR(m.largestStep(), 0.005, 1e-12);
  EXPECT_NEAR(m.missedPercent(), 100.0 * 6.0 / m.expectedPeriods(), 1e-9);
}

TEST(PeriodMonitor, LongGapsAreStallsCountedApart)
{
  PeriodMonitor m(0.001, 1.5, 10.0);
  double t = 0.0;
  m.add(t);
  m.add(t += 0.003);  // two missed, not a stall
  m.add(t += 0.009);  // eight missed, shorter than the stall tolerance
  m.add(t += 0.031);  // thirty missed in a stall
  m.add(t += 0.001);
  EXPECT_EQ(m.missed(), 40);
  EXPECT_EQ(m.stalls(), 1);
  EXPECT_EQ(m.missedInStalls(), 30);
  PeriodMonitor no_stalls(0.001, 1.5);  // by default no gap is a stall
  no_stalls.add(0.0);
  no_stalls.add(1.0);
  EXPECT_EQ(no_stalls.missed(), 999);
  EXPECT_EQ(no_stalls.stalls(), 0);
}

TEST(PeriodMonitor, RefusesBadArguments)
{
  EXPECT_THROW(PeriodMonitor(0.001, 1.5, 1.5), std::invalid_argument);
  EXPECT_THROW(PeriodMonitor(0.0, 1.5), std::invalid_argument);
  EXPECT_THROW(PeriodMonitor(0.001, 1.0), std::invalid_argument);
  EXPECT_THROW(PeriodMonitor(std::nan(""), 1.5), std::invalid_argument);
}

// The timer floor sleeps to every deadline (never wakes before one, so it cannot return early)
// and counts one wake-up per period; how late it wakes is the machine's, not asserted.
TEST(TimerFloor, WakesOncePerPeriodNeverBeforeTheDeadline)
{
  const double period = 0.001;
  const auto start = std::chrono::steady_clock::now();
  const TimerFloor floor = measureTimerFloor(period, 0.05, 1.5, 10.0);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(floor.wakeups.samples(), 50);
  EXPECT_EQ(floor.lateness.count, 50u);
  EXPECT_GE(elapsed, 50 * period);  // absolute deadlines: the last one is 50 periods after the start
  EXPECT_GE(floor.lateness.p50, 0.0);
  EXPECT_LE(floor.lateness.p50, floor.lateness.p99);
  EXPECT_LE(floor.lateness.p99, floor.lateness.max);
  EXPECT_LE(floor.wakeups.missed(), 50);
  EXPECT_GE(floor.wakeups.largestStep(), 0.0);
}

TEST(TimerFloor, RefusesBadArguments)
{
  EXPECT_THROW(measureTimerFloor(0.0, 1.0, 1.5, 10.0), std::invalid_argument);
  EXPECT_THROW(measureTimerFloor(0.001, 0.0005, 1.5, 10.0), std::invalid_argument);
  EXPECT_THROW(measureTimerFloor(0.001, 1.0, 1.0, 10.0), std::invalid_argument);
  EXPECT_THROW(measureTimerFloor(0.001, 1.0, 1.5, 1.5), std::invalid_argument);
}

TEST(CpuPercent, OfOneCore)
{
  EXPECT_DOUBLE_EQ(cpuPercent(1.5, 10.0), 15.0);
  EXPECT_DOUBLE_EQ(cpuPercent(20.0, 10.0), 200.0);  // two busy cores
  EXPECT_THROW(cpuPercent(1.0, 0.0), std::invalid_argument);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
