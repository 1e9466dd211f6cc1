// The replay schedule: absolute deadlines from recorded log times and the
// rate (hand-computed cases, then random ones against long-double arithmetic),
// topic selection by globs, timing-error percentiles against a plain sort, and
// wait_until never returning early.
#include <gtest/gtest.h>

#include <time.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <thread>

#include "hx/recorder/mcap_writer.h"
#include "hx/recorder/replay.h"

namespace hx::recorder {
namespace {

int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

TEST(ReplaySchedule, HandComputedDeadlines) {
  const ReplaySchedule normal(5'000'000'000, 100, 1.0);
  EXPECT_EQ(normal.deadline_ns(5'000'000'000), 100);
  EXPECT_EQ(normal.deadline_ns(5'001'000'000), 1'000'100);
  EXPECT_EQ(normal.deadline_ns(4'000'000'000), 100);  // before the first: at once
  const ReplaySchedule fast(0, 0, 2.0);
  EXPECT_EQ(fast.deadline_ns(1'000'000), 500'000);
  const ReplaySchedule slow(0, 10, 0.5);
  EXPECT_EQ(slow.deadline_ns(1'000'000), 2'000'010);
  ReplaySchedule again(0, 0, 1.0);
  again.restart(777);
  EXPECT_EQ(again.deadline_ns(3), 780);
  EXPECT_THROW(ReplaySchedule(0, 0, 0.0), std::invalid_argument);
  EXPECT_THROW(ReplaySchedule(0, 0, -1.0), std::invalid_argument);
  EXPECT_THROW(ReplaySchedule(0, 0, NAN), std::invalid_argument);
}

TEST(ReplaySchedule, RandomDeadlinesMatchLongDoubleArithmetic) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> rate(0.1, 20.0);
  for (int i = 0; i < 10000; ++i) {
    const uint64_t first = rng() % (uint64_t{1} << 62);
    const uint64_t offset = rng() % (uint64_t{3600} * 1'000'000'000);  // up to an hour
    const int64_t start = static_cast<int64_t>(rng() % (uint64_t{1} << 50));
    const double r = i % 3 == 0 ? 1.0 : rate(rng);
    const ReplaySchedule s(first, start, r);
    const long double expected = static_cast<long double>(start) + static_cast<long double>(offset) / r;
    EXPECT_NEAR(static_cast<long double>(s.deadline_ns(first + offset)), expected, 1.0L) << i;
  }
}

TEST(ReplaySchedule, RebaseMakesTheMessageDueThenAndLaterOnesAtTheNewRate) {
  ReplaySchedule schedule(1'000'000'000, 5'000, 1.0);
  EXPECT_EQ(schedule.deadline_ns(1'500'000'000), 500'005'000);
  // Paused at log 1.5 s, resumed at monotonic 9 s at twice the speed.
  schedule.rebase(1'500'000'000, 9'000'000'000, 2.0);
  EXPECT_EQ(schedule.deadline_ns(1'500'000'000), 9'000'000'000);
  EXPECT_EQ(schedule.deadline_ns(2'500'000'000), 9'500'000'000);
  EXPECT_DOUBLE_EQ(schedule.rate(), 2.0);
  EXPECT_THROW(schedule.rebase(0, 0, 0.0), std::invalid_argument);
  EXPECT_THROW(schedule.rebase(0, 0, std::nan("")), std::invalid_argument);
}

TEST(ReplayRequests, KeysMapToRequestsAndTicketsFollowThePostingOrder) {
  using K = ReplayRequest::Kind;
  EXPECT_EQ(request_for_key(' ', 3.0, 1.0)->kind, K::kToggle);
  EXPECT_EQ(request_for_key('.', 3.0, 1.0)->kind, K::kStepMessage);
  EXPECT_EQ(request_for_key('s', 3.0, 1.0)->kind, K::kStepPeriod);
  EXPECT_EQ(request_for_key('+', 3.0, 1.0)->value, 2.0);
  EXPECT_EQ(request_for_key('-', 3.0, 0.002)->value, 0.001);  // never below the slowest rate
  EXPECT_EQ(request_for_key(']', 3.0, 1.0)->value, 4.0);
  EXPECT_EQ(request_for_key('[', 0.5, 1.0)->value, 0.0);  // never before the start
  EXPECT_EQ(request_for_key('}', 3.0, 1.0)->value, 13.0);
  EXPECT_EQ(request_for_key('0', 3.0, 1.0)->kind, K::kSeek);
  EXPECT_EQ(request_for_key('q', 3.0, 1.0)->kind, K::kQuit);
  EXPECT_FALSE(request_for_key('x', 3.0, 1.0).has_value());

  ReplayRequests requests;
  EXPECT_FALSE(requests.pending());
  EXPECT_FALSE(requests.wait_for(1'000'000));
  EXPECT_EQ(requests.post({K::kPause, 0.0}), 1u);
  std::thread other([&] { requests.post({K::kRate, 0.5}); });
  other.join();
  EXPECT_TRUE(requests.pending());
  EXPECT_TRUE(requests.wait_for(0));
  const auto taken = requests.take();
  ASSERT_EQ(taken.size(), 2u);
  EXPECT_EQ(taken[0].kind, K::kPause);
  EXPECT_EQ(taken[1].ticket, 2u);
  EXPECT_FALSE(requests.pending());
}

TEST(TopicSelected, NamesAndGlobs) {
  EXPECT_TRUE(topic_selected("hx/demo/signal", {}));
  EXPECT_TRUE(topic_selected("hx/demo/signal", {"hx/demo/signal"}));
  EXPECT_FALSE(topic_selected("hx/demo/signal", {"hx/demo/filtered"}));
  EXPECT_TRUE(topic_selected("hx/demo/signal", {"hx/cable/*", "hx/demo/*"}));
  EXPECT_TRUE(topic_selected("hx/cable/a/state", {"hx/cable/a/st?te"}));
  EXPECT_FALSE(topic_selected("hx/glove/right/state", {"hx/cable/*"}));
  EXPECT_TRUE(topic_selected("hx/a[1]", {"hx/a[1]"}));  // exact name wins over glob syntax
}

TEST(TimingErrors, PercentilesMatchASortedCopy) {
  std::mt19937 rng(8);
  std::normal_distribution<double> error(0.0, 20'000.0);
  TimingErrors errors;
  std::vector<int64_t> reference;
  for (int i = 0; i < 5001; ++i) {
    const auto e = static_cast<int64_t>(error(rng));
    errors.add(e);
    reference.push_back(std::abs(e));
  }
  std::sort(reference.begin(), reference.end());
  EXPECT_EQ(errors.count(), 5001u);
  // Nearest rank: ceil(p * n).
  EXPECT_EQ(errors.percentile_abs_ns(0.50), reference[2500]);
  EXPECT_EQ(errors.percentile_abs_ns(0.99), reference[4950]);
  EXPECT_EQ(errors.max_abs_ns(), reference.back());
  EXPECT_EQ(errors.percentile_abs_ns(0.0), reference.front());
  EXPECT_EQ(TimingErrors().percentile_abs_ns(0.5), 0);
  EXPECT_NE(errors.to_json().find("\"count\":5001"), std::string::npos) << errors.to_json();
}

TEST(WaitUntil, NeverReturnsBeforeTheDeadline) {
  for (int i = 0; i < 50; ++i) {
    const int64_t deadline = now_ns() + 200'000 + i * 10'000;
    const int64_t returned = wait_until(deadline, 50'000);
    EXPECT_GE(returned, deadline);
    EXPECT_GE(now_ns(), deadline);
  }
  // A deadline in the past returns at once.
  const int64_t past = now_ns() - 1'000'000;
  EXPECT_GE(wait_until(past, 50'000), past);
}

TEST(MessagePrefetcher, YieldsWhatTheReaderYieldsInLogTimeOrder) {
  // Two channels with interleaved, partly out-of-order log times over many chunks.
  McapWriterOptions options;
  options.chunk_size_bytes = 1500;
  McapWriter writer(std::make_unique<MemorySink>(), options);
  const uint16_t a = writer.addChannel("a", "cdr", 0);
  const uint16_t b = writer.addChannel("b", "cdr", 0);
  std::mt19937 rng(4);
  for (uint32_t i = 0; i < 3000; ++i) {
    std::vector<uint8_t> payload(1 + rng() % 40, static_cast<uint8_t>(i));
    const uint64_t t = 1'000'000ull * i + rng() % 3'000'000;
    writer.writeMessage(i % 3 ? a : b, i, t, i, payload.data(), payload.size());
  }
  writer.close();
  const auto& bytes = dynamic_cast<const MemorySink&>(writer.sink()).bytes();
  McapReader reader(std::make_unique<MemorySource>(bytes));
  struct Seen {
    uint16_t channel;
    uint64_t log_time;
    std::vector<uint8_t> bytes;
    bool operator==(const Seen& o) const { return channel == o.channel && log_time == o.log_time && bytes == o.bytes; }
  };
  std::vector<Seen> expected;
  reader.readMessages(ReadOrder::kLogTime, [&](const MessageView& m) {
    if (m.channel->id == b || m.log_time_ns % 2 == 0)
      expected.push_back({m.channel->id, m.log_time_ns, std::vector<uint8_t>(m.data, m.data + m.size)});
    return true;
  });
  // Capacities below, around and above the selection; byte budgets below one
  // message (every refill is one message), small, and the default.
  struct Ring {
    std::size_t capacity, byte_budget;
  };
  for (const Ring ring : {Ring{2, 1}, Ring{7, 100}, Ring{4096, 1}, Ring{4096, std::size_t{256} << 20}}) {
    const std::size_t capacity = ring.capacity;
    MessagePrefetcher prefetcher(
        reader, [&](const MessageView& m) { return m.channel->id == b || m.log_time_ns % 2 == 0; }, capacity,
        ring.byte_budget);
    prefetcher.wait_until_filled();
    std::vector<Seen> got;
    while (const PrefetchedMessage* m = prefetcher.next()) got.push_back({m->channel_id, m->log_time_ns, m->bytes});
    ASSERT_EQ(got.size(), expected.size()) << capacity << " " << ring.byte_budget;
    EXPECT_TRUE(got == expected) << capacity << " " << ring.byte_budget;
  }
  // Destroyed early (Ctrl-C): the reading thread stops.
  { MessagePrefetcher early(reader, nullptr, 4); EXPECT_NE(early.next(), nullptr); }
}

}  // namespace
}  // namespace hx::recorder
