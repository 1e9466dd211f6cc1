// Checks the node figures: counters count, gauges hold the last value, the
// set keeps creation order and stable references, and concurrent increments
// from several threads lose nothing.
#include <gtest/gtest.h>

#include <thread>
#include <utility>
#include <vector>

#include "hx/core/metrics.h"

namespace hx {
namespace {

std::vector<std::pair<std::string, double>> values_of(const MetricSet& set) {
  std::vector<std::pair<std::string, double>> out;
  set.for_each([&](const std::string& name, double value) { out.emplace_back(name, value); });
  return out;
}

TEST(Counter, IncrementsByOneOrByACountAndSetsACopiedCount) {
  Counter c;
  EXPECT_EQ(c.value(), 0u);
  c.increment();
  c.increment();
  c.increment(5);
  EXPECT_EQ(c.value(), 7u);
  c.set(42);
  EXPECT_EQ(c.value(), 42u);
  c.increment();
  EXPECT_EQ(c.value(), 43u);
}

TEST(Gauge, HoldsTheLastValueSet) {
  Gauge g;
  EXPECT_EQ(g.value(), 0.0);
  g.set(1.5);
  g.set(-0.25);
  EXPECT_EQ(g.value(), -0.25);
}

TEST(MetricSet, VisitsInCreationOrderWithCountersAsDoubles) {
  MetricSet set;
  Counter& accepted = set.counter("accepted");
  Gauge& x = set.gauge("x_m");
  Counter& timeouts = set.counter("timeouts");
  accepted.increment(3);
  x.set(0.125);
  timeouts.set(9);
  const auto values = values_of(set);
  ASSERT_EQ(values.size(), 3u);
  EXPECT_EQ(values[0], std::make_pair(std::string("accepted"), 3.0));
  EXPECT_EQ(values[1], std::make_pair(std::string("x_m"), 0.125));
  EXPECT_EQ(values[2], std::make_pair(std::string("timeouts"), 9.0));
  EXPECT_EQ(set.size(), 3u);
}

TEST(MetricSet, ReferencesStayValidAsMoreAreMade) {
  MetricSet set;
  Counter& first = set.counter("first");
  Gauge& first_gauge = set.gauge("first_gauge");
  for (int i = 0; i < 1000; ++i) {
    set.counter("c" + std::to_string(i));
    set.gauge("g" + std::to_string(i));
  }
  first.increment();
  first_gauge.set(2.0);
  const auto values = values_of(set);
  EXPECT_EQ(values[0].second, 1.0);
  EXPECT_EQ(values[1].second, 2.0);
}

TEST(Counter, ConcurrentIncrementsLoseNothing) {
  Counter c;
  constexpr int kThreads = 4;
  constexpr int kEach = 100'000;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&c] {
      for (int i = 0; i < kEach; ++i) c.increment();
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(c.value(), uint64_t{kThreads} * kEach);
}

}  // namespace
}  // namespace hx
