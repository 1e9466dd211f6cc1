#include "hx/bridge/rate_limiter.h"

#include <cmath>

namespace hx::bridge {

RateLimiter::RateLimiter(double max_rate_hz) : max_rate_hz_(max_rate_hz > 0.0 && std::isfinite(max_rate_hz) ? max_rate_hz : 0.0) {
  if (max_rate_hz_ > 0.0) period_ns_ = static_cast<int64_t>(std::llround(1e9 / max_rate_hz_));
}

bool RateLimiter::pass(int64_t now_ns) {
  if (period_ns_ <= 0) return true;
  if (!started_) {
    started_ = true;
    next_due_ns_ = now_ns + period_ns_;
    return true;
  }
  if (now_ns < next_due_ns_) return false;
  next_due_ns_ += period_ns_;
  if (next_due_ns_ <= now_ns) next_due_ns_ = now_ns + period_ns_;  // after a gap: no catch-up burst
  return true;
}

}  // namespace hx::bridge
