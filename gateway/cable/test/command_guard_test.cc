// Safety guard: clamp to [Tmin, Tmax], slew limit, non-finite rejection with
// counters, and the timeout ramp to Tmin.
#include "hx/cable_gateway/command_guard.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace hx::cable_gateway {
namespace {

constexpr std::int64_t kMs = 1'000'000;

SafetyParams params() {
  SafetyParams p;
  p.command.tension_min_n = 1.0;
  p.command.tension_max_n = 30.0;
  p.slew_rate_n_per_s = 3000.0;
  p.command_timeout_ns = 5 * kMs;
  return p;
}

CableSetpoint command(double tension) {
  CableSetpoint c;
  c.tensions_n.fill(tension);
  return c;
}

TEST(CommandGuardTest, StartsWithCommandEqualsState) {  // no jump at start
  CommandGuard guard(params());
  StringArray measured;
  measured.fill(2.5);
  measured[3] = 0.2;  // below Tmin: clamped up
  guard.reset(measured, 0);
  const CableSetpoint& out = guard.update(kMs);
  EXPECT_DOUBLE_EQ(out.tensions_n[0], 2.5);
  EXPECT_DOUBLE_EQ(out.tensions_n[3], 1.0);
}

TEST(CommandGuardTest, ClampsToTensionLimits) {  // every value in [Tmin, Tmax], counted
  CommandGuard guard(params());
  guard.reset(command(1.0).tensions_n, 0);
  CableSetpoint c = command(5.0);
  c.tensions_n[0] = 0.2;
  c.tensions_n[1] = 45.0;
  c.tensions_n[2] = -3.0;
  ASSERT_TRUE(guard.submit(c, 0));
  CableSetpoint out;
  for (int k = 1; k <= 20; ++k) {
    guard.submit(c, k * kMs);
    out = guard.update(k * kMs);
  }
  EXPECT_DOUBLE_EQ(out.tensions_n[0], 1.0);
  EXPECT_DOUBLE_EQ(out.tensions_n[1], 30.0);
  EXPECT_DOUBLE_EQ(out.tensions_n[2], 1.0);
  EXPECT_DOUBLE_EQ(out.tensions_n[3], 5.0);
  EXPECT_EQ(guard.counters().values_clamped, 21u * 3u);
}

TEST(CommandGuardTest, SlewRateLimited) {  // at most rate * dt per cycle
  CommandGuard guard(params());
  guard.reset(command(1.0).tensions_n, 0);
  guard.submit(command(30.0), 0);
  double previous = 1.0;
  for (int k = 1; k <= 9; ++k) {
    guard.submit(command(30.0), k * kMs);
    const double now = guard.update(k * kMs).tensions_n[5];
    EXPECT_NEAR(now - previous, 3.0, 1e-9) << "cycle " << k;
    previous = now;
  }
  guard.submit(command(30.0), 10 * kMs);
  EXPECT_NEAR(guard.update(10 * kMs).tensions_n[5], 30.0, 1e-9);
  EXPECT_EQ(guard.counters().cycles_slew_limited, 9u);
  // Down as well, with a different dt.
  guard.submit(command(10.0), 12 * kMs);
  EXPECT_NEAR(guard.update(12 * kMs).tensions_n[0], 24.0, 1e-9);
}

TEST(CommandGuardTest, NonFiniteRejectedCountedLastGoodKept) {  // NaN / inf never reach the motors
  CommandGuard guard(params());
  guard.reset(command(1.0).tensions_n, 0);
  guard.submit(command(4.0), 0);
  guard.update(kMs);
  guard.update(2 * kMs);
  CableSetpoint bad = command(8.0);
  bad.tensions_n[6] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(guard.submit(bad, 2 * kMs));
  bad.tensions_n[6] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(guard.submit(bad, 3 * kMs));
  CableSetpoint bad_length = command(8.0);
  bad_length.mode = ControlMode::position_only;
  bad_length.lengths_m[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(guard.submit(bad_length, 3 * kMs));
  const CableSetpoint& out = guard.update(3 * kMs);
  for (double t : out.tensions_n) EXPECT_DOUBLE_EQ(t, 4.0);
  EXPECT_EQ(guard.counters().commands_rejected_non_finite, 3u);
  EXPECT_EQ(guard.counters().commands_accepted, 1u);
  // Every field is checked, whether the mode uses it or not: in hybrid mode
  // the lengths are the grasp stop's linearisation point, and a NaN anywhere
  // is a broken sender.
  CableSetpoint hybrid = command(6.0);
  hybrid.lengths_m[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(guard.submit(hybrid, 4 * kMs));
  EXPECT_STREQ(guard.last_check().rejected_field, "length_m[0]");
  EXPECT_EQ(guard.counters().commands_rejected_non_finite, 4u);
}

TEST(CommandGuardTest, TimeoutRampsToTminAndRecovers) {  // safe state within timeout + 10 ms
  CommandGuard guard(params());
  guard.reset(command(1.0).tensions_n, 0);
  CableSetpoint holding = command(25.0);
  holding.grasp_stop.active = true;
  holding.grasp_stop.force_limit_n = 20.0;
  for (int k = 0; k <= 20; ++k) {
    guard.submit(holding, k * kMs);
    guard.update(k * kMs);
  }
  // Commands stop after 20 ms.
  std::int64_t reached_ns = -1;
  for (int k = 21; k <= 60; ++k) {
    const CableSetpoint& out = guard.update(k * kMs);
    if (k <= 25) {
      EXPECT_DOUBLE_EQ(out.tensions_n[0], 25.0) << k;  // within the timeout: hold
    }
    if (reached_ns < 0 && out.tensions_n[0] == 1.0) reached_ns = k * kMs;
    EXPECT_EQ(out.mode, ControlMode::hybrid);
    if (k >= 26) {  // the raised-cosine ramp from 25 N, on the clock from the timeout's expiry (20 + 5 ms)
      const double phase = std::min(1.0, (k - 25) * kMs / static_cast<double>(params().safe_ramp_ns));
      const double remaining = 0.5 * (1.0 + std::cos(M_PI * phase));
      EXPECT_NEAR(out.tensions_n[0], 1.0 + 24.0 * remaining, 1e-12) << k;
      EXPECT_NEAR(out.grasp_stop.force_limit_n, 20.0 * remaining, 1e-12) << k;  // the stop fades with it
      EXPECT_EQ(out.grasp_stop.active, remaining > 0.0) << k;
    } else {
      EXPECT_TRUE(out.grasp_stop.active) << k;
      EXPECT_EQ(out.grasp_stop.force_limit_n, 20.0) << k;
    }
  }
  ASSERT_GT(reached_ns, 0);
  EXPECT_LE(reached_ns - 20 * kMs, 5 * kMs + 10 * kMs);
  EXPECT_TRUE(guard.counters().timed_out);
  EXPECT_EQ(guard.counters().timeouts, 1u);
  EXPECT_GT(guard.counters().cycles_timed_out, 30u);
  guard.submit(command(3.0), 61 * kMs);
  EXPECT_DOUBLE_EQ(guard.update(61 * kMs).tensions_n[0], 3.0);
  EXPECT_FALSE(guard.counters().timed_out);
}

}  // namespace
}  // namespace hx::cable_gateway
