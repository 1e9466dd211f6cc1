// Per-subscription downsampling of hx bridge (docs/bridge.md, "maxRateHz"):
// passes at most `max_rate_hz` samples per second of a faster stream, spaced
// as evenly as the input allows. No DDS, no clock of its own: the caller
// gives each sample's time, so tests drive it with hand-made times.
//
//   RateLimiter limiter(60.0);
//   if (limiter.pass(now_ns)) send(sample);
//
// The next due time advances by one period from the last due time (not from
// the sample that passed), so a 1 kHz input gives 60.0 Hz on average, not
// 1000 / ceil(1000 / 60) = 58.8 Hz. After a gap longer than a period the
// schedule restarts from the sample that ends it (no burst to catch up).
#pragma once

#include <cstdint>

namespace hx::bridge {

class RateLimiter {
 public:
  /// max_rate_hz <= 0: every sample passes.
  explicit RateLimiter(double max_rate_hz = 0.0);
  /// Whether the sample received at `now_ns` (any monotonic clock) is sent.
  bool pass(int64_t now_ns);
  double max_rate_hz() const { return max_rate_hz_; }

 private:
  double max_rate_hz_ = 0.0;
  int64_t period_ns_ = 0;
  int64_t next_due_ns_ = 0;
  bool started_ = false;
};

}  // namespace hx::bridge
