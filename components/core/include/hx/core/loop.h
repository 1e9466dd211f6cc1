// A fixed-rate loop on absolute deadlines (clock_nanosleep, CLOCK_MONOTONIC)
// that measures its wake-up jitter and counts deadline misses.
//
//   hx::LoopStatistics stats;
//   hx::FixedRateLoop loop(1'000'000, stats);   // 1 kHz
//   while (loop.wait_next(stop_flag)) { read(); compute(); write(); }
//
// Definitions (also in ComponentStatus):
//   jitter        = wake-up time − the cycle's absolute deadline (≥ 0)
//   deadline miss = a cycle whose work ran past the next deadline; the loop
//                   then skips the deadlines already passed (no burst of
//                   catch-up cycles) and counts each skipped period as a miss.
//
// The loop thread's timer slack is set to 1 ns on its first cycle
// (use_precise_timers): Linux otherwise lets a normal-priority sleep end up
// to 50 us late, which was most of the jitter measured here.
#pragma once

#include <atomic>
#include <cstdint>

#include "hx/core/histogram.h"

namespace hx {

/// Sets the calling thread's timer slack to 1 ns (prctl PR_SET_TIMERSLACK), so
/// that clock_nanosleep wakes as close to its deadline as the scheduler can.
/// The default slack of a normal-priority thread is 50 us. Returns false if
/// the kernel refuses (the slack is then unchanged).
bool use_precise_timers();

struct LoopStatistics {
  std::atomic<uint64_t> cycles{0};
  std::atomic<uint64_t> deadline_misses{0};
  DurationHistogram jitter;
};

/// The deadline arithmetic of FixedRateLoop, free of clocks (unit-tested).
class LoopSchedule {
 public:
  LoopSchedule(int64_t period_ns, int64_t start_ns) : period_ns_(period_ns), next_deadline_ns_(start_ns) {}

  /// Advances to the next deadline after a cycle that finished at `now_ns`.
  /// Returns the number of deadlines missed (0 when on time).
  uint64_t advance(int64_t now_ns) {
    next_deadline_ns_ += period_ns_;
    if (now_ns <= next_deadline_ns_) return 0;
    const uint64_t missed = static_cast<uint64_t>((now_ns - next_deadline_ns_) / period_ns_) + 1;
    next_deadline_ns_ += static_cast<int64_t>(missed) * period_ns_;
    return missed;
  }
  int64_t next_deadline_ns() const { return next_deadline_ns_; }
  int64_t period_ns() const { return period_ns_; }

 private:
  int64_t period_ns_;
  int64_t next_deadline_ns_;
};

class FixedRateLoop {
 public:
  FixedRateLoop(int64_t period_ns, LoopStatistics& statistics);

  /// Sleeps until the next absolute deadline. Returns false, without
  /// sleeping further, once `stop` is set (checked at least every 50 ms).
  bool wait_next(const std::atomic<bool>& stop);

  int64_t period_ns() const { return schedule_.period_ns(); }
  /// The deadline of the cycle now running (CLOCK_MONOTONIC ns).
  int64_t cycle_deadline_ns() const { return cycle_deadline_ns_; }

 private:
  LoopSchedule schedule_;
  LoopStatistics& statistics_;
  int64_t cycle_deadline_ns_ = 0;
  bool first_ = true;
};

}  // namespace hx
