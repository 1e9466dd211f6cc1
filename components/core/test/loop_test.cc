// Checks the loop statistics: histogram percentiles, deadline arithmetic,
// and a real FixedRateLoop counting cycles and stopping on request.
#include <gtest/gtest.h>

#include <thread>

#include "hx/core/clock.h"
#include "hx/core/histogram.h"
#include "hx/core/loop.h"

namespace hx {
namespace {

TEST(DurationHistogram, PercentilesOfHandComputedSamples) {
  DurationHistogram h;
  DurationHistogram::Snapshot empty, snap;
  h.snapshot(empty);
  // 100 samples: 1..100 µs (each lands in the bucket [k, k+1) µs).
  for (int us = 1; us <= 100; ++us) h.record(int64_t{us} * 1000 + 500);
  h.snapshot(snap);
  EXPECT_EQ(DurationHistogram::count(snap, empty), 100u);
  EXPECT_DOUBLE_EQ(DurationHistogram::percentile_us(snap, empty, 0.50), 51.0);  // 50th sample: 50.5 µs
  EXPECT_DOUBLE_EQ(DurationHistogram::percentile_us(snap, empty, 0.99), 100.0);
  EXPECT_DOUBLE_EQ(DurationHistogram::percentile_us(snap, empty, 1.00), 101.0);
  EXPECT_EQ(snap.max_ns, 100'500);
}

TEST(DurationHistogram, WindowsSubtractEarlierSamples) {
  DurationHistogram h;
  DurationHistogram::Snapshot a, b;
  for (int i = 0; i < 1000; ++i) h.record(900'000);  // 900 µs, before the window
  h.snapshot(a);
  for (int i = 0; i < 10; ++i) h.record(2'000);       // 2 µs, in the window
  h.snapshot(b);
  EXPECT_EQ(DurationHistogram::count(b, a), 10u);
  EXPECT_DOUBLE_EQ(DurationHistogram::percentile_us(b, a, 0.99), 3.0);
}

TEST(DurationHistogram, CoarseAndOverflowBuckets) {
  EXPECT_EQ(DurationHistogram::bucket_of(-5), 0);
  EXPECT_EQ(DurationHistogram::bucket_of(999'999), 999);
  EXPECT_EQ(DurationHistogram::bucket_of(1'000'000), 1000);
  EXPECT_DOUBLE_EQ(DurationHistogram::bucket_upper_us(DurationHistogram::bucket_of(2'345'000)), 2400.0);
  EXPECT_EQ(DurationHistogram::bucket_of(int64_t{5} * 1'000'000'000), DurationHistogram::kBucketCount - 1);
}

TEST(LoopSchedule, OnTimeCyclesMissNothing) {
  LoopSchedule s(1'000'000, 0);
  EXPECT_EQ(s.advance(400'000), 0u);
  EXPECT_EQ(s.next_deadline_ns(), 1'000'000);
  EXPECT_EQ(s.advance(1'999'999), 0u);
  EXPECT_EQ(s.next_deadline_ns(), 2'000'000);
}

TEST(LoopSchedule, OverrunSkipsPassedDeadlinesAndCountsThem) {
  LoopSchedule s(1'000'000, 0);
  // Work of the cycle at t=0 ends at 3.5 ms: deadlines 1, 2 and 3 ms are gone.
  EXPECT_EQ(s.advance(3'500'000), 3u);
  EXPECT_EQ(s.next_deadline_ns(), 4'000'000);
  EXPECT_EQ(s.advance(4'100'000), 0u);
  EXPECT_EQ(s.next_deadline_ns(), 5'000'000);
}

TEST(FixedRateLoop, RunsAtItsRateAndStops) {
  LoopStatistics stats;
  std::atomic<bool> stop{false};
  FixedRateLoop loop(2'000'000, stats);  // 500 Hz
  const int64_t start = monotonic_ns();
  int cycles = 0;
  while (loop.wait_next(stop)) {
    if (++cycles == 50) stop = true;
  }
  const double elapsed_ms = (monotonic_ns() - start) * 1e-6;
  EXPECT_EQ(cycles, 50);
  // The stop flag is seen before the 51st sleep: 50 cycles, the first at once
  // and 49 after a sleep to an absolute deadline 2 ms apart.
  EXPECT_EQ(stats.cycles.load(), 50u);
  EXPECT_GE(elapsed_ms, 98.0);
  DurationHistogram::Snapshot none, snap;
  stats.jitter.snapshot(snap);
  EXPECT_EQ(DurationHistogram::count(snap, none), 49u);
}

TEST(FixedRateLoop, CountsAnOverrunAsDeadlineMisses) {
  LoopStatistics stats;
  std::atomic<bool> stop{false};
  FixedRateLoop loop(1'000'000, stats);
  int cycles = 0;
  while (loop.wait_next(stop)) {
    if (cycles == 1) std::this_thread::sleep_for(std::chrono::microseconds(3'500));
    if (++cycles == 4) stop = true;
  }
  EXPECT_GE(stats.deadline_misses.load(), 3u);
}

TEST(FixedRateLoop, StopFlagInterruptsALongSleep) {
  LoopStatistics stats;
  std::atomic<bool> stop{false};
  FixedRateLoop loop(10'000'000'000, stats);  // 0.1 Hz
  ASSERT_TRUE(loop.wait_next(stop));           // first cycle runs at once
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    stop = true;
  });
  const int64_t start = monotonic_ns();
  EXPECT_FALSE(loop.wait_next(stop));
  stopper.join();
  EXPECT_LT((monotonic_ns() - start) * 1e-6, 100.0);  // the stop check runs every 50 ms
}

}  // namespace
}  // namespace hx
