// The player (player.h): PlaybackControl's decisions for each request, and a
// recording played into a sink: every message once, in log-time order, no
// earlier than its deadline; a rate, a quit, a seek and a loop as asked.
#include <gtest/gtest.h>

#include <sstream>
#include <thread>

#include "hx/core/clock.h"
#include "hx/core/stop.h"
#include "hx/recorder/player.h"
#include "replay_test_support.h"

namespace hx::recorder {
namespace {

using K = ReplayRequest::Kind;
using test::TestRecording;

TEST(PlaybackControl, RateRequestsRebaseTheScheduleAndOutOfRangeOnesAreSaidAndIgnored) {
  std::ostringstream log;
  PlaybackControl control(1.0, &log);
  control.requests.post({K::kRate, 4.0});
  PlaybackControl::Decision d = control.before(0, [] {});
  EXPECT_TRUE(d.rebase);
  EXPECT_EQ(control.rate, 4.0);
  EXPECT_EQ(control.shown_rate.load(), 4.0);
  control.requests.post({K::kRate, 5000.0});
  d = control.before(0, [] {});
  EXPECT_FALSE(d.rebase);
  EXPECT_EQ(control.rate, 4.0);
  EXPECT_EQ(log.str(), "hx replay: rate 5000 ignored (0.001 to 1000)\n");
}

TEST(PlaybackControl, SeekAndQuitAreHandedToThePlayer) {
  PlaybackControl control(1.0);
  control.requests.post({K::kSeek, 1.5});
  EXPECT_EQ(control.before(0, [] {}).seek_ns, std::optional<uint64_t>(1'500'000'000));
  control.requests.post({K::kSeek, -3.0});
  EXPECT_EQ(control.before(0, [] {}).seek_ns, std::optional<uint64_t>(0));
  const uint64_t ticket = control.requests.post({K::kQuit, 0.0});
  EXPECT_TRUE(control.before(0, [] {}).quit);
  control.mark_handled();
  EXPECT_EQ(control.handled.load(), ticket);
}

TEST(PlaybackControl, StepsSendAtOnceWhilePausedMessagesOrAPeriodOfLogTime) {
  PlaybackControl control(1.0);
  control.requests.post({K::kStepMessage, 2.0});  // pauses, two messages
  EXPECT_TRUE(control.before(10, [] {}).stepping);
  EXPECT_TRUE(control.paused);
  control.after_send(10);
  EXPECT_TRUE(control.before(20, [] {}).stepping);
  control.after_send(20);
  EXPECT_EQ(control.step_messages, 0u);
  control.period_s = 0.000'001;  // 1 us of log time
  control.requests.post({K::kStepPeriod, 0.0});
  EXPECT_TRUE(control.before(1000, [] {}).stepping);  // until 2000
  EXPECT_TRUE(control.before(1999, [] {}).stepping);
  // Then paused: resumed from another thread while it waits, publishing where it is.
  int published = 0;
  std::thread resume([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    control.requests.post({K::kResume, 0.0});
  });
  const PlaybackControl::Decision d = control.before(2000, [&] { ++published; });
  resume.join();
  EXPECT_FALSE(d.stepping);
  EXPECT_TRUE(d.rebase);  // after a pause the schedule restarts at this message
  EXPECT_FALSE(control.paused);
  EXPECT_GE(published, 1);
}

// What the sink saw: channel, log time and when it was sent.
struct Sent {
  uint16_t channel;
  uint64_t log_time_ns;
  int64_t at_ns;
};

class RecordingSink final : public ReplaySink {
 public:
  std::function<void(std::size_t)> after;  // after the n-th message (1, 2, ...)
  std::vector<Sent> sent;
  bool send(const PrefetchedMessage& m) override {
    sent.push_back({m.channel_id, m.log_time_ns, monotonic_ns()});
    if (after) after(sent.size());
    return true;
  }
};

// Two topics: 20 states 5 ms apart, 10 commands 10 ms apart (logged 1 ms after a state).
void record_two_topics(TestRecording& r) {
  const auto state = r.writer("hx/cable/a/state", "hx::CableState", false);
  const auto command = r.writer("hx/cable/a/command", "hx::CableCommand", false);
  for (uint64_t k = 0; k < 20; ++k) {
    r.add(state, 1'000'000'000 + k * 5'000'000, test::cable_state(k + 1));
    if (k % 2 == 0) r.add(command, 1'001'000'000 + k * 5'000'000, test::cable_command(k + 1, k + 1, 1.0));
  }
}

ReplayPlan plan_of(TestRecording& r, double start_s = 0.0) {
  ReplaySelection s;
  s.file = r.path();
  s.start_s = start_s;
  std::ostringstream log;
  McapReader& reader = r.read();
  return plan_replay(reader, reader.summary(), s, log);
}

TEST(Player, EveryMessageOnceInLogTimeOrderNoEarlierThanItsDeadline) {
  test::StopFlagReset reset;
  TestRecording r;
  record_two_topics(r);
  const ReplayPlan plan = plan_of(r);
  PlaybackControl control(4.0);  // 4x: 96 ms of recording in ~24 ms
  RecordingSink sink;
  std::ostringstream log;
  Player player(r.read(), plan, control, sink, PlayerOptions{false, 100.0, nullptr, false}, log);
  const PlayerResult result = player.run();
  ASSERT_EQ(sink.sent.size(), 30u);
  EXPECT_EQ(result.sent, 30u);
  EXPECT_EQ(result.failed, 0u);
  EXPECT_EQ(result.passes, 1u);
  EXPECT_EQ(result.errors.count(), 30u);
  // Deadlines are absolute, (log time - first) / rate after the first one,
  // and no message goes before its own: measured from the first send (late
  // by at most the worst error), message i goes no earlier than that. The
  // sink stamps a send inside the write, after the player read its clock
  // against the deadline: the first stamp is late by the worst write time more.
  const double first_late_ns =
      static_cast<double>(result.errors.max_abs_ns()) + static_cast<double>(result.write_times.max_abs_ns());
  for (std::size_t i = 1; i < sink.sent.size(); ++i) {
    EXPECT_GE(sink.sent[i].log_time_ns, sink.sent[i - 1].log_time_ns);
    const double due_ns = static_cast<double>(sink.sent[i].log_time_ns - sink.sent[0].log_time_ns) / 4.0;
    EXPECT_GE(static_cast<double>(sink.sent[i].at_ns - sink.sent[0].at_ns), due_ns - first_late_ns) << i;
  }
  EXPECT_EQ(control.position_ns.load(), sink.sent.back().log_time_ns);
  EXPECT_NEAR(control.period_s, 0.005, 1e-12);  // the fastest topic's period, for a period step
  EXPECT_TRUE(log.str().empty());
}

TEST(Player, AQuitStopsBeforeTheNextMessageAndSetsTheStopFlag) {
  test::StopFlagReset reset;
  TestRecording r;
  record_two_topics(r);
  const ReplayPlan plan = plan_of(r);
  PlaybackControl control(10.0);
  RecordingSink sink;
  sink.after = [&](std::size_t n) {
    if (n == 5) control.requests.post({K::kQuit, 0.0});
  };
  std::ostringstream log;
  Player player(r.read(), plan, control, sink, PlayerOptions{false, 100.0, nullptr, false}, log);
  EXPECT_EQ(player.run().sent, 5u);
  EXPECT_TRUE(stop_flag().load());
}

TEST(Player, ASeekStartsThePassAgainAtThatPositionOfTheWindow) {
  test::StopFlagReset reset;
  TestRecording r;
  record_two_topics(r);
  const ReplayPlan plan = plan_of(r);
  PlaybackControl control(10.0);
  RecordingSink sink;
  sink.after = [&](std::size_t n) {
    if (n == 3) control.requests.post({K::kSeek, 0.090});  // 90 ms from the first message: the last two states and a command
  };
  std::ostringstream log;
  Player player(r.read(), plan, control, sink, PlayerOptions{false, 100.0, nullptr, false}, log);
  const PlayerResult result = player.run();
  ASSERT_EQ(sink.sent.size(), 6u);
  EXPECT_EQ(sink.sent[3].log_time_ns, 1'090'000'000u);
  EXPECT_EQ(sink.sent[4].log_time_ns, 1'091'000'000u);
  EXPECT_EQ(sink.sent[5].log_time_ns, 1'095'000'000u);
  EXPECT_EQ(result.passes, 1u);  // a seek is not a new pass
}

TEST(Player, ALoopPlaysTheWindowAgainUntilStopped) {
  test::StopFlagReset reset;
  TestRecording r;
  record_two_topics(r);
  const ReplayPlan plan = plan_of(r, 0.080);  // from 80 ms: 4 states, 2 commands
  PlaybackControl control(10.0);
  RecordingSink sink;
  sink.after = [&](std::size_t n) {
    if (n == 15) stop_flag().store(true);
  };
  std::ostringstream log;
  Player player(r.read(), plan, control, sink, PlayerOptions{true, 100.0, nullptr, false}, log);
  const PlayerResult result = player.run();
  EXPECT_EQ(result.sent, 15u);
  EXPECT_EQ(result.passes, 3u);
  EXPECT_EQ(sink.sent[6].log_time_ns, 1'080'000'000u);  // the second pass starts at --start again
}

}  // namespace
}  // namespace hx::recorder
