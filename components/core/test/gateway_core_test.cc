// The gateway core (hx/core/gateway_core.h): which commands a gateway takes
// (one of the last 64 states, none older than one taken, 0 names none), the
// states it remembers, and the figures it reports in its status (answer
// latency, out-of-order drops, stale cycles and the counters).
#include <gtest/gtest.h>

#include <random>

#include "hx/core/gateway_core.h"

namespace hx {
namespace {

using Verdict = AnsweredStates::Verdict;

TEST(AnsweredStatesTest, TakesAnswersToRememberedStatesInOrderOnly) {
  AnsweredStates states;
  for (uint64_t seq = 1; seq <= 10; ++seq) states.published(seq, 1000 * seq, 7000 * seq);
  const AnsweredStates::Published* answered = nullptr;
  EXPECT_EQ(states.take(0), Verdict::names_none);
  EXPECT_EQ(states.newest_answered(), 0u);
  EXPECT_EQ(states.take(5, &answered), Verdict::taken);
  ASSERT_NE(answered, nullptr);
  EXPECT_EQ(answered->published_ns, 5000);
  EXPECT_EQ(answered->device_ns, 35000);
  EXPECT_EQ(states.take(5), Verdict::taken) << "a second answer to one state is taken (the solver may answer twice)";
  EXPECT_EQ(states.take(4), Verdict::out_of_order) << "older than a state a command taken answered";
  EXPECT_EQ(states.take(11), Verdict::out_of_order) << "a state not published yet";
  EXPECT_EQ(states.take(9), Verdict::taken);
  EXPECT_EQ(states.newest_answered(), 9u);
  EXPECT_EQ(states.take(0), Verdict::names_none) << "naming no state is always taken";
}

TEST(AnsweredStatesTest, ForgetsAStateAfter64Newer) {
  AnsweredStates states;
  for (uint64_t seq = 1; seq <= 64; ++seq) states.published(seq, 0, 0);
  EXPECT_EQ(states.take(1), Verdict::taken);
  states.published(65, 0, 0);  // takes the slot of state 1
  EXPECT_EQ(states.take(1), Verdict::out_of_order);
  EXPECT_EQ(states.take(65), Verdict::taken);
}

TEST(AnsweredStatesTest, MatchesABruteForceRuleOnRandomSequences) {
  // The rule written out plainly: taken iff seq == 0, or seq is one of the
  // last 64 published and >= the newest seq taken.
  std::mt19937_64 rng(22);
  AnsweredStates states;
  uint64_t published = 0, newest_taken = 0;
  for (int step = 0; step < 20000; ++step) {
    if (rng() % 3 != 0) {
      ++published;
      states.published(published, 0, 0);
      continue;
    }
    const uint64_t seq = (rng() % 8 == 0) ? 0 : (published + 5) - rng() % 90;  // some ahead, some too old
    const bool remembered = seq >= 1 && seq <= published && published - seq < 64;
    const bool expect_taken = seq == 0 || (remembered && seq >= newest_taken);
    const Verdict v = states.take(seq);
    ASSERT_EQ(v != Verdict::out_of_order, expect_taken) << "step " << step << " seq " << seq;
    if (seq != 0 && expect_taken) newest_taken = seq;
  }
}

/// A gateway's figures, held by the test instead of a NodeRuntime.
struct Figures {
  DurationHistogram answer_latency, haptic_latency;
  Counter out_of_order, stale_cycles, accepted, rejected, clamped, timeouts, for_another_device;
  Gauge stale_permille, safe_state;
  GatewayFigures bind() {
    return {answer_latency, &haptic_latency, out_of_order, &stale_cycles, &stale_permille, accepted,
            rejected,       clamped,         timeouts,     safe_state,    for_another_device};
  }
};

TEST(GatewayCoreTest, TimesTakenCommandsAndCountsDropsStaleCyclesAndCounters) {
  Figures figures;
  GatewayCore core(figures.bind());
  core.published(1, 1'000'000, 50);
  EXPECT_FALSE(core.commands_seen());
  core.begin_cycle(2'000'000'000, 1, /*loop_closed=*/false);  // nobody closes the loop yet: not stale
  EXPECT_EQ(figures.stale_cycles.value(), 0.0);

  int64_t device_ns = -1;
  EXPECT_TRUE(core.accept(1, 1'250'000, /*carries_haptic=*/true, &device_ns));
  EXPECT_EQ(device_ns, 50);
  EXPECT_TRUE(core.commands_seen());
  EXPECT_FALSE(core.accept(7, 1'300'000)) << "state 7 was never published";
  EXPECT_EQ(figures.out_of_order.value(), 1.0);

  DurationHistogram::Snapshot empty, now;
  figures.answer_latency.snapshot(now);
  EXPECT_EQ(DurationHistogram::count(now, empty), 1u);
  EXPECT_EQ(DurationHistogram::percentile_us(now, empty, 0.5), 251.0) << "250 us, the bucket's upper edge";
  figures.haptic_latency.snapshot(now);
  EXPECT_EQ(DurationHistogram::count(now, empty), 1u);

  core.published(2, 2'000'000, 60);
  core.begin_cycle(2'500'000'000, 2, /*loop_closed=*/true);  // state 2 has no answer
  EXPECT_EQ(figures.stale_cycles.value(), 1.0);
  EXPECT_TRUE(core.accept(2, 2'100'000));
  core.begin_cycle(3'600'000'000, 2, /*loop_closed=*/true);  // answered; closes the window
  EXPECT_EQ(figures.stale_cycles.value(), 1.0);
  EXPECT_EQ(figures.stale_permille.value(), 500.0) << "1 stale of the 2 cycles in the window";

  DeviceCounters counters;
  counters.commands_accepted = 5;
  counters.commands_rejected_non_finite = 2;
  counters.values_clamped = 3;
  counters.timeouts = 1;
  counters.timed_out = true;
  struct FakeState {
    uint64_t a = 0, r = 0, c = 0, t = 0;
    void commands_accepted(uint64_t v) { a = v; }
    void commands_rejected(uint64_t v) { r = v; }
    void commands_clamped(uint64_t v) { c = v; }
    void command_timeouts(uint64_t v) { t = v; }
  } state;
  core.report(counters, state);
  EXPECT_EQ(state.a, 5u);
  EXPECT_EQ(state.r, 2u);
  EXPECT_EQ(state.c, 3u);
  EXPECT_EQ(state.t, 1u);
  EXPECT_EQ(figures.accepted.value(), 5.0);
  EXPECT_EQ(figures.rejected.value(), 2.0);
  EXPECT_EQ(figures.clamped.value(), 3.0);
  EXPECT_EQ(figures.timeouts.value(), 1.0);
  EXPECT_EQ(figures.safe_state.value(), 1.0);
}

TEST(GatewayCoreTest, RefusesAndCountsACommandForAnotherDevice) {
  Figures f;
  GatewayCore core(f.bind());
  core.published(1, 100, 100);
  EXPECT_FALSE(core.meant_for_this_device(false));
  EXPECT_FALSE(core.meant_for_this_device(false));
  EXPECT_TRUE(core.meant_for_this_device(true));
  EXPECT_EQ(f.for_another_device.value(), 2u);
  EXPECT_TRUE(core.accept(1, 150));  // its own state's command is still taken
}

}  // namespace
}  // namespace hx
