#include "hx/core/histogram.h"

#include <algorithm>
#include <cmath>

namespace hx {

int DurationHistogram::bucket_of(int64_t duration_ns) {
  if (duration_ns < 0) duration_ns = 0;
  const int64_t us = duration_ns / 1000;
  if (us < kFineBuckets) return static_cast<int>(us);
  const int64_t coarse = (us - kFineBuckets) / 100;
  if (coarse < kCoarseBuckets) return kFineBuckets + static_cast<int>(coarse);
  return kBucketCount - 1;
}

double DurationHistogram::bucket_upper_us(int bucket) {
  if (bucket < kFineBuckets) return bucket + 1.0;
  if (bucket < kFineBuckets + kCoarseBuckets) return kFineBuckets + (bucket - kFineBuckets + 1) * 100.0;
  return INFINITY;
}

void DurationHistogram::record(int64_t duration_ns) {
  counts_[bucket_of(duration_ns)].fetch_add(1, std::memory_order_relaxed);
  total_.fetch_add(1, std::memory_order_relaxed);
  int64_t seen = max_ns_.load(std::memory_order_relaxed);
  while (duration_ns > seen && !max_ns_.compare_exchange_weak(seen, duration_ns, std::memory_order_relaxed)) {
  }
}

void DurationHistogram::snapshot(Snapshot& out) const {
  out.total = 0;
  for (int i = 0; i < kBucketCount; ++i) {
    out.counts[i] = counts_[i].load(std::memory_order_relaxed);
    out.total += out.counts[i];
  }
  out.max_ns = max_ns_.load(std::memory_order_relaxed);
}

void DurationHistogram::reset() {
  for (auto& c : counts_) c.store(0, std::memory_order_relaxed);
  total_.store(0, std::memory_order_relaxed);
  max_ns_.store(0, std::memory_order_relaxed);
}

double DurationHistogram::percentile_us(const Snapshot& now, const Snapshot& before, double p) {
  const uint64_t n = now.total - before.total;
  if (n == 0) return 0.0;
  p = std::clamp(p, 0.0, 1.0);
  // Smallest bucket whose cumulative count reaches ceil(p * n) (at least 1).
  const uint64_t rank = std::max<uint64_t>(1, static_cast<uint64_t>(std::ceil(p * static_cast<double>(n))));
  uint64_t cumulative = 0;
  for (int i = 0; i < kBucketCount; ++i) {
    cumulative += now.counts[i] - before.counts[i];
    if (cumulative >= rank) return bucket_upper_us(i);
  }
  return bucket_upper_us(kBucketCount - 1);
}

}  // namespace hx
