// The domain observer (hx/core/observer.h), in one process over real DDS:
// it sees the writers of other participants and never its own, a removed
// writer as !alive, opens one reader per (topic, reliability, durability)
// and takes every sample with its writer and times, and stops taking when
// told to.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <thread>
#include <vector>

#include "hx/core/clock.h"
#include "hx/core/observer.h"

namespace hx {
namespace {

constexpr int kDomain = 47;
const char* const kType = "hx::ObserverTestSample";

DomainOptions test_domain() {
  DomainOptions d;
  d.domain_id = kDomain;
  d.participant_profile = "hx_loopback";
  return d;
}

bool wait_until(const std::function<bool()>& condition, double seconds = 5.0) {
  const int64_t end = monotonic_ns() + static_cast<int64_t>(seconds * 1e9);
  while (monotonic_ns() < end) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return condition();
}

/// The writer events until one of `topic` came (5 s at most) and for `more_s` after it.
std::vector<EndpointInfo> events_until(Observer& observer, const std::string& topic, double more_s = 0.0) {
  std::vector<EndpointInfo> seen;
  auto collect = [&] {
    for (EndpointInfo& e : observer.writer_events()) seen.push_back(e);
  };
  wait_until([&] {
    collect();
    for (const EndpointInfo& e : seen)
      if (e.topic == topic) return true;
    return false;
  });
  wait_until([&] { return collect(), false; }, more_s);
  return seen;
}

RawSample payload(uint8_t value) {
  // A CDR encapsulation header (little endian) and four bytes.
  return RawSample{{0x00, 0x01, 0x00, 0x00, value, 0, 0, 0}};
}

TEST(Observer, SeesOtherWritersNotItsOwnAndTakesTheirSamples) {
  Observer observer(test_domain(), "observer_test_rx");
  Participant other(participant_options(test_domain(), "observer_test_writer", ParticipantRole::kNode));
  RawWriter own(observer.participant(), "test/observer/own", kType, true, false);
  RawWriter writer(other, "test/observer/data", kType, true, false, 16);

  // Discovery of the other participant's writer, and 0.5 s more for the own one (never reported).
  const std::vector<EndpointInfo> seen = events_until(observer, "test/observer/data", 0.5);
  ASSERT_EQ(seen.size(), 1u) << "the observer's own writer is left out";
  EXPECT_EQ(seen[0].topic, "test/observer/data");
  EXPECT_TRUE(seen[0].alive);
  EXPECT_EQ(seen[0].type, kType);
  EXPECT_TRUE(seen[0].reliable);
  EXPECT_FALSE(seen[0].transient_local);

  const ObservedReader& reader = observer.open("test/observer/data", kType, true, false);
  EXPECT_EQ(&observer.open("test/observer/data", kType, true, false), &reader) << "one reader per topic and QoS";
  EXPECT_EQ(observer.reader_count(), 1u);
  ASSERT_TRUE(wait_until([&] { return writer.matched_readers() == 1; }));

  const int64_t before_ns = realtime_ns();
  for (uint8_t v = 1; v <= 3; ++v) {
    RawSample s = payload(v);
    ASSERT_TRUE(writer.write(s));
  }
  std::vector<uint8_t> values;
  wait_until([&] {
    observer.wait_for(std::chrono::milliseconds(20));
    observer.take([&](const ObservedReader& r, const ObservedSample& s) {
      EXPECT_EQ(r.id, reader.id);
      EXPECT_EQ(r.topic, "test/observer/data");
      EXPECT_EQ(guid_to_string(s.writer), guid_to_string(writer.dds().guid()));
      EXPECT_GE(s.receive_ns, before_ns - 1'000'000'000);
      EXPECT_GT(s.source_ns, 0);
      EXPECT_EQ(s.payload.bytes.size(), 8u);
      values.push_back(s.payload.bytes[4]);
      return true;
    });
    return values.size() >= 3;
  });
  EXPECT_EQ(values, (std::vector<uint8_t>{1, 2, 3}));
  EXPECT_EQ(observer.samples_lost(), 0u);
}

TEST(Observer, OpensAReaderPerQosClosesByTopicAndStopsTakingWhenTold) {
  Observer observer(test_domain(), "observer_test_rx");
  Participant other(participant_options(test_domain(), "observer_test_writer", ParticipantRole::kNode));
  auto writer = std::make_unique<RawWriter>(other, "test/observer/stop", kType, true, false, 16);
  ASSERT_EQ(events_until(observer, "test/observer/stop").size(), 1u);

  const ObservedReader& reliable = observer.open("test/observer/stop", kType, true, false);
  const ObservedReader& best_effort = observer.open("test/observer/stop", kType, false, false);
  EXPECT_NE(reliable.id, best_effort.id);
  EXPECT_EQ(observer.reader_count(), 2u);
  ASSERT_TRUE(wait_until([&] { return writer->matched_readers() == 2; }));

  for (uint8_t v = 1; v <= 4; ++v) {
    RawSample s = payload(v);
    ASSERT_TRUE(writer->write(s));
  }
  // A handler that says stop at once is called once, and take says it stopped.
  int first_calls = 0;
  ASSERT_TRUE(wait_until([&] {
    observer.take([&](const ObservedReader&, const ObservedSample&) { return ++first_calls, false; });
    return first_calls > 0;
  }));
  EXPECT_EQ(first_calls, 1);
  // The rest: both readers take all four (the best-effort one matches the reliable writer too).
  int rest = 0;
  wait_until([&] {
    EXPECT_TRUE(observer.take([&](const ObservedReader&, const ObservedSample&) { return ++rest, true; }));
    return first_calls + rest >= 8;
  });
  EXPECT_EQ(first_calls + rest, 8);

  observer.close("test/observer/stop");
  EXPECT_EQ(observer.reader_count(), 0u);
  writer.reset();
  const std::vector<EndpointInfo> gone = events_until(observer, "test/observer/stop");
  ASSERT_EQ(gone.size(), 1u);
  EXPECT_FALSE(gone[0].alive);
}

}  // namespace
}  // namespace hx
