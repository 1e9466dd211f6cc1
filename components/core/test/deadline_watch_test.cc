// hx::DeadlineWatch (hx/core/deadline_watch.h): hand cases, and random
// arrivals and checks (seed 24) against the reference, DDS's rule itself:
// a miss at every `deadline` after a sample until the next one arrives.
#include "hx/core/deadline_watch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace hx {
namespace {

constexpr int64_t kMs = 1'000'000;

TEST(DeadlineWatch, CountsThePeriodsAGapSpansWhenTheNextSampleArrives) {
  DeadlineWatch w(2 * kMs);
  EXPECT_EQ(w.sample(10 * kMs), 0u);  // the first sample: nothing before it
  EXPECT_EQ(w.sample(11 * kMs), 0u);
  EXPECT_EQ(w.sample(13 * kMs), 1u);  // a 2 ms gap: one deadline passed
  EXPECT_EQ(w.sample(20 * kMs), 3u);  // 7 ms: at 15, 17 and 19
}

TEST(DeadlineWatch, ASilenceIsCountedAsItGoesOnAndNotAgainWhenSamplesReturn) {
  DeadlineWatch w(2 * kMs);
  EXPECT_EQ(w.check(100 * kMs), 0u) << "no sample yet: no writer to miss";
  w.sample(0 + 1 * kMs);
  EXPECT_EQ(w.check(2 * kMs), 0u);
  EXPECT_EQ(w.check(5 * kMs), 2u);   // at 3 and 5
  EXPECT_EQ(w.check(5 * kMs), 0u);   // counted once
  EXPECT_EQ(w.check(8 * kMs), 1u);   // at 7
  EXPECT_EQ(w.sample(10 * kMs), 1u); // at 9; 3, 5 and 7 already counted
  EXPECT_EQ(w.check(11 * kMs), 0u);
}

TEST(DeadlineWatch, WithoutADeadlineNothingIsCounted) {
  DeadlineWatch w(0);
  EXPECT_FALSE(w.watching());
  w.sample(1);
  EXPECT_EQ(w.sample(10'000 * kMs), 0u);
  EXPECT_EQ(w.check(20'000 * kMs), 0u);
}

TEST(DeadlineWatch, RandomArrivalsAndChecksCountWhatDdsWould) {
  std::mt19937_64 rng(24);
  for (int run = 0; run < 200; ++run) {
    const int64_t deadline = std::uniform_int_distribution<int64_t>(1, 5)(rng) * kMs / 2;
    DeadlineWatch w(deadline);
    std::vector<int64_t> samples;
    int64_t t = std::uniform_int_distribution<int64_t>(1, kMs)(rng);
    uint64_t counted = 0;
    for (int i = 0; i < 500; ++i) {
      // Mostly on time, sometimes late, now and then a long silence.
      const double u = std::uniform_real_distribution<double>(0, 1)(rng);
      const int64_t gap = u < 0.8 ? std::uniform_int_distribution<int64_t>(1, deadline)(rng)
                          : u < 0.97 ? std::uniform_int_distribution<int64_t>(deadline, 4 * deadline)(rng)
                                     : std::uniform_int_distribution<int64_t>(4 * deadline, 50 * deadline)(rng);
      // Checks fall inside the gap at random.
      const int checks = std::uniform_int_distribution<int>(0, 3)(rng);
      std::vector<int64_t> at;
      for (int c = 0; c < checks; ++c) at.push_back(t + std::uniform_int_distribution<int64_t>(0, gap - 1)(rng));
      std::sort(at.begin(), at.end());
      for (int64_t c : at)
        if (!samples.empty()) counted += w.check(c);
      t += gap;
      samples.push_back(t);
      counted += w.sample(t);
    }
    // The reference: DDS fires at s + k * deadline for k = 1, 2, ... while
    // the next sample has not arrived (strictly before it).
    uint64_t expected = 0;
    for (std::size_t i = 1; i < samples.size(); ++i)
      for (int64_t miss = samples[i - 1] + deadline; miss <= samples[i]; miss += deadline) ++expected;
    ASSERT_EQ(counted, expected) << "run " << run << ", deadline " << deadline;
  }
}

}  // namespace
}  // namespace hx
