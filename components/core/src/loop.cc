#include "hx/core/loop.h"

#include <algorithm>
#include <cerrno>

#include <sys/prctl.h>

#include "hx/core/clock.h"

namespace hx {

bool use_precise_timers() { return prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL) == 0; }

FixedRateLoop::FixedRateLoop(int64_t period_ns, LoopStatistics& statistics)
    : schedule_(period_ns, monotonic_ns()), statistics_(statistics) {}

bool FixedRateLoop::wait_next(const std::atomic<bool>& stop) {
  if (first_) {
    // The first cycle runs at once; its deadline is the start time.
    first_ = false;
    use_precise_timers();
    cycle_deadline_ns_ = schedule_.next_deadline_ns();
    statistics_.cycles.fetch_add(1, std::memory_order_relaxed);
    return !stop.load(std::memory_order_relaxed);
  }
  const uint64_t missed = schedule_.advance(monotonic_ns());
  if (missed > 0) statistics_.deadline_misses.fetch_add(missed, std::memory_order_relaxed);
  const int64_t deadline = schedule_.next_deadline_ns();
  constexpr int64_t kStopCheckNs = 50'000'000;
  while (true) {
    if (stop.load(std::memory_order_relaxed)) return false;
    const int64_t now = monotonic_ns();
    if (now >= deadline) break;
    const timespec until = to_timespec(std::min(deadline, now + kStopCheckNs));
    const int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &until, nullptr);
    if (rc != 0 && rc != EINTR) break;
  }
  const int64_t woke = monotonic_ns();
  statistics_.jitter.record(woke - deadline);
  statistics_.cycles.fetch_add(1, std::memory_order_relaxed);
  cycle_deadline_ns_ = deadline;
  return !stop.load(std::memory_order_relaxed);
}

}  // namespace hx
