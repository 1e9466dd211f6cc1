// The supervisor's restart policy (hx/launch/restart.h), on its own.
#include <gtest/gtest.h>

#include <csignal>

#include "hx/launch/restart.h"

namespace hx::launch {
namespace {

const ProcessEnd kKilled{true, SIGKILL};
const ProcessEnd kFailed{false, 1};
const ProcessEnd kFinished{false, 0};
const ProcessEnd kConfigError{false, kConfigErrorExit};

TEST(RestartPolicy, OnFailureRestartsCrashesAndFailuresNotAFinish) {
  RestartTracker t{RestartPolicy{}};
  EXPECT_TRUE(t.on_end(kKilled, 0.0).restart);
  EXPECT_TRUE(t.on_end(kFailed, 10.0).restart);
  const RestartDecision d = t.on_end(kFinished, 20.0);
  EXPECT_FALSE(d.restart);
  EXPECT_FALSE(d.gave_up);
  EXPECT_EQ(t.restarts(), 2);
}

TEST(RestartPolicy, AlwaysRestartsAFinishToo) {
  RestartPolicy p;
  p.mode = RestartMode::always;
  RestartTracker t{p};
  EXPECT_TRUE(t.on_end(kFinished, 0.0).restart);
}

TEST(RestartPolicy, NeverRestarts) {
  RestartPolicy p;
  p.mode = RestartMode::never;
  RestartTracker t{p};
  const RestartDecision d = t.on_end(kKilled, 0.0);
  EXPECT_FALSE(d.restart);
  EXPECT_FALSE(d.gave_up);
}

TEST(RestartPolicy, AConfigurationErrorIsNotRestartedEvenUnderAlways) {
  RestartPolicy p;
  p.mode = RestartMode::always;
  RestartTracker t{p};
  const RestartDecision d = t.on_end(kConfigError, 0.0);
  EXPECT_FALSE(d.restart);
  EXPECT_NE(d.reason.find("configuration error"), std::string::npos) << d.reason;
}

TEST(RestartPolicy, BackoffDoublesFromATenthOfASecondAndStaysWithinOneSecond) {
  RestartPolicy p;
  p.max_restarts = 10;
  RestartTracker t{p};
  const double expected[] = {0.1, 0.2, 0.4, 0.8, 1.0, 1.0};
  for (double e : expected) EXPECT_DOUBLE_EQ(t.on_end(kKilled, 1.0).delay_s, e);
}

TEST(RestartPolicy, GivesUpAfterMaxRestartsWithinTheWindowAndNotAfterItPasses) {
  RestartPolicy p;
  p.max_restarts = 3;
  p.window_s = 10.0;
  RestartTracker t{p};
  EXPECT_TRUE(t.on_end(kKilled, 0.0).restart);
  EXPECT_TRUE(t.on_end(kKilled, 1.0).restart);
  EXPECT_TRUE(t.on_end(kKilled, 2.0).restart);
  const RestartDecision d = t.on_end(kKilled, 3.0);
  EXPECT_FALSE(d.restart);
  EXPECT_TRUE(d.gave_up);
  EXPECT_NE(d.reason.find("giving up"), std::string::npos) << d.reason;

  // Spread out, the same number of crashes is not a crash loop.
  RestartTracker spread{p};
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(spread.on_end(kKilled, 11.0 * i).restart) << i;
  // And the backoff starts again once the earlier restarts left the window.
  EXPECT_DOUBLE_EQ(spread.on_end(kKilled, 200.0).delay_s, 0.1);
}

TEST(RestartPolicy, ModesParseAndBadOnesAreNamed) {
  EXPECT_EQ(parse_restart_mode("never"), RestartMode::never);
  EXPECT_EQ(parse_restart_mode("on-failure"), RestartMode::on_failure);
  EXPECT_EQ(parse_restart_mode("always"), RestartMode::always);
  try {
    parse_restart_mode("sometimes");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'sometimes'"), std::string::npos);
  }
  EXPECT_EQ(describe(kKilled), "killed by signal 9 (Killed)");
  EXPECT_EQ(describe(kFailed), "exit status 1");
}

}  // namespace
}  // namespace hx::launch
