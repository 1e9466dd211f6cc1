// A fixed-memory, lock-free histogram of durations (jitter, latency).
//
// record() is one relaxed atomic increment: safe to call from a 1 kHz loop
// while another thread takes snapshots. Percentiles come from the difference
// of two snapshots, i.e. over a window (the status thread uses 1 s windows).
// Resolution: 1 µs up to 1 ms, 100 µs up to 100 ms, one overflow bucket.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

namespace hx {

class DurationHistogram {
 public:
  static constexpr int kFineBuckets = 1000;     // [0, 1 ms) in 1 µs steps
  static constexpr int kCoarseBuckets = 990;    // [1 ms, 100 ms) in 100 µs steps
  static constexpr int kBucketCount = kFineBuckets + kCoarseBuckets + 1;

  struct Snapshot {
    std::array<uint64_t, kBucketCount> counts{};
    uint64_t total = 0;
    int64_t max_ns = 0;
  };

  void record(int64_t duration_ns);
  void snapshot(Snapshot& out) const;
  void reset();

  /// Percentile p in [0, 1] of the samples recorded between `before` and
  /// `now`, in µs (upper edge of the bucket). 0 when the window is empty.
  static double percentile_us(const Snapshot& now, const Snapshot& before, double p);
  static uint64_t count(const Snapshot& now, const Snapshot& before) { return now.total - before.total; }

  static int bucket_of(int64_t duration_ns);
  static double bucket_upper_us(int bucket);

 private:
  std::array<std::atomic<uint64_t>, kBucketCount> counts_{};
  std::atomic<uint64_t> total_{0};
  std::atomic<int64_t> max_ns_{0};
};

}  // namespace hx
