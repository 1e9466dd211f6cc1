// A topic's deadline, watched by hx instead of by DDS.
//
// control_fast and control_slow carry no DDS deadline or liveliness QoS
// (config/dds/hx_profiles.xml): in Fast DDS 2.9 each sample restarts a
// deadline timer on the writer and on every reader, and asserts the
// writer's liveliness, and every restart wakes the participant's event
// thread. At 1 kHz that was a quarter of a round trip: hx_probe's p50 fell
// from 1.3-1.6x the bare Fast DDS pair to ~1.0x without them
// (docs/performance.md, "The hop"). A reader counts the deadline itself:
// the periods a gap between two samples spans when the second arrives (one
// subtraction), and a silence that goes on when the node's status thread
// looks (1 Hz). The counts are those DDS gives: one per deadline period
// without a sample.
//
//   DeadlineWatch watch(2'000'000);
//   missed += watch.sample(now);   // each sample (the middleware's thread)
//   missed += watch.check(now);    // now and then (another thread)
#pragma once

#include <cstdint>
#include <mutex>

namespace hx {

class DeadlineWatch {
 public:
  /// deadline_ns <= 0: nothing is watched (every call returns 0).
  explicit DeadlineWatch(int64_t deadline_ns = 0) : deadline_ns_(deadline_ns) {}

  int64_t deadline_ns() const { return deadline_ns_; }
  bool watching() const { return deadline_ns_ > 0; }

  /// A sample arrived at `now_ns`: the deadline periods missed since the
  /// previous sample that check() has not counted yet.
  uint64_t sample(int64_t now_ns) {
    if (!watching()) return 0;
    std::lock_guard<std::mutex> lock(mutex_);
    const uint64_t missed = periods_since_last(now_ns);
    last_ns_ = now_ns;
    const uint64_t fresh = missed > counted_ ? missed - counted_ : 0;
    counted_ = 0;
    return fresh;
  }
  /// No sample needed: the periods of the silence since the last sample up
  /// to `now_ns` not counted yet (0 before the first sample).
  uint64_t check(int64_t now_ns) {
    if (!watching()) return 0;
    std::lock_guard<std::mutex> lock(mutex_);
    const uint64_t missed = periods_since_last(now_ns);
    const uint64_t fresh = missed > counted_ ? missed - counted_ : 0;
    counted_ = missed > counted_ ? missed : counted_;
    return fresh;
  }
  /// CLOCK_MONOTONIC of the last sample (0: none yet).
  int64_t last_sample_ns() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_ns_;
  }

 private:
  uint64_t periods_since_last(int64_t now_ns) const {
    if (last_ns_ == 0 || now_ns <= last_ns_) return 0;
    return static_cast<uint64_t>((now_ns - last_ns_) / deadline_ns_);
  }

  const int64_t deadline_ns_;
  mutable std::mutex mutex_;  // one sample thread and one checking thread, briefly
  int64_t last_ns_ = 0;
  uint64_t counted_ = 0;  // periods of the current silence already returned by check()
};

}  // namespace hx
